#pragma once
// correct: the (1 + sqrt 2) neighbour-angle correction of the paper,
//   T0 = Teff (1 + sqrt 2) / (1 + S),  S = sum over the 8 neighbours k of
//   sin(theta_k - pi/2) = -Jhat_k . e_perp (e_perp of the centre cell),
// with T0's error propagated (linearised) from Teff's error and from the
// errors of the nine flow vectors; the summary over the cells; the t0 table.
// Statistics and flags: docs/analysis.md; format: docs/formats/t0.md.
#include <array>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "extrapolate.hpp"
#include "flow_table.hpp"
#include "header.hpp"
#include "table.hpp"

namespace vt {

// ---- the flow vectors (from the flow table, flow_table.hpp) ----

struct FlowVector {
    double Jx = 0, Jy = 0, Jx_err = 0, Jy_err = 0;
};

// A cell's flow can be used (as a centre or a neighbour) if its flag is "ok",
// J, its errors and e_perp are finite and J != 0 (a direction exists).
bool resolved(const FlowRecord& c);

// ---- the correction of one cell ----

// The 8 neighbours, in the order the sum runs over them: (di, dj).
extern const std::array<std::pair<int, int>, 8> neighbour_offsets;

struct NeighbourSum {
    double S = 0, S_err = 0;
};

// S = -sum_k Jhat_k . (ex, ey) and its standard error to first order in the
// flow errors: e_perp = (-Jy, Jx)/|J| of `centre` for the derivatives, every
// component of the nine J independent (no covariances are known).
NeighbourSum neighbour_sum(const FlowVector& centre, double ex, double ey,
                           const std::array<FlowVector, 8>& neighbours);

struct CorrectOptions {
    // unstable_denominator when |1 + S| <= min_denom_sigmas * S_err (or is
    // below denom_floor, which only matters when the errors are zero).
    double min_denom_sigmas = 3;
    static constexpr double denom_floor = 1e-9;
};

struct T0Row {
    int i = 0, j = 0;
    double Teff = 0, Teff_err = 0, S = 0, denom = 0, T0 = 0, T0_err = 0;
    std::string flag;  // ok, or why T0 is nan or not to be trusted
    double S_err = 0;  // error of S and of denom (an extra, last column)
    // The numbers of the columns Teff .. T0_err, in the table's order (S_err is after the flag).
    std::array<double, 6> numbers() const { return {Teff, Teff_err, S, denom, T0, T0_err}; }
};

// Corrects one cell; `centre` must be the flow table's row for it. Flags, in
// order of precedence: the teff flag when Teff is nan; the centre's flow flag
// (flow_unresolved if "ok" but unusable); neighbour_missing;
// unstable_denominator; negative_denominator; the teff flag otherwise.
T0Row correct_cell(const TeffRow& teff, const FlowTable& flow, const CorrectOptions& opt);

// ---- the summary over the cells used (flag ok) ----

// mean +- standard error (scatter between cells), coefficient of variation
// sd/|mean| +- delete-one-cell jackknife, chi^2/dof of the values about their
// weighted mean (is the quantity constant within its errors?).
struct Spread {
    double mean, mean_err, cv, cv_err, chi2_dof;
};
Spread spread(const std::vector<double>& x, const std::vector<double>& err);

struct T0Summary {
    long cells_used = 0;
    Spread Teff, T0;
    std::string flag;  // ok, or too_few_cells (fewer than 3: some values nan)
};
T0Summary summarise(const std::vector<T0Row>& rows);

// ---- the whole tool and the t0 table ----

// Every teff row corrected; refuses (InputError naming both files) tables of
// different experiments (require_same_experiment) and a teff cell absent
// from the flow table.
std::vector<T0Row> correct_table(const Table& teff, const FlowTable& flow, const CorrectOptions& opt);

struct T0Table {
    Header header;  // the teff table's header and the options (correct.*)
    std::vector<T0Row> rows;
    T0Summary summary;
};

void validate(const CorrectOptions& opt);
// Reads both tables ("-" allowed for one of them; the flow table with
// read_flow_table) and corrects every cell.
T0Table correct_files(const std::string& teff_path, const std::string& flow_path, const CorrectOptions& opt);
// One line for stderr: cells used, mean T0 +- error, the two CVs.
std::string describe(const T0Summary& s);

const std::vector<std::string>& t0_columns();
// The header, the rows, then the summary as "# summary.KEY value" lines.
void write_t0(std::FILE* out, const Header& header, const std::vector<T0Row>& rows,
              const T0Summary& summary);
Table read_t0_file(const std::string& path);

}  // namespace vt
