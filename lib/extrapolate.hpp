#pragma once
// extrap: the zero-force limit of the local temperature. Per cell, the
// weighted least-squares line T(f) = Teff + slope f through its (f, T +- sigma)
// points (temps tables, one or several: temps_table.hpp), and the teff table
// that carries the result to `correct`. Statistics and flags:
// docs/analysis.md; the teff format: docs/formats/teff.md.
#include <array>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "header.hpp"
#include "table.hpp"
#include "temps_table.hpp"

namespace vt {

// ---- the fit ----

// A temps row enters the fit only if its flag is "ok", T is finite and T_err
// is finite and > 0 (the weight is 1/T_err^2).
bool usable(const TempsRecord& p);

struct ExtrapOptions {
    double max_rel_error = 0.5;  // large_error above this |Teff_err / Teff|
    double min_p_value = 1e-3;   // poor_fit below this chi^2 p-value (0: never)
    bool drop_flagged = false;   // leave flagged cells out of the output
    // Weights from the fitted line rather than from each point (see
    // fit_cell); false: the plain weights 1/T_err^2.
    bool model_weights = true;
};

// One row of the teff table.
struct TeffRow {
    int i = 0, j = 0;
    double Teff = 0, Teff_err = 0, slope = 0, slope_err = 0, chi2_dof = 0;
    long n = 0;        // points in the fit
    std::string flag;  // "ok", too_few_forces, nonpositive_teff, large_error, poor_fit
    // The numbers of the columns Teff .. chi2_dof, in the table's order.
    std::array<double, 5> numbers() const { return {Teff, Teff_err, slope, slope_err, chi2_dof}; }
};

// The weighted fit of one cell through all of `points` that are usable();
// fewer than two distinct forces gives nan values and too_few_forces.
//
// With model_weights (the default) the error of each point is taken at the
// fitted line: sigma_i * T_line(f_i) / T_i, iterated to the fixed point. The
// error of a T is proportional to T itself (it is a ratio, T ~ 1/J_perp), so
// plain 1/sigma_i^2 weights favour the points that fluctuated low and bias
// Teff downwards (measured with walkers of known T: -20 % at 20 % errors per
// point, `make -f Makefile.pipeline validate`); weights from the line do not.
TeffRow fit_cell(int i, int j, const std::vector<TempsRecord>& points, const ExtrapOptions& opt);

// fit_cell for every cell that has at least one row in `points`, ordered by
// (j, i); flagged cells left out if opt.drop_flagged.
std::vector<TeffRow> extrapolate(const std::vector<TempsRecord>& points, const ExtrapOptions& opt);

// ---- the whole tool ----

struct TeffTable {
    Header header;  // the first input's header and the options (extrap.*)
    std::vector<TeffRow> rows;
};

// Refuses options out of range (InputError).
void validate(const ExtrapOptions& opt);
// Reads every temps file ("-" at most once, read_temps_table), refuses files
// of different experiments (require_same_experiment: every file against the
// first), and fits every cell over all files.
TeffTable extrapolate_files(const std::vector<std::string>& paths, const ExtrapOptions& opt);

// "N cells: a ok, b too_few_forces, ..." for the tools' stderr line.
template <class Row>
std::string flag_summary(const std::vector<Row>& rows) {
    std::vector<std::pair<std::string, long>> counts;  // in order of first appearance
    for (const auto& r : rows) {
        auto it = counts.begin();
        while (it != counts.end() && it->first != r.flag) ++it;
        if (it == counts.end()) counts.emplace_back(r.flag, 1);
        else ++it->second;
    }
    std::string out = std::to_string(rows.size()) + (rows.size() == 1 ? " cell" : " cells");
    for (std::size_t k = 0; k < counts.size(); ++k)
        out += (k ? ", " : ": ") + std::to_string(counts[k].second) + " " + counts[k].first;
    return out;
}

// ---- the teff table ----

const std::vector<std::string>& teff_columns();
// Writes the header (the caller's, carried from the input plus provenance)
// and the rows.
void write_teff(std::FILE* out, const Header& header, const std::vector<TeffRow>& rows);
// Reads a teff table ("-" = standard input) and validates its rows.
Table read_teff_file(const std::string& path);
std::vector<TeffRow> teff_rows(const Table& teff);

}  // namespace vt
