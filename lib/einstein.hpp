#pragma once
// einstein: from counts tables to the flow table (baseline, f = 0) and the
// temps table (baseline + probe), SPEC section 5, with delete-one-block
// jackknife errors (SPEC section 6); the two tables' columns, writers and
// readers. Formats and flags: docs/formats/flow.md, docs/formats/temps.md.
//
//   P(+-) = transitions / occupancy (per snapshot), J = ell (P(+) - P(-)),
//   P_out = P(+) + P(-), e_perp = (-Jy, Jx) / |J|, P_perp = |e_perp . P_out|,
//   T = (f / 2) P_perp ell^2 / J_perp.
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "counts.hpp"
#include "grid.hpp"
#include "header.hpp"

namespace vt {

// A J or J_perp counts as resolved when it is nonzero and at least this many
// standard errors from zero.
inline constexpr double resolve_sigmas = 2;

// One row of the flow table. Flags: ok, empty, too_few_blocks, flow_unresolved.
struct FlowRecord {
    static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    int i = 0, j = 0;
    long long occupancy = 0;
    double Jx = nan, Jx_err = nan, Jy = nan, Jy_err = nan, Pxout = nan, Pyout = nan;
    double ex = nan, ey = nan, Pperp = nan, Pperp_err = nan;
    std::string flag;
};

// One row of the temps table. Flags: ok, empty, too_few_blocks,
// drift_unresolved, drift_negative.
struct TempsRecord {
    static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    int i = 0, j = 0;
    double f_over_mg = nan, f = nan, Jperp = nan, Jperp_err = nan, Pperp = nan, T = nan, T_err = nan;
    std::string flag;
};

// Refuses (InputError naming both files and the key) two counts files that
// cannot be combined or compared: a different grid, or a different physics
// key: mass, gravity, sample_dt, the species lines, species_filter and every
// scene.* key except scene.run.seed and scene.run.duration. A key present in
// one header only is a difference too. Seeds, durations, frames, blocks,
// force_cell lines and provenance may differ.
void require_same_experiment(const Counts& a, const Counts& b);

// The flow of every cell (j outer, i inner) from baseline counts files,
// their blocks kept separate. Refuses files that require_same_experiment
// refuses and files that differ in their force_cell lines (a baseline with a
// probe run); probe runs of one forcing give the flow of the forced runs.
std::vector<FlowRecord> compute_flow(const std::vector<Counts>& base);

// One row per forced cell and force: every force_cell line 'i j ex ey
// f_over_mg' of every probe file; probe files with the same line are
// replicas and combined. J_perp = e . J from the probes, P_perp = |e . P_out|
// from the baseline, e the force_cell direction (a unit vector), f =
// f_over_mg * mass * gravity. T_err combines the jackknife over the baseline
// blocks and over the probe blocks in quadrature. Rows ordered by (j, i,
// f_over_mg, ex, ey).
std::vector<TempsRecord> compute_temps(const std::vector<Counts>& base, const std::vector<Counts>& probes);

// The output header: the first baseline file's header carried over, then
// base_file (one per file), base_blocks, and with probes probe_file,
// probe_blocks and every distinct force_cell line. The caller adds provenance.
Header einstein_header(const std::vector<Counts>& base, const std::vector<Counts>& probes);

const std::vector<std::string>& flow_table_columns();
const std::vector<std::string>& temps_table_columns();
void write_flow_table(std::FILE* out, const Header& header, const std::vector<FlowRecord>& rows);
void write_temps_table(std::FILE* out, const Header& header, const std::vector<TempsRecord>& rows);

// A flow table read back (probe: cell -> e_perp and flag; correct: cell ->
// J, its errors, e_perp, occupancy, flag).
struct FlowTable {
    Header header;
    Grid grid;  // from the header's grid key
    std::string source;
    std::vector<FlowRecord> cells;  // in file order
    // The row of cell (i, j), or nullptr when the table has none.
    const FlowRecord* find(int i, int j) const;

    std::vector<int> position;  // grid.index -> position in cells, -1 if absent (read_flow_table fills it)
};
// Reads and validates a flow table ("-" = standard input): the columns, the
// grid, cells inside it and each at most once.
FlowTable read_flow_table(const std::string& path);

struct TempsTable {
    Header header;
    Grid grid;
    std::string source;
    std::vector<TempsRecord> rows;
};
TempsTable read_temps_table(const std::string& path);

}  // namespace vt
