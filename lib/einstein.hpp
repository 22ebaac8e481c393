#pragma once
// einstein: from counts tables to the flow table (baseline, f = 0) and the
// temps table (baseline + probe), SPEC section 5, with delete-one-block
// jackknife errors (SPEC section 6). The two tables' formats (columns,
// records, writers, readers): flow_table.hpp, temps_table.hpp; flags and
// definitions: docs/formats/flow.md, docs/formats/temps.md.
//
//   P(+-) = transitions / occupancy (per snapshot), J = ell (P(+) - P(-)),
//   P_out = P(+) + P(-), e_perp = (-Jy, Jx) / |J|, P_perp = |e_perp . P_out|,
//   T = (f / 2) P_perp ell^2 / J_perp.
#include <vector>

#include "counts.hpp"
#include "flow_table.hpp"
#include "header.hpp"
#include "temps_table.hpp"

namespace vt {

// A J or J_perp counts as resolved when it is nonzero and at least this many
// standard errors from zero.
inline constexpr double resolve_sigmas = 2;

// The flow of every cell (j outer, i inner) from baseline counts files,
// their blocks kept separate. Refuses files of different experiments
// (require_same_experiment, experiment.hpp) and files that differ in their
// force_cell lines (a baseline with a probe run); probe runs of one forcing
// give the flow of the forced runs.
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

}  // namespace vt
