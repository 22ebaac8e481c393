// Fuzz target: the header values every reader parses (numbers, integers,
// the grid, force_cell lines) and the experiment rule over two headers. A
// number read, formatted and read again is the same number.
#include <string>

#include "counts.hpp"
#include "experiment.hpp"
#include "header.hpp"
#include "memfile.hpp"
#include "trajectory.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    // "key value" lines; the headers of two files, split at the first empty line.
    vt::Header a, b;
    vt::Header* h = &a;
    std::size_t start = 0;
    while (start <= text.size()) {
        std::size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        const std::string line = text.substr(start, end - start);
        start = end + 1;
        if (line.empty()) {
            h = &b;
            continue;
        }
        const std::size_t sp = line.find(' ');
        const std::string key = line.substr(0, sp), value = sp == std::string::npos ? "" : line.substr(sp + 1);
        h->add(key, value);
        fuzz::refusal_allowed([&] {
            const double v = vt::parse_double(value, "fuzz");
            if (!fuzz::same(vt::parse_double(vt::format_double(v), "fuzz"), v)) std::abort();
        });
        fuzz::refusal_allowed([&] { vt::parse_int32(value, "fuzz"); });
        fuzz::refusal_allowed([&] {
            const vt::Grid g = vt::parse_grid(value, "fuzz");
            if (vt::format_grid(vt::parse_grid(vt::format_grid(g), "fuzz")) != vt::format_grid(g)) std::abort();
        });
        fuzz::refusal_allowed([&] {
            const vt::ForceCell c = vt::parse_force_cell(value, "fuzz");
            const vt::ForceCell d = vt::parse_force_cell(vt::format_force_cell(c), "fuzz");
            if (c.i != d.i || c.j != d.j || c.ex != d.ex || c.ey != d.ey || c.f_over_mg != d.f_over_mg) std::abort();
        });
    }
    fuzz::refusal_allowed([&] { vt::require_same_experiment(a, "a", b, "b"); });
    fuzz::refusal_allowed([&] { vt::resolve_grid(a, {}, "a"); });
    return 0;
}
