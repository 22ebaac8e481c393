#include "correction.hpp"

#include <cmath>
#include <limits>

#include "errors.hpp"
#include "experiment.hpp"
#include "table_rows.hpp"

namespace vt {

namespace {

const double nan = std::numeric_limits<double>::quiet_NaN();
const double one_plus_sqrt2 = 1.0 + std::sqrt(2.0);

FlowVector flow_vector(const FlowRecord& c) { return {c.Jx, c.Jy, c.Jx_err, c.Jy_err}; }

}  // namespace

bool resolved(const FlowRecord& c) {
    return c.flag == "ok" && std::isfinite(c.Jx) && std::isfinite(c.Jy) && std::isfinite(c.Jx_err) &&
           std::isfinite(c.Jy_err) && (c.Jx != 0 || c.Jy != 0) && std::isfinite(c.ex) && std::isfinite(c.ey);
}

const std::array<std::pair<int, int>, 8> neighbour_offsets = {
    {{-1, -1}, {0, -1}, {1, -1}, {-1, 0}, {1, 0}, {-1, 1}, {0, 1}, {1, 1}}};

NeighbourSum neighbour_sum(const FlowVector& centre, double ex, double ey,
                           const std::array<FlowVector, 8>& neighbours) {
    double dot_sum = 0, var = 0, ux = 0, uy = 0;
    for (const auto& J : neighbours) {
        const double norm = std::hypot(J.Jx, J.Jy);
        const double hx = J.Jx / norm, hy = J.Jy / norm;
        const double dot = hx * ex + hy * ey;
        dot_sum += dot;
        ux += hx;
        uy += hy;
        // dS/dJ_k = -(e - (Jhat.e) Jhat) / |J_k|
        const double gx = -(ex - dot * hx) / norm, gy = -(ey - dot * hy) / norm;
        var += gx * gx * J.Jx_err * J.Jx_err + gy * gy * J.Jy_err * J.Jy_err;
    }
    // S = -u . e with u = sum Jhat_k and e = R Jhat_c (R: +90 degrees), so
    // dS/dJ_c = -(I - Jhat_c Jhat_c^T) R^T u / |J_c|, R^T (a, b) = (b, -a).
    const double norm = std::hypot(centre.Jx, centre.Jy);
    const double hx = centre.Jx / norm, hy = centre.Jy / norm;
    const double vx = uy, vy = -ux;
    const double proj = hx * vx + hy * vy;
    const double gx = -(vx - proj * hx) / norm, gy = -(vy - proj * hy) / norm;
    var += gx * gx * centre.Jx_err * centre.Jx_err + gy * gy * centre.Jy_err * centre.Jy_err;
    // 0 - sum, not -sum: a parallel field gives +0, not -0.
    return {0.0 - dot_sum, std::sqrt(var)};
}

T0Row correct_cell(const TeffRow& teff, const FlowTable& flow, const CorrectOptions& opt) {
    T0Row r;
    r.i = teff.i;
    r.j = teff.j;
    r.Teff = teff.Teff;
    r.Teff_err = teff.Teff_err;
    r.S = r.denom = r.T0 = r.T0_err = r.S_err = nan;
    const FlowRecord* centre = flow.find(teff.i, teff.j);
    if (!centre) throw std::logic_error("correct_cell: centre cell not in the flow table");

    std::string flow_flag;  // why S cannot be computed, empty if it can
    if (!resolved(*centre)) {
        flow_flag = centre->flag == "ok" ? "flow_unresolved" : centre->flag;
    } else {
        std::array<FlowVector, 8> nb;
        for (std::size_t k = 0; k < 8 && flow_flag.empty(); ++k) {
            const auto [di, dj] = neighbour_offsets[k];
            const FlowRecord* c = flow.find(teff.i + di, teff.j + dj);
            if (!c || !resolved(*c))
                flow_flag = "neighbour_missing";
            else
                nb[k] = flow_vector(*c);
        }
        if (flow_flag.empty()) {
            NeighbourSum ns = neighbour_sum(flow_vector(*centre), centre->ex, centre->ey, nb);
            r.S = ns.S;
            r.S_err = ns.S_err;
            r.denom = 1.0 + ns.S;
        }
    }

    if (std::isnan(teff.Teff)) {
        r.flag = teff.flag;
        return r;
    }
    if (!flow_flag.empty()) {
        r.flag = flow_flag;
        return r;
    }
    const double size = std::fabs(r.denom);
    if (size <= opt.min_denom_sigmas * r.S_err || size < CorrectOptions::denom_floor) {
        r.flag = "unstable_denominator";
        return r;
    }
    r.T0 = teff.Teff * one_plus_sqrt2 / r.denom;
    const double a = one_plus_sqrt2 * teff.Teff_err / r.denom, b = r.T0 * r.S_err / r.denom;
    r.T0_err = std::hypot(a, b);
    r.flag = r.denom < 0 ? "negative_denominator" : teff.flag;
    return r;
}

Spread spread(const std::vector<double>& x, const std::vector<double>& err) {
    Spread s{nan, nan, nan, nan, nan};
    const std::size_t n = x.size();
    if (n < 2) {
        if (n == 1) s.mean = x[0];
        return s;
    }
    auto mean_sd = [](const std::vector<double>& v, std::size_t skip, double& mean, double& sd) {
        double sum = 0;
        std::size_t m = 0;
        for (std::size_t k = 0; k < v.size(); ++k)
            if (k != skip) sum += v[k], ++m;
        mean = sum / static_cast<double>(m);
        double ss = 0;
        for (std::size_t k = 0; k < v.size(); ++k)
            if (k != skip) ss += (v[k] - mean) * (v[k] - mean);
        sd = std::sqrt(ss / static_cast<double>(m - 1));
    };
    double sd;
    mean_sd(x, n, s.mean, sd);
    s.mean_err = sd / std::sqrt(static_cast<double>(n));
    if (s.mean != 0) s.cv = sd / std::fabs(s.mean);
    if (n >= 3 && std::isfinite(s.cv)) {
        std::vector<double> cv_del(n);
        double cv_bar = 0;
        for (std::size_t k = 0; k < n; ++k) {
            double m, d;
            mean_sd(x, k, m, d);
            cv_del[k] = m != 0 ? d / std::fabs(m) : nan;
            cv_bar += cv_del[k];
        }
        cv_bar /= static_cast<double>(n);
        double ss = 0;
        for (double c : cv_del) ss += (c - cv_bar) * (c - cv_bar);
        s.cv_err = std::sqrt(ss * static_cast<double>(n - 1) / static_cast<double>(n));
    }
    double sw = 0, swx = 0;
    bool weights_ok = true;
    for (std::size_t k = 0; k < n; ++k) {
        if (!(err[k] > 0) || !std::isfinite(err[k])) weights_ok = false;
        const double w = 1.0 / (err[k] * err[k]);
        sw += w;
        swx += w * x[k];
    }
    if (weights_ok) {
        const double xw = swx / sw;
        double chi2 = 0;
        for (std::size_t k = 0; k < n; ++k) chi2 += (x[k] - xw) * (x[k] - xw) / (err[k] * err[k]);
        s.chi2_dof = chi2 / static_cast<double>(n - 1);
    }
    return s;
}

T0Summary summarise(const std::vector<T0Row>& rows) {
    std::vector<double> teff, teff_err, t0, t0_err;
    for (const auto& r : rows) {
        if (r.flag != "ok") continue;
        teff.push_back(r.Teff);
        teff_err.push_back(r.Teff_err);
        t0.push_back(r.T0);
        t0_err.push_back(r.T0_err);
    }
    T0Summary s;
    s.cells_used = static_cast<long>(t0.size());
    s.Teff = spread(teff, teff_err);
    s.T0 = spread(t0, t0_err);
    s.flag = s.cells_used >= 3 ? "ok" : "too_few_cells";
    return s;
}

std::vector<T0Row> correct_table(const Table& teff, const FlowTable& flow, const CorrectOptions& opt) {
    require_same_experiment(teff.header, teff.source, flow.header, flow.source);
    const std::vector<TeffRow> cells = teff_rows(teff);
    std::vector<T0Row> out;
    out.reserve(cells.size());
    for (std::size_t r = 0; r < cells.size(); ++r) {
        if (!flow.find(cells[r].i, cells[r].j))
            throw InputError(where_row(teff, r) + ": cell " + cell_name(cells[r].i, cells[r].j) +
                             " is not in the flow table " + flow.source +
                             " (was the teff table measured on this flow?)");
        out.push_back(correct_cell(cells[r], flow, opt));
    }
    return out;
}

void validate(const CorrectOptions& opt) {
    if (!(opt.min_denom_sigmas >= 0) || !std::isfinite(opt.min_denom_sigmas))
        throw InputError("--min-denom-sigmas must be a finite number >= 0, found " +
                         format_double(opt.min_denom_sigmas));
}

T0Table correct_files(const std::string& teff_path, const std::string& flow_path, const CorrectOptions& opt) {
    validate(opt);
    if (teff_path == "-" && flow_path == "-")
        throw InputError("the teff and the flow table cannot both be standard input");
    const Table teff = read_teff_file(teff_path);
    const FlowTable flow = read_flow_table(flow_path);
    T0Table out;
    out.rows = correct_table(teff, flow, opt);
    const std::string sources = teff.source + " and " + flow.source;
    for (const auto& r : out.rows) {
        require_no_infinity(sources, r.i, r.j, t0_columns(), 2, r.numbers());
        require_no_infinity(sources, r.i, r.j, t0_columns(), 9, std::array<double, 1>{r.S_err});
    }
    out.summary = summarise(out.rows);
    for (const Spread& s : {out.summary.Teff, out.summary.T0})
        for (double v : {s.mean, s.mean_err, s.cv, s.cv_err, s.chi2_dof})
            if (std::isinf(v))
                throw InputError(sources + ": the summary over the cells overflows to infinity: the teff values are too large");
    out.header = teff.header;
    out.header.add("correct.min_denom_sigmas", opt.min_denom_sigmas);
    return out;
}

std::string describe(const T0Summary& s) {
    auto pm = [](double v, double e) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.4g +- %.2g", v, e);
        return std::string(buf);
    };
    return std::to_string(s.cells_used) + " cells used; T0 = " + pm(s.T0.mean, s.T0.mean_err) +
           ", CV(T0) = " + pm(s.T0.cv, s.T0.cv_err) + ", CV(Teff) = " + pm(s.Teff.cv, s.Teff.cv_err) +
           (s.flag == "ok" ? "" : " (" + s.flag + ")");
}

const std::vector<std::string>& t0_columns() {
    static const std::vector<std::string> c = {"i",  "j",      "Teff", "Teff_err", "S",
                                               "denom", "T0", "T0_err",  "flag",  "S_err"};
    return c;
}

void write_t0(std::FILE* out, const Header& header, const std::vector<T0Row>& rows,
              const T0Summary& summary) {
    TableWriter w(out, "t0", 1, header, t0_columns());
    for (const auto& r : rows) {
        w.cell(static_cast<long long>(r.i));
        w.cell(static_cast<long long>(r.j));
        for (double v : r.numbers()) w.cell(v);
        w.cell(r.flag);
        w.cell(r.S_err);
        w.end_row();
    }
    std::fprintf(out, "# summary.cells_used %ld\n", summary.cells_used);
    for (const auto& [name, s] : {std::make_pair("Teff", summary.Teff), std::make_pair("T0", summary.T0)}) {
        const std::pair<const char*, double> items[] = {{"mean", s.mean},         {"mean_err", s.mean_err},
                                                        {"cv", s.cv},             {"cv_err", s.cv_err},
                                                        {"chi2_dof", s.chi2_dof}};
        for (const auto& [what, v] : items)
            std::fprintf(out, "# summary.%s_%s %s\n", name, what, format_double(v).c_str());
    }
    std::fprintf(out, "# summary.flag %s\n", summary.flag.c_str());
}

Table read_t0_file(const std::string& path) { return read_table_file(path, "t0", t0_columns()); }

}  // namespace vt
