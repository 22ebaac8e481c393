#include "extrapolate.hpp"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_fit.h>

#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <tuple>
#include <utility>

#include "errors.hpp"
#include "experiment.hpp"
#include "io.hpp"
#include "table_rows.hpp"

namespace vt {

static const double nan = std::numeric_limits<double>::quiet_NaN();

bool usable(const TempsRecord& p) {
    return p.flag == "ok" && std::isfinite(p.T) && std::isfinite(p.T_err) && p.T_err > 0;
}

TeffRow fit_cell(int i, int j, const std::vector<TempsRecord>& points, const ExtrapOptions& opt) {
    TeffRow row;
    row.i = i;
    row.j = j;
    std::vector<double> f, T, w;
    std::set<double> forces;
    for (const auto& p : points) {
        if (!usable(p)) continue;
        f.push_back(p.f);
        T.push_back(p.T);
        w.push_back(1.0 / (p.T_err * p.T_err));
        forces.insert(p.f);
    }
    row.n = static_cast<long>(f.size());
    if (forces.size() < 2) {
        // A line needs two abscissae; several points at one force do not fix a slope.
        row.Teff = row.Teff_err = row.slope = row.slope_err = row.chi2_dof = nan;
        row.flag = "too_few_forces";
        return row;
    }
    double c0, c1, cov00, cov01, cov11, chisq;
    gsl_fit_wlinear(f.data(), 1, w.data(), 1, T.data(), 1, f.size(), &c0, &c1, &cov00, &cov01, &cov11,
                    &chisq);
    if (opt.model_weights) {
        // Fixed point of w_i = 1 / (sigma_i T_line(f_i) / T_i)^2; a line that
        // goes through zero or below at a point keeps the plain weights, and
        // so does a fit that the model weights make degenerate (a point far
        // off the line, found by fuzzing: the others' weights underflow and
        // the covariance is infinite). Its chi^2 then flags it.
        const double plain[] = {c0, c1, cov00, cov01, cov11, chisq};
        std::vector<double> base = w, mw(w.size());
        for (int iter = 0; iter < 50; ++iter) {
            bool positive = true;
            for (std::size_t k = 0; k < f.size(); ++k) {
                const double line = c0 + c1 * f[k];
                positive &= line > 0;
                mw[k] = base[k] * (T[k] / line) * (T[k] / line);
            }
            if (!positive) break;
            const double prev0 = c0, prev1 = c1;
            gsl_fit_wlinear(f.data(), 1, mw.data(), 1, T.data(), 1, f.size(), &c0, &c1, &cov00, &cov01, &cov11,
                            &chisq);
            if (std::fabs(c0 - prev0) <= 1e-12 * std::fabs(c0) && std::fabs(c1 - prev1) <= 1e-12 * (std::fabs(c1) + std::fabs(c0)))
                break;
        }
        if (!(std::isfinite(c0) && std::isfinite(c1) && std::isfinite(cov00) && std::isfinite(cov11)))
            std::tie(c0, c1, cov00, cov01, cov11, chisq) =
                std::tie(plain[0], plain[1], plain[2], plain[3], plain[4], plain[5]);
    }
    // The covariance is the one of the given errors (not rescaled by chi^2/dof):
    // the T_err are jackknife errors, and chi^2 tests the straight line instead.
    row.Teff = c0;
    row.slope = c1;
    row.Teff_err = std::sqrt(cov00);
    row.slope_err = std::sqrt(cov11);
    const long dof = row.n - 2;
    row.chi2_dof = dof > 0 ? chisq / static_cast<double>(dof) : nan;
    const double p_value = dof > 0 ? gsl_cdf_chisq_Q(chisq, static_cast<double>(dof)) : 1.0;
    if (!(row.Teff > 0))
        row.flag = "nonpositive_teff";
    else if (row.Teff_err > opt.max_rel_error * row.Teff)
        row.flag = "large_error";
    else if (p_value < opt.min_p_value)
        row.flag = "poor_fit";
    else
        row.flag = "ok";
    return row;
}

std::vector<TeffRow> extrapolate(const std::vector<TempsRecord>& points, const ExtrapOptions& opt) {
    std::map<std::pair<int, int>, std::vector<TempsRecord>> by_cell;  // key (j, i): layer by layer
    for (const auto& p : points) by_cell[{p.j, p.i}].push_back(p);
    std::vector<TeffRow> out;
    for (const auto& [cell, pts] : by_cell) {
        TeffRow row = fit_cell(cell.second, cell.first, pts, opt);
        if (opt.drop_flagged && row.flag != "ok") continue;
        out.push_back(std::move(row));
    }
    return out;
}

void validate(const ExtrapOptions& opt) {
    if (!(opt.max_rel_error > 0) || !std::isfinite(opt.max_rel_error))
        throw InputError("--max-rel-error must be a finite number > 0, found " + format_double(opt.max_rel_error));
    if (!(opt.min_p_value >= 0 && opt.min_p_value < 1))
        throw InputError("--min-p-value must be in [0, 1), found " + format_double(opt.min_p_value));
}

TeffTable extrapolate_files(const std::vector<std::string>& paths, const ExtrapOptions& opt) {
    validate(opt);
    if (paths.empty()) throw InputError("no temps table given (use '-' for standard input)");
    std::vector<TempsTable> tables;
    bool stdin_used = false;
    for (const auto& path : paths) {
        if (path == "-") {
            if (stdin_used) throw InputError("'-' (standard input) given more than once");
            stdin_used = true;
        }
        tables.push_back(read_temps_table(path));
        const TempsTable& first = tables.front();
        require_same_experiment(first.header, first.source, tables.back().header, tables.back().source);
    }
    std::vector<TempsRecord> points;
    for (const auto& t : tables) points.insert(points.end(), t.rows.begin(), t.rows.end());
    TeffTable out;
    out.header = tables.front().header;
    out.header.add("extrap.max_rel_error", opt.max_rel_error);
    out.header.add("extrap.min_p_value", opt.min_p_value);
    out.header.add("extrap.drop_flagged", opt.drop_flagged ? "1" : "0");
    out.header.add("extrap.weights", opt.model_weights ? "line" : "data");
    out.rows = extrapolate(points, opt);
    const std::string names = join(paths, ", ");
    for (const auto& r : out.rows) require_no_infinity(names, r.i, r.j, teff_columns(), 2, r.numbers());
    return out;
}

const std::vector<std::string>& teff_columns() {
    static const std::vector<std::string> c = {"i",     "j",         "Teff",     "Teff_err", "slope",
                                               "slope_err", "chi2_dof", "n",     "flag"};
    return c;
}

void write_teff(std::FILE* out, const Header& header, const std::vector<TeffRow>& rows) {
    TableWriter w(out, "teff", 1, header, teff_columns());
    for (const auto& r : rows) {
        w.cell(static_cast<long long>(r.i));
        w.cell(static_cast<long long>(r.j));
        for (double v : r.numbers()) w.cell(v);
        w.cell(static_cast<long long>(r.n));
        w.cell(r.flag);
        w.end_row();
    }
}

Table read_teff_file(const std::string& path) { return read_table_file(path, "teff", teff_columns()); }

// The teff table's cells are not checked against a grid: it is read back
// only to be matched, cell by cell, against a flow table that has one.
static constexpr long long max_cell_index = 1000000;

std::vector<TeffRow> teff_rows(const Table& t) {
    std::vector<TeffRow> out;
    out.reserve(t.rows.size());
    std::set<std::pair<int, int>> seen;
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
        TeffRow row;
        row.i = cell_index(t, r, 0, max_cell_index);
        row.j = cell_index(t, r, 1, max_cell_index);
        row.Teff = t.number(r, 2);
        row.Teff_err = t.number(r, 3);
        row.slope = t.number(r, 4);
        row.slope_err = t.number(r, 5);
        row.chi2_dof = t.number(r, 6);
        row.n = static_cast<long>(t.integer(r, 7));
        if (row.n < 0) throw InputError(where_row(t, r) + ": column n is negative");
        row.flag = flag_word(t, r, 8);
        if (std::isnan(row.Teff) && row.flag == "ok")
            throw InputError(where_row(t, r) + ": Teff is nan but the flag is 'ok'");
        if (!std::isnan(row.Teff) && !(row.Teff_err >= 0))
            throw InputError(where_row(t, r) + ": Teff is a number but Teff_err is '" + t.rows[r][3] +
                             "' (expected a finite error >= 0)");
        if (!seen.insert({row.i, row.j}).second)
            throw InputError(where_row(t, r) + ": cell (" + std::to_string(row.i) + "," +
                             std::to_string(row.j) + ") appears twice in the teff table");
        out.push_back(std::move(row));
    }
    return out;
}

}  // namespace vt
