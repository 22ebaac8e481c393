// Fuzz target: the counts table reader, then einstein's flow of the table
// read, and the flow table written and read back.
#include "counts.hpp"
#include "einstein.hpp"
#include "flow_table.hpp"
#include "memfile.hpp"
#include "roundtrip.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const fuzz::MemFile file(data, size);
    fuzz::refusal_allowed([&] {
        const std::vector<vt::Counts> counts = {vt::read_counts(file.path())};
        const auto rows = vt::compute_flow(counts);
        const vt::Header h = vt::einstein_header(counts, {});
        const std::string text = fuzz::written([&](std::FILE* out) { vt::write_flow_table(out, h, rows); });
        const vt::FlowTable back = vt::read_flow_table(fuzz::file_of(text));
        if (back.cells.size() != rows.size()) std::abort();
    });
    return 0;
}
