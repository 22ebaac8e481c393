#include "einstein.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <tuple>

#include "errors.hpp"
#include "experiment.hpp"
#include "io.hpp"
#include "stats.hpp"
#include "table_rows.hpp"
#include "trajectory.hpp"

namespace vt {

static constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// Every file against the first (the rule: experiment.hpp).
static void require_same_experiment(const Counts& first, const std::vector<Counts>& files) {
    for (const auto& f : files) require_same_experiment(first.header, first.source, f.header, f.source);
}

// ---------------------------------------------------------------- per-cell sums

enum { N, XP, XM, YP, YM, K };  // components of a cell's block sums

// The files' names, for messages.
static std::string names_of(const std::vector<const Counts*>& files) {
    std::vector<std::string> names;
    for (const Counts* f : files) names.push_back(f->source);
    return join(names, ", ");
}

static BlockSums cell_sums(const std::vector<const Counts*>& files, int cell) {
    BlockSums s(K);
    double occupancy = 0;
    for (const Counts* f : files)
        for (int b = 0; b < f->blocks; ++b) {
            const CellCounts& c = f->at(b, cell);
            const double v[K] = {double(c.occupancy), double(c.xp), double(c.xm), double(c.yp), double(c.ym)};
            s.add_block(v);
            occupancy += v[N];
        }
    // Each count is at most 2^53 (read_counts), so that sums are exact; so
    // must their total be, which the flow table also writes as an integer.
    if (occupancy > static_cast<double>(max_count)) {
        const Grid& g = files.front()->grid;
        throw InputError(names_of(files) + ": cell " + cell_name(cell % g.nx + 1, cell / g.nx + 1) +
                         ": the occupancy summed over every block is more than 2^53");
    }
    return s;
}

static std::vector<const Counts*> pointers(const std::vector<Counts>& files) {
    std::vector<const Counts*> p;
    for (const auto& f : files) p.push_back(&f);
    return p;
}

static bool resolved(const Estimate& e) {
    return e.value != 0 && std::fabs(e.value) >= resolve_sigmas * e.error;
}

// ---------------------------------------------------------------- flow

std::vector<FlowRecord> compute_flow(const std::vector<Counts>& base) {
    if (base.empty()) throw InputError("no baseline counts file given");
    require_same_experiment(base.front(), base);
    // The flow of forced runs is allowed (a probe run's flow far from its
    // forced cells is a check), but never mixed with other forcings.
    for (const auto& f : base)
        if (f.header.all("force_cell") != base.front().header.all("force_cell"))
            throw InputError(base.front().source + " and " + f.source +
                             " differ in 'force_cell' (a baseline and a probe run, or probes of other forces): "
                             "their flows cannot be combined");
    const Grid& g = base.front().grid;
    const double ell = g.ell;
    const auto files = pointers(base);

    // Outputs of the statistic, in this order.
    enum { Jx, Jy, Jabs, Pxout, Pyout, Ex, Ey, Pperp, M };
    const BlockStatistic stat = [ell](const double* t, double* out) {
        if (!(t[N] > 0)) {
            std::fill(out, out + M, nan);
            return;
        }
        out[Jx] = ell * (t[XP] - t[XM]) / t[N];
        out[Jy] = ell * (t[YP] - t[YM]) / t[N];
        out[Jabs] = std::hypot(out[Jx], out[Jy]);
        out[Pxout] = (t[XP] + t[XM]) / t[N];
        out[Pyout] = (t[YP] + t[YM]) / t[N];
        const bool dir = out[Jabs] > 0;
        out[Ex] = dir ? -out[Jy] / out[Jabs] + 0.0 : nan;  // + 0.0: no "-0" in the table
        out[Ey] = dir ? out[Jx] / out[Jabs] + 0.0 : nan;
        out[Pperp] = dir ? std::fabs(out[Ex] * out[Pxout] + out[Ey] * out[Pyout]) : nan;
    };

    std::vector<FlowRecord> rows;
    for (int c = 0; c < g.cells(); ++c) {
        const BlockSums sums = cell_sums(files, c);
        FlowRecord r;
        r.i = c % g.nx + 1;
        r.j = c / g.nx + 1;
        r.occupancy = static_cast<long long>(sums.totals()[N]);
        if (r.occupancy == 0) {
            r.flag = "empty";
            rows.push_back(r);
            continue;
        }
        const auto e = jackknife(sums, M, stat);
        r.Jx = e[Jx].value, r.Jx_err = e[Jx].error;
        r.Jy = e[Jy].value, r.Jy_err = e[Jy].error;
        r.Pxout = e[Pxout].value, r.Pyout = e[Pyout].value;
        if (std::isnan(e[Jabs].error) || std::isnan(r.Jx_err) || std::isnan(r.Jy_err)) {
            // The direction exists (if J != 0) but cannot be tested against noise.
            r.flag = "too_few_blocks";
            r.ex = e[Ex].value, r.ey = e[Ey].value, r.Pperp = e[Pperp].value;
        } else if (!resolved(e[Jabs])) {
            r.flag = "flow_unresolved";
        } else {
            r.flag = "ok";
            r.ex = e[Ex].value, r.ey = e[Ey].value;
            r.Pperp = e[Pperp].value, r.Pperp_err = e[Pperp].error;
        }
        rows.push_back(r);
    }
    const std::string names = names_of(files);
    for (const auto& r : rows) require_no_infinity(names, r.i, r.j, flow_table_columns(), 3, r.numbers());
    return rows;
}

// ---------------------------------------------------------------- temps

namespace {
// Rows are keyed, and so ordered, by (j, i, f_over_mg, ex, ey).
using ForceKey = std::tuple<int, int, double, double, double>;
ForceKey key_of(const ForceCell& fc) { return {fc.j, fc.i, fc.f_over_mg, fc.ex, fc.ey}; }

std::map<ForceKey, std::vector<const Counts*>> forced_cells(const std::vector<Counts>& probes, const Grid& g) {
    std::map<ForceKey, std::vector<const Counts*>> out;
    for (const auto& p : probes) {
        const auto lines = p.header.all("force_cell");
        if (lines.empty())
            throw InputError(p.source + ": no force_cell lines: not a probe run (baseline files go after --base)");
        for (const auto& line : lines) {
            const ForceCell fc = parse_force_cell(line, p.source);
            if (!g.inside(fc.i, fc.j))
                throw InputError(p.source + ": force_cell " + line + " is outside the " + std::to_string(g.nx) +
                                 " x " + std::to_string(g.ny) + " grid");
            if (!unit_direction(fc.ex, fc.ey))
                throw InputError(p.source + ": force_cell " + line +
                                 ": the direction (ex, ey) is not a unit vector");
            if (fc.f_over_mg < 0)
                throw InputError(p.source + ": force_cell " + line +
                                 ": f_over_mg < 0 (give the opposite direction instead)");
            out[key_of(fc)].push_back(&p);
        }
    }
    return out;
}
}  // namespace

std::vector<TempsRecord> compute_temps(const std::vector<Counts>& base, const std::vector<Counts>& probes) {
    if (base.empty()) throw InputError("no baseline counts file given (--base)");
    if (probes.empty()) throw InputError("no probe counts file given");
    for (const auto& f : base)
        if (f.header.has("force_cell"))
            throw InputError(f.source + ": given with --base but has force_cell lines (a probe run)");
    require_same_experiment(base.front(), base);
    require_same_experiment(base.front(), probes);
    const Counts& ref = base.front();
    const Grid& g = ref.grid;
    const double ell = g.ell;
    const double mg = ref.header.get_double("mass", ref.source) * ref.header.get_double("gravity", ref.source);
    const auto base_files = pointers(base);

    std::vector<TempsRecord> rows;
    for (const auto& [key, files] : forced_cells(probes, g)) {
        // Plain copies: lambdas below capture them (structured bindings cannot be captured in C++17).
        const int j = std::get<0>(key), i = std::get<1>(key);
        const double f_over_mg = std::get<2>(key), ex = std::get<3>(key), ey = std::get<4>(key);
        const int c = g.index(i, j);
        TempsRecord r;
        r.i = i, r.j = j, r.f_over_mg = f_over_mg, r.f = f_over_mg * mg;
        const BlockSums bs = cell_sums(base_files, c), ps = cell_sums(files, c);
        // Per-block statistics of the two independent samples.
        auto pperp = [&](const double* t) {
            return t[N] > 0 ? std::fabs(ex * (t[XP] + t[XM]) + ey * (t[YP] + t[YM])) / t[N] : nan;
        };
        auto jperp = [&](const double* t) {
            return t[N] > 0 ? ell * (ex * (t[XP] - t[XM]) + ey * (t[YP] - t[YM])) / t[N] + 0.0 : nan;
        };
        auto temperature = [&](double P, double J) { return J != 0 ? 0.5 * r.f * P * ell * ell / J : nan; };
        const Estimate P = jackknife(bs, 1, [&](const double* t, double* out) { out[0] = pperp(t); })[0];
        const Estimate J = jackknife(ps, 1, [&](const double* t, double* out) { out[0] = jperp(t); })[0];
        r.Pperp = P.value, r.Jperp = J.value, r.Jperp_err = J.error;
        if (std::isnan(P.value) || std::isnan(J.value)) {
            r.flag = "empty";
            rows.push_back(r);
            continue;
        }
        const double T = temperature(P.value, J.value);
        if (std::isnan(P.error) || std::isnan(J.error)) {
            r.flag = "too_few_blocks";
            r.T = T;
        } else if (!resolved(J)) {
            r.flag = "drift_unresolved";
        } else if (J.value < 0) {
            r.flag = "drift_negative";
        } else {
            const Estimate Tb = jackknife(bs, 1, [&](const double* t, double* out) {
                out[0] = temperature(pperp(t), J.value);
            })[0];
            const Estimate Tp = jackknife(ps, 1, [&](const double* t, double* out) {
                out[0] = temperature(P.value, jperp(t));
            })[0];
            r.flag = "ok";
            r.T = T;
            r.T_err = quadrature(Tb.error, Tp.error);
        }
        rows.push_back(r);
    }
    std::vector<const Counts*> all = base_files;
    for (const auto& p : probes) all.push_back(&p);
    const std::string names = names_of(all);
    for (const auto& r : rows) require_no_infinity(names, r.i, r.j, temps_table_columns(), 2, r.numbers());
    return rows;
}

// ---------------------------------------------------------------- header

Header einstein_header(const std::vector<Counts>& base, const std::vector<Counts>& probes) {
    Header h = base.front().header;
    auto role = [&h](const std::vector<Counts>& files, const std::string& name) {
        long long blocks = 0;
        for (const auto& f : files) {
            h.add(name + "_file", f.source);
            blocks += f.blocks;
        }
        h.add(name + "_blocks", std::to_string(blocks));
    };
    role(base, "base");
    if (!probes.empty()) {
        role(probes, "probe");
        std::set<std::string> seen;
        for (const auto& p : probes)
            for (const auto& line : p.header.all("force_cell"))
                if (seen.insert(line).second) h.add("force_cell", line);
    }
    return h;
}

}  // namespace vt
