#include "flow_table.hpp"

#include <cmath>
#include <tuple>
#include <utility>

#include "errors.hpp"
#include "table.hpp"
#include "table_rows.hpp"
#include "trajectory.hpp"

namespace vt {

const std::vector<std::string>& flow_table_columns() {
    static const std::vector<std::string> c = {"i",     "j",     "occupancy", "Jx",   "Jx_err",
                                               "Jy",    "Jy_err", "Pxout",    "Pyout", "ex",
                                               "ey",    "Pperp",  "Pperp_err", "flag"};
    return c;
}

void write_flow_table(std::FILE* out, const Header& header, const std::vector<FlowRecord>& rows) {
    TableWriter w(out, "flow", 1, header, flow_table_columns());
    for (const auto& r : rows) {
        w.cell(static_cast<long long>(r.i));
        w.cell(static_cast<long long>(r.j));
        w.cell(r.occupancy);
        for (double v : r.numbers()) w.cell(v);
        w.cell(r.flag);
        w.end_row();
    }
}

void FlowTable::add(const FlowRecord& row, const std::string& where) {
    const std::string cell = "cell " + cell_name(row.i, row.j);
    if (!grid.inside(row.i, row.j))
        throw InputError(where + ": " + cell + " outside the " + std::to_string(grid.nx) + " x " +
                         std::to_string(grid.ny) + " grid");
    if (position_.empty()) position_.assign(grid.cells(), -1);
    int& slot = position_[grid.index(row.i, row.j)];
    if (slot >= 0) throw InputError(where + ": " + cell + " given twice in the flow table");
    slot = static_cast<int>(cells.size());
    cells.push_back(row);
}

const FlowRecord* FlowTable::find(int i, int j) const {
    if (!grid.inside(i, j) || position_.empty()) return nullptr;
    const int k = position_[grid.index(i, j)];
    return k < 0 ? nullptr : &cells[k];
}

FlowTable read_flow_table(const std::string& path) {
    const Table t = read_table_file(path, "flow", flow_table_columns());
    FlowTable ft(grid_table_of(t));
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
        FlowRecord rec;
        std::tie(rec.i, rec.j) = grid_cell(t, r, ft.grid);
        rec.occupancy = t.integer(r, 2);
        if (rec.occupancy < 0)
            throw InputError(where_row(t, r) + ": column occupancy is negative");
        rec.Jx = t.number(r, 3);
        rec.Jy = t.number(r, 5);
        rec.ex = t.number(r, 9);
        rec.ey = t.number(r, 10);
        // Errors and probabilities.
        for (auto [v, c] : {std::pair{&rec.Jx_err, 4}, {&rec.Jy_err, 6}, {&rec.Pxout, 7}, {&rec.Pyout, 8},
                            {&rec.Pperp, 11}, {&rec.Pperp_err, 12}})
            *v = nonnegative_or_nan(t, r, c);
        // probe forces along e_perp: a direction is a unit vector, or unknown.
        if (!(std::isnan(rec.ex) && std::isnan(rec.ey)) && !unit_direction(rec.ex, rec.ey))
            throw InputError(where_row(t, r) + ": (ex, ey) = (" + t.rows[r][9] + ", " + t.rows[r][10] +
                             ") is neither a unit vector nor nan");
        rec.flag = flag_word(t, r, 13);
        require_finite_if_ok(t, r, rec.flag, 3, 13);
        ft.add(rec, where_row(t, r));
    }
    return ft;
}

}  // namespace vt
