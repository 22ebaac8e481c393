#pragma once
// Choosing the forced cells of a probe run (SPEC §3, §7): each cell gets the
// direction e_perp of the baseline flow table (or an explicit direction) and
// the force f/mg. Refusals are InputErrors: a cell outside the grid, a cell
// missing from the flow table or flagged there (no direction), forced cells
// closer than the minimum Chebyshev spacing, f/mg <= 0.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "scene.hpp"
#include "trajectory.hpp"

namespace vt {

// "i,j i,j ..." -> cells; throws InputError on a malformed list.
std::vector<std::pair<int, int>> parse_cell_list(const std::string& text);
// "ex,ey" -> a unit vector (normalised); throws on a zero or malformed vector.
std::pair<double, double> parse_direction(const std::string& text);

struct ProbeRequest {
    std::vector<std::pair<int, int>> cells;
    double f_over_mg = 0;
    std::string flow_path;                              // the baseline flow table, or
    std::optional<std::pair<double, double>> direction; // an explicit direction for every cell
    int min_spacing = 3;
    // Drop cells the flow table gives no direction (flagged), instead of
    // refusing: campaigns plan their groups before the flow is known.
    bool skip_unresolved = false;
};

struct ProbePlan {
    std::vector<ForceCell> forced;
    Header skipped;  // "skipped_cell i j FLAG" lines for the output header
};

ProbePlan forced_cells(const Scene& scene, const ProbeRequest& req);

}  // namespace vt
