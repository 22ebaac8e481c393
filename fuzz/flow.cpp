// Fuzz target: the flow table reader (probe --flow, correct --flow); a table
// it accepts, written again, reads back to the same records.
#include "flow_table.hpp"
#include "memfile.hpp"
#include "roundtrip.hpp"

namespace {
bool same(const vt::FlowRecord& a, const vt::FlowRecord& b) {
    using fuzz::same;
    return a.i == b.i && a.j == b.j && a.occupancy == b.occupancy && same(a.Jx, b.Jx) && same(a.Jx_err, b.Jx_err) &&
           same(a.Jy, b.Jy) && same(a.Jy_err, b.Jy_err) && same(a.Pxout, b.Pxout) && same(a.Pyout, b.Pyout) &&
           same(a.ex, b.ex) && same(a.ey, b.ey) && same(a.Pperp, b.Pperp) && same(a.Pperp_err, b.Pperp_err) &&
           a.flag == b.flag;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const fuzz::MemFile file(data, size);
    fuzz::refusal_allowed([&] {
        const vt::FlowTable table = vt::read_flow_table(file.path());
        for (const auto& c : table.cells)
            if (table.find(c.i, c.j) == nullptr) std::abort();
        const std::string text =
            fuzz::written([&](std::FILE* out) { vt::write_flow_table(out, table.header, table.cells); });
        const vt::FlowTable back = vt::read_flow_table(fuzz::file_of(text));
        if (back.cells.size() != table.cells.size()) std::abort();
        for (std::size_t k = 0; k < back.cells.size(); ++k)
            if (!same(back.cells[k], table.cells[k])) std::abort();
    });
    return 0;
}
