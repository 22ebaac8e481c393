// correct: S over the 8 neighbours, T0, the flags, the error propagation
// (checked against finite differences and a fixed-seed Monte Carlo) and the
// summary statistics (checked against hand computations).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <map>
#include <random>

#include "correction.hpp"
#include "errors.hpp"

using vt::FlowVector;

namespace {

const double pi = std::acos(-1.0);
const double c12 = 1 + std::sqrt(2.0);

FlowVector polar(double magnitude, double degrees, double err = 0) {
    const double a = degrees * pi / 180;
    return {magnitude * std::cos(a), magnitude * std::sin(a), err, err};
}

// A flow field on an nx x ny grid, every cell "ok" unless changed; as a flow
// table the way einstein writes it (e_perp = (-Jy, Jx)/|J|).
struct Field {
    int nx, ny;
    std::map<std::pair<int, int>, FlowVector> J;
    std::map<std::pair<int, int>, std::string> flag;

    Field(int nx_, int ny_, FlowVector all) : nx(nx_), ny(ny_) {
        for (int i = 1; i <= nx; ++i)
            for (int j = 1; j <= ny; ++j) J[{i, j}] = all;
    }
    vt::FlowTable table(const std::string& name = "mem.flow") const {
        vt::FlowTable t;
        t.source = name;
        t.grid.nx = nx;
        t.grid.ny = ny;
        for (const auto& [cell, v] : J) {
            const double norm = std::hypot(v.Jx, v.Jy);
            auto it = flag.find(cell);
            vt::FlowRecord r;
            r.i = cell.first, r.j = cell.second, r.occupancy = 100;
            r.Jx = v.Jx, r.Jx_err = v.Jx_err, r.Jy = v.Jy, r.Jy_err = v.Jy_err;
            r.Pxout = r.Pyout = r.Pperp = 0.1, r.Pperp_err = 0.01;
            r.ex = norm > 0 ? -v.Jy / norm : NAN;
            r.ey = norm > 0 ? v.Jx / norm : NAN;
            r.flag = it == flag.end() ? "ok" : it->second;
            t.add(r, name);
        }
        return t;
    }
};

vt::TeffRow teff(int i, int j, double T, double err, std::string flag = "ok") {
    return {i, j, T, err, -0.01, 0.001, 1.0, 4, std::move(flag)};
}

vt::T0Row correct(const Field& field, const vt::TeffRow& t, vt::CorrectOptions opt = {}) {
    return vt::correct_cell(t, field.table(), opt);
}

// The neighbour J vectors of (i,j) in neighbour_offsets order.
std::array<FlowVector, 8> neighbours(const Field& f, int i, int j) {
    std::array<FlowVector, 8> nb;
    for (std::size_t k = 0; k < 8; ++k)
        nb[k] = f.J.at({i + vt::neighbour_offsets[k].first, j + vt::neighbour_offsets[k].second});
    return nb;
}

}  // namespace

TEST_CASE("correct: a perfectly parallel flow field gives S = 0 and T0 = Teff (1 + sqrt 2)") {
    Field field(3, 3, {0.3, 0, 0.01, 0.002});
    field.J[{1, 3}] = {0.05, 0, 0.01, 0.002};  // magnitudes may differ; only directions count
    field.J[{3, 2}] = {1.7, 0, 0.01, 0.002};
    auto r = correct(field, teff(2, 2, 2.0, 0.1));
    CHECK(r.S == 0);
    CHECK(!std::signbit(r.S));
    CHECK(r.denom == 1);
    CHECK(r.T0 == 2.0 * c12);
    CHECK(r.flag == "ok");
    CHECK(r.Teff == 2.0);
    CHECK(r.Teff_err == 0.1);
}

TEST_CASE("correct: a hand-built field with known neighbour angles gives S and T0") {
    // Centre flow at angle alpha, so e_perp is at alpha + 90 degrees; neighbour
    // k at alpha + phi_k has Jhat_k . e_perp = sin(phi_k): S = -sum sin(phi_k).
    for (double alpha : {0.0, 37.0, -120.0}) {
        Field field(3, 3, polar(0.2, alpha));
        const double phi[8] = {10, -20, 35, 0, 60, -45, 15, 5};
        const double mag[8] = {0.1, 0.3, 0.2, 0.05, 0.4, 0.25, 0.15, 0.2};
        double expected_S = 0;
        for (std::size_t k = 0; k < 8; ++k) {
            field.J[{2 + vt::neighbour_offsets[k].first, 2 + vt::neighbour_offsets[k].second}] =
                polar(mag[k], alpha + phi[k]);
            expected_S -= std::sin(phi[k] * pi / 180);
        }
        auto r = correct(field, teff(2, 2, 3.0, 0.2));
        INFO("alpha " << alpha);
        CHECK(r.S == Approx(expected_S).margin(1e-14));
        CHECK(r.denom == Approx(1 + expected_S).margin(1e-14));
        CHECK(r.T0 == Approx(3.0 * c12 / (1 + expected_S)).epsilon(1e-13));
        CHECK(r.flag == "ok");
        CHECK(r.S_err == 0);  // no flow errors given
        CHECK(r.T0_err == Approx(c12 * 0.2 / (1 + expected_S)).epsilon(1e-13));
    }
}

TEST_CASE("correct: a cell at the grid edge or next to an unresolved cell gives neighbour_missing") {
    Field field(4, 4, {0.3, 0, 0.01, 0.01});
    SECTION("edge") {
        for (auto [i, j] : {std::pair{1, 2}, {4, 3}, {2, 1}, {3, 4}, {1, 1}}) {
            auto r = correct(field, teff(i, j, 2.0, 0.1));
            CHECK(r.flag == "neighbour_missing");
            CHECK(std::isnan(r.S));
            CHECK(std::isnan(r.T0));
            CHECK(std::isnan(r.T0_err));
        }
    }
    SECTION("an empty, an unresolved or a zero-flow neighbour") {
        field.flag[{3, 3}] = "empty";
        CHECK(correct(field, teff(2, 2, 2.0, 0.1)).flag == "neighbour_missing");
        field.flag.clear();
        field.flag[{1, 2}] = "flow_unresolved";
        CHECK(correct(field, teff(2, 2, 2.0, 0.1)).flag == "neighbour_missing");
        field.flag.clear();
        field.J[{2, 3}] = {0, 0, 0.01, 0.01};
        CHECK(correct(field, teff(2, 2, 2.0, 0.1)).flag == "neighbour_missing");
    }
}

TEST_CASE("correct: 1 + S near 0 gives unstable_denominator, never inf") {
    Field field(3, 3, {0.3, 0, 0, 0});
    SECTION("exactly zero, no errors") {
        field.J[{3, 3}] = {0, 0.3, 0, 0};  // Jhat . e_perp = 1: S = -1
        auto r = correct(field, teff(2, 2, 2.0, 0.1));
        CHECK(r.S == -1);
        CHECK(r.denom == 0);
        CHECK(r.flag == "unstable_denominator");
        CHECK(std::isnan(r.T0));
        CHECK(!std::isinf(r.T0));
        CHECK(std::isnan(r.T0_err));
    }
    SECTION("0.2 away from zero: stable without errors, unstable with them") {
        // One neighbour at asin(0.8) from the flow: S = -0.8, denom = 0.2.
        field.J[{3, 3}] = polar(0.3, std::asin(0.8) * 180 / pi);
        auto r = correct(field, teff(2, 2, 2.0, 0.1));
        CHECK(r.denom == Approx(0.2).epsilon(1e-12));
        CHECK(r.flag == "ok");
        CHECK(r.T0 == Approx(2.0 * c12 / 0.2).epsilon(1e-12));
        // Jy errors of the parallel neighbours move S by sigma/|J| each.
        for (auto& [cell, J] : field.J) J.Jy_err = 0.01;
        auto u = correct(field, teff(2, 2, 2.0, 0.1));
        CHECK(u.S_err > 0.2 / 3);
        CHECK(u.flag == "unstable_denominator");
        CHECK(std::isnan(u.T0));
        vt::CorrectOptions lax;
        lax.min_denom_sigmas = 0.5;
        CHECK(correct(field, teff(2, 2, 2.0, 0.1), lax).flag == "ok");
    }
    SECTION("clearly negative") {
        field.J[{3, 3}] = {0, 0.3, 0, 0};
        field.J[{1, 3}] = {0, 0.3, 0, 0};  // S = -2, denom = -1
        auto r = correct(field, teff(2, 2, 2.0, 0.1));
        CHECK(r.denom == -1);
        CHECK(r.flag == "negative_denominator");
        CHECK(r.T0 == Approx(-2.0 * c12).epsilon(1e-14));
    }
}

TEST_CASE("correct: flags of the teff and of the centre's flow are carried") {
    Field field(3, 3, {0.3, 0, 0.01, 0.01});
    auto nan_teff = teff(2, 2, NAN, NAN, "too_few_forces");
    auto r = correct(field, nan_teff);
    CHECK(r.flag == "too_few_forces");
    CHECK(std::isnan(r.T0));
    CHECK(r.S == 0);  // S is still reported
    auto large = correct(field, teff(2, 2, 2.0, 1.5, "large_error"));
    CHECK(large.flag == "large_error");
    CHECK(large.T0 == Approx(2.0 * c12).epsilon(1e-14));
    field.flag[{2, 2}] = "empty";
    CHECK(correct(field, teff(2, 2, 2.0, 0.1)).flag == "empty");
    field.flag.clear();
    field.J[{2, 2}] = {0, 0, 0.01, 0.01};
    CHECK(correct(field, teff(2, 2, 2.0, 0.1)).flag == "flow_unresolved");
}

namespace {

// A generic small field: the centre at 75 degrees, the neighbours at other
// angles and magnitudes, every error different; S = -0.16, away from -1.
Field generic_field() {
    Field field(3, 3, {0, 0, 0, 0});
    const double phi[8] = {-30, 10, 25, -15, 40, -5, 20, -35};
    for (std::size_t k = 0; k < 8; ++k) {
        const int i = 2 + vt::neighbour_offsets[k].first, j = 2 + vt::neighbour_offsets[k].second;
        FlowVector J = polar(0.15 + 0.04 * k, 75 + phi[k]);
        J.Jx_err = 0.001 + 0.0003 * i;
        J.Jy_err = 0.0008 + 0.0004 * j;
        field.J[{i, j}] = J;
    }
    field.J[{2, 2}] = polar(0.25, 75, 0.0015);
    return field;
}

// S as a function of all 18 flow components, e_perp recomputed from the centre.
double S_of(FlowVector c, const std::array<FlowVector, 8>& nb) {
    const double n = std::hypot(c.Jx, c.Jy);
    return vt::neighbour_sum(c, -c.Jy / n, c.Jx / n, nb).S;
}

// The generic field's centre cell, corrected with Teff = 2.0 +- 0.15: the
// case both error checks below perturb.
struct GenericCase {
    Field field = generic_field();
    FlowVector centre = field.J.at({2, 2});
    std::array<FlowVector, 8> nb = neighbours(field, 2, 2);
    double Teff = 2.0, Teff_err = 0.15;
    vt::T0Row r = correct(field, teff(2, 2, Teff, Teff_err));
};

}  // namespace

TEST_CASE("correct: the linearised error of S and T0 matches finite differences") {
    const GenericCase generic;
    const auto& [field, centre, nb, Teff, Teff_err, r] = generic;
    REQUIRE(r.flag == "ok");
    REQUIRE(r.S_err > 0);

    // Central differences of S along each component, times that component's error.
    const double h = 1e-6;
    double var_S = 0;
    for (int which = -1; which < 8; ++which)
        for (int comp = 0; comp < 2; ++comp) {
            auto shifted = [&](double d) {  // C++17 lambdas cannot capture structured bindings
                FlowVector c = generic.centre;
                auto n = generic.nb;
                FlowVector& v = which < 0 ? c : n[which];
                (comp == 0 ? v.Jx : v.Jy) += d;
                return S_of(c, n);
            };
            const FlowVector& v = which < 0 ? centre : nb[which];
            const double sigma = comp == 0 ? v.Jx_err : v.Jy_err;
            const double dS = (shifted(h) - shifted(-h)) / (2 * h);
            var_S += dS * dS * sigma * sigma;
        }
    CHECK(r.S_err == Approx(std::sqrt(var_S)).epsilon(1e-6));
    // T0 = Teff c / (1 + S): d/dTeff = c/(1+S), d/dS = -T0/(1+S).
    const double denom = 1 + S_of(centre, nb);
    const double T0 = Teff * c12 / denom;
    const double expected = std::sqrt(std::pow(c12 * Teff_err / denom, 2) + std::pow(T0 / denom, 2) * var_S);
    CHECK(r.T0 == Approx(T0).epsilon(1e-12));
    CHECK(r.T0_err == Approx(expected).epsilon(1e-6));
}

TEST_CASE("correct: the error of T0 matches a fixed-seed Monte Carlo for small errors") {
    const GenericCase generic;
    const auto& [field, centre, nb, Teff, Teff_err, r] = generic;
    REQUIRE(r.flag == "ok");

    std::mt19937_64 rng(12345);
    std::normal_distribution<double> g(0, 1);
    const int N = 40000;
    double sum = 0, sum2 = 0;
    for (int n = 0; n < N; ++n) {
        FlowVector c = centre;
        c.Jx += g(rng) * centre.Jx_err;
        c.Jy += g(rng) * centre.Jy_err;
        auto k = nb;
        for (auto& v : k) {
            v.Jx += g(rng) * v.Jx_err;
            v.Jy += g(rng) * v.Jy_err;
        }
        const double t0 = (Teff + g(rng) * Teff_err) * c12 / (1 + S_of(c, k));
        sum += t0;
        sum2 += t0 * t0;
    }
    const double sd = std::sqrt(sum2 / N - (sum / N) * (sum / N));
    // The sample sd has a relative error 1/sqrt(2N) = 0.35%; the rest is the
    // non-linearity of 1/(1+S), second order in S_err/(1+S) ~ 0.07 here.
    CHECK(r.T0_err == Approx(sd).epsilon(0.03));
    CHECK(sum / N == Approx(r.T0).epsilon(0.01));  // the bias of 1/(1+S) is second order
}

TEST_CASE("correct: spread of values by hand") {
    // x = 1 2 3 4: mean 2.5, sd sqrt(5/3); delete-one CVs by hand.
    const std::vector<double> x = {1, 2, 3, 4}, e = {1, 1, 1, 1};
    auto s = vt::spread(x, e);
    const double sd = std::sqrt(5.0 / 3);
    CHECK(s.mean == 2.5);
    CHECK(s.mean_err == Approx(sd / 2).epsilon(1e-14));
    CHECK(s.cv == Approx(sd / 2.5).epsilon(1e-14));
    const double r73 = std::sqrt(7.0 / 3);
    const double cv[4] = {1.0 / 3, r73 / (8.0 / 3), r73 / (7.0 / 3), 0.5};
    const double bar = (cv[0] + cv[1] + cv[2] + cv[3]) / 4;
    double ss = 0;
    for (double c : cv) ss += (c - bar) * (c - bar);
    CHECK(s.cv_err == Approx(std::sqrt(ss * 3 / 4)).epsilon(1e-12));
    CHECK(s.chi2_dof == Approx(5.0 / 3).epsilon(1e-14));  // chi2 = sum (x - 2.5)^2 = 5, dof 3

    auto two = vt::spread({1, 3}, {1, 1});
    CHECK(two.mean == 2);
    CHECK(two.cv == Approx(std::sqrt(2.0) / 2).epsilon(1e-14));
    CHECK(std::isnan(two.cv_err));  // a jackknife of one-cell sets has no spread
    CHECK(std::isnan(vt::spread({3}, {1}).mean_err));
}

TEST_CASE("correct: the summary uses only cells flagged ok") {
    std::vector<vt::T0Row> rows(5);
    const double T0[5] = {4, 5, 6, 100, NAN};
    const char* flags[5] = {"ok", "ok", "ok", "large_error", "neighbour_missing"};
    for (int k = 0; k < 5; ++k) {
        rows[k].T0 = T0[k];
        rows[k].T0_err = 0.5;
        rows[k].Teff = T0[k] / c12;
        rows[k].Teff_err = 0.2;
        rows[k].flag = flags[k];
    }
    auto s = vt::summarise(rows);
    CHECK(s.cells_used == 3);
    CHECK(s.T0.mean == 5);
    CHECK(s.T0.mean_err == Approx(1 / std::sqrt(3.0)).epsilon(1e-14));
    CHECK(s.T0.cv == Approx(0.2).epsilon(1e-14));
    CHECK(s.Teff.cv == Approx(0.2).epsilon(1e-14));  // Teff proportional to T0 here
    CHECK(s.flag == "ok");
    rows[2].flag = "unstable_denominator";
    CHECK(vt::summarise(rows).flag == "too_few_cells");
}

TEST_CASE("correct: refusals — a cell not in the flow table, another scene") {
    Field field(3, 3, {0.3, 0, 0.01, 0.01});
    vt::FlowTable flow = field.table("base.flow");
    vt::Table t;
    t.kind = "teff";
    t.source = "run.teff";
    t.columns = vt::teff_columns();
    t.rows = {{"2", "2", "2", "0.1", "0", "0", "nan", "2", "ok"},
              {"5", "2", "2", "0.1", "0", "0", "nan", "2", "ok"}};
    t.row_lines = {4, 5};
    CHECK_THROWS_WITH(vt::correct_table(t, flow, {}), Catch::Contains("run.teff:5") &&
                                                           Catch::Contains("base.flow") &&
                                                           Catch::Contains("(5,2)"));
    t.rows.pop_back();
    CHECK(vt::correct_table(t, flow, {}).size() == 1);
    t.header.add("scene.cells.nx", "3");
    flow.header.add("scene.cells.nx", "4");
    CHECK_THROWS_WITH(vt::correct_table(t, flow, {}),
                      Catch::Contains("run.teff") && Catch::Contains("base.flow") &&
                          Catch::Contains("scene.cells.nx"));
}

TEST_CASE("correct: the t0 table reads back, summary lines included") {
    Field field(3, 3, {0.3, 0, 0.01, 0.01});
    std::vector<vt::T0Row> rows = {correct(field, teff(2, 2, 2.0, 0.1)),
                                   correct(field, teff(1, 1, 2.0, 0.1))};
    auto s = vt::summarise(rows);
    vt::Header h;
    h.add("scene.cells.nx", "3");
    std::FILE* f = std::tmpfile();
    REQUIRE(f);
    vt::write_t0(f, h, rows, s);
    std::rewind(f);
    vt::Table t = vt::read_table(f, "mem.t0", "t0", vt::t0_columns());
    std::fclose(f);
    REQUIRE(t.rows.size() == 2);
    CHECK(t.number(0, t.column("T0")) == rows[0].T0);
    CHECK(t.number(0, t.column("S_err")) == rows[0].S_err);
    CHECK(t.rows[1][t.column("flag")] == "neighbour_missing");
    CHECK(t.header.get("summary.cells_used", "t0") == "1");
    CHECK(t.header.get_double("summary.T0_mean", "t0") == rows[0].T0);
    CHECK(t.header.get("summary.T0_mean_err", "t0") == "nan");
    CHECK(t.header.get("summary.flag", "t0") == "too_few_cells");
}
