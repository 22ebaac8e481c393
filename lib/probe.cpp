#include "probe.hpp"

#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>

#include "counts.hpp"
#include "errors.hpp"
#include "flow_table.hpp"
#include "table_rows.hpp"

namespace vt {

std::vector<std::pair<int, int>> parse_cell_list(const std::string& text) {
    std::vector<std::pair<int, int>> cells;
    std::istringstream in(text);
    std::string item;
    while (in >> item) {
        const std::size_t comma = item.find(',');
        if (comma == std::string::npos)
            throw InputError("--cells: expected 'i,j i,j ...', found '" + item + "'");
        const int i = parse_int32(item.substr(0, comma), "--cells '" + item + "': i");
        const int j = parse_int32(item.substr(comma + 1), "--cells '" + item + "': j");
        cells.emplace_back(i, j);
    }
    if (cells.empty()) throw InputError("--cells: no cell given (expected 'i,j i,j ...')");
    return cells;
}

std::pair<double, double> parse_direction(const std::string& text) {
    const std::size_t comma = text.find(',');
    if (comma == std::string::npos) throw InputError("--direction: expected 'ex,ey', found '" + text + "'");
    const double ex = parse_double(text.substr(0, comma), "--direction ex");
    const double ey = parse_double(text.substr(comma + 1), "--direction ey");
    const double norm = std::hypot(ex, ey);
    if (!(norm > 0) || !std::isfinite(norm)) throw InputError("--direction: the vector must be finite and nonzero");
    return {ex / norm, ey / norm};
}

ProbePlan forced_cells(const Scene& scene, const ProbeRequest& req) {
    ProbePlan plan;
    if (!(req.f_over_mg > 0) || !std::isfinite(req.f_over_mg))
        throw InputError("--f-over-mg must be > 0 (found " + format_double(req.f_over_mg) + ")");
    if (req.flow_path.empty() == !req.direction.has_value())
        throw InputError("give exactly one of --flow FLOW.tsv and --direction ex,ey");
    const Grid& g = scene.grid;
    for (std::size_t a = 0; a < req.cells.size(); ++a) {
        const auto [i, j] = req.cells[a];
        if (!g.inside(i, j))
            throw InputError("--cells: " + cell_name(i, j) + " is outside the " + std::to_string(g.nx) + "x" +
                             std::to_string(g.ny) + " grid of " + scene.source);
        for (std::size_t b = 0; b < a; ++b) {
            const auto [i2, j2] = req.cells[b];
            const int cheb = std::max(std::abs(i - i2), std::abs(j - j2));
            if (cheb < req.min_spacing)
                throw InputError("--cells: " + cell_name(i2, j2) + " and " + cell_name(i, j) + " are " +
                                 std::to_string(cheb) + " cells apart (Chebyshev); forced cells must be at least " +
                                 std::to_string(req.min_spacing) + " apart (--min-spacing)");
        }
    }
    std::map<std::pair<int, int>, std::pair<double, double>> dirs;
    if (req.direction) {
        for (const auto& c : req.cells) dirs[c] = *req.direction;
    } else {
        const FlowTable flow = read_flow_table(req.flow_path);
        // The flow table's grid key is the grid its counts were made on (cellify
        // may have overridden the scene's), so it is the one to compare.
        if (format_grid(flow.grid) != format_grid(g))
            throw InputError(flow.source + ": its grid (nx ny ell frame: " + format_grid(flow.grid) +
                             ") differs from the grid of " + scene.source + " (" + format_grid(g) + ")");
        for (const auto& c : req.cells) {
            const FlowRecord* row = flow.find(c.first, c.second);
            if (!row)
                throw InputError(flow.source + ": cell " + cell_name(c.first, c.second) + " is not in the flow table");
            if (std::isnan(row->ex) || std::isnan(row->ey)) {
                if (!req.skip_unresolved)
                    throw InputError(flow.source + ": cell " + cell_name(c.first, c.second) +
                                     " has no flow direction (flag '" + row->flag +
                                     "'); choose another cell or give --direction");
                plan.skipped.add("skipped_cell",
                                 std::to_string(c.first) + " " + std::to_string(c.second) + " " + row->flag);
                dirs[c] = {std::nan(""), std::nan("")};
                continue;
            }
            dirs[c] = {row->ex, row->ey};
        }
    }
    for (const auto& c : req.cells)
        if (!std::isnan(dirs[c].first)) plan.forced.push_back({c.first, c.second, dirs[c].first, dirs[c].second, req.f_over_mg});
    return plan;
}

}  // namespace vt
