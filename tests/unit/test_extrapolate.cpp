// extrap: the weighted straight-line fit, its flags and the teff table (the
// check that temps files are of one experiment: test_experiment.cpp). Expected values come from the closed-form weighted least-squares
// formulas, written out here independently of GSL.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <optional>

#include "errors.hpp"
#include "extrapolate.hpp"

using vt::TempsRecord;

namespace {

// A temps row with the fields the fit reads.
TempsRecord point(int i, int j, double f, double T, double T_err) {
    TempsRecord p;
    p.i = i, p.j = j, p.f = f, p.T = T, p.T_err = T_err, p.flag = "ok";
    return p;
}

std::vector<TempsRecord> points_of(int i, int j, const std::vector<std::array<double, 3>>& fts) {
    std::vector<TempsRecord> out;
    for (const auto& p : fts) out.push_back(point(i, j, p[0], p[1], p[2]));
    return out;
}

// Closed-form weighted LSQ of y = a + b x with weights w = 1/sigma^2.
struct Closed {
    double a, b, var_a, var_b, chi2;
};
Closed closed_form(const std::vector<TempsRecord>& pts) {
    double S = 0, Sx = 0, Sy = 0, Sxx = 0, Sxy = 0;
    for (const auto& p : pts) {
        const double w = 1 / (p.T_err * p.T_err);
        S += w, Sx += w * p.f, Sy += w * p.T, Sxx += w * p.f * p.f, Sxy += w * p.f * p.T;
    }
    const double D = S * Sxx - Sx * Sx;
    Closed c{(Sxx * Sy - Sx * Sxy) / D, (S * Sxy - Sx * Sy) / D, Sxx / D, S / D, 0};
    for (const auto& p : pts) c.chi2 += std::pow((p.T - c.a - c.b * p.f) / p.T_err, 2);
    return c;
}

const vt::ExtrapOptions defaults;

}  // namespace

TEST_CASE("extrap: points on an exact line give back its intercept and slope") {
    // T = 2.5 + 0.13 f at the paper's four forces (f = f_over_mg * 98), unequal errors.
    std::vector<TempsRecord> pts;
    const double sig[] = {0.05, 0.1, 0.2, 0.07};
    int k = 0;
    for (double fmg : {0.1, 0.2, 0.4, 0.5}) {
        const double f = fmg * 98;
        pts.push_back(point(5, 3, f, 2.5 + 0.13 * f, sig[k++]));
    }
    auto r = vt::fit_cell(5, 3, pts, defaults);
    CHECK(r.flag == "ok");
    CHECK(r.n == 4);
    CHECK(r.Teff == Approx(2.5).epsilon(1e-12));
    CHECK(r.slope == Approx(0.13).epsilon(1e-12));
    CHECK(r.chi2_dof == Approx(0).margin(1e-20));
    CHECK(r.i == 5);
    CHECK(r.j == 3);
}

TEST_CASE("extrap: a weighted fit equals the closed-form weighted least squares") {
    auto pts = points_of(4, 6, {{{1, 3.1, 0.1}}, {{2, 3.5, 0.2}}, {{4, 4.6, 0.15}}, {{5, 4.9, 0.3}}});
    const Closed c = closed_form(pts);
    vt::ExtrapOptions plain;
    plain.model_weights = false;
    auto r = vt::fit_cell(4, 6, pts, plain);
    CHECK(r.flag == "ok");
    CHECK(r.Teff == Approx(c.a).epsilon(1e-12));
    CHECK(r.slope == Approx(c.b).epsilon(1e-12));
    CHECK(r.Teff_err == Approx(std::sqrt(c.var_a)).epsilon(1e-12));
    CHECK(r.slope_err == Approx(std::sqrt(c.var_b)).epsilon(1e-12));
    CHECK(r.chi2_dof == Approx(c.chi2 / 2).epsilon(1e-10));
    CHECK(r.n == 4);
}

TEST_CASE("extrap: fewer than two usable forces gives too_few_forces and nan") {
    SECTION("one point") {
        auto r = vt::fit_cell(1, 1, points_of(1, 1, {{{9.8, 3, 0.1}}}), defaults);
        CHECK(r.flag == "too_few_forces");
        CHECK(r.n == 1);
        CHECK(std::isnan(r.Teff));
        CHECK(std::isnan(r.Teff_err));
        CHECK(std::isnan(r.slope));
        CHECK(std::isnan(r.chi2_dof));
    }
    SECTION("two replicas of one force") {
        auto r = vt::fit_cell(1, 1, points_of(1, 1, {{{9.8, 3, 0.1}}, {{9.8, 3.2, 0.1}}}), defaults);
        CHECK(r.flag == "too_few_forces");
        CHECK(r.n == 2);
        CHECK(std::isnan(r.Teff));
    }
    SECTION("the other forces flagged, nan or without an error") {
        auto pts = points_of(1, 1, {{{9.8, 3, 0.1}}, {{19.6, 3.2, 0.1}}, {{39.2, 3.4, 0.1}}, {{49, 3.5, 0}}});
        pts[1].flag = "drift_negative";
        pts[2].T = std::nan("");
        auto r = vt::fit_cell(1, 1, pts, defaults);
        CHECK(r.flag == "too_few_forces");
        CHECK(r.n == 1);
    }
}

TEST_CASE("extrap: two forces fit exactly: chi2_dof is nan but Teff is valid") {
    auto pts = points_of(2, 2, {{{1, 2.5, 0.1}}, {{2, 3.0, 0.1}}});
    auto r = vt::fit_cell(2, 2, pts, defaults);
    CHECK(r.flag == "ok");
    CHECK(r.Teff == Approx(2.0).epsilon(1e-12));
    CHECK(r.slope == Approx(0.5).epsilon(1e-12));
    // S = 200, Sx = 300, Sxx = 500, D = 10000.
    CHECK(r.Teff_err == Approx(std::sqrt(0.05)).epsilon(1e-12));
    CHECK(r.slope_err == Approx(std::sqrt(0.02)).epsilon(1e-12));
    CHECK(std::isnan(r.chi2_dof));
}

TEST_CASE("extrap: large_error when Teff_err/Teff exceeds --max-rel-error") {
    // Same line as above with errors 1: Teff_err = sqrt(5) ~ 2.24 > 0.5 * 2.
    auto pts = points_of(2, 2, {{{1, 2.5, 1}}, {{2, 3.0, 1}}});
    CHECK(vt::fit_cell(2, 2, pts, defaults).flag == "large_error");
    vt::ExtrapOptions loose;
    loose.max_rel_error = 1.2;  // sqrt(5)/2 = 1.118 < 1.2
    auto r = vt::fit_cell(2, 2, pts, loose);
    CHECK(r.flag == "ok");
    CHECK(r.Teff == Approx(2.0).epsilon(1e-12));
}

TEST_CASE("extrap: nonpositive_teff and poor_fit") {
    SECTION("a steep line through positive T with a negative intercept") {
        auto r = vt::fit_cell(1, 1, points_of(1, 1, {{{1, 1, 0.01}}, {{2, 3, 0.01}}}), defaults);
        CHECK(r.Teff == Approx(-1).epsilon(1e-12));
        CHECK(r.flag == "nonpositive_teff");
    }
    SECTION("points far off a line") {
        auto pts = points_of(1, 1, {{{1, 3, 0.01}}, {{2, 4, 0.01}}, {{3, 3, 0.01}}, {{4, 4, 0.01}}});
        auto r = vt::fit_cell(1, 1, pts, defaults);
        CHECK(r.chi2_dof > 1000);
        CHECK(r.flag == "poor_fit");
        vt::ExtrapOptions never;
        never.min_p_value = 0;
        CHECK(vt::fit_cell(1, 1, pts, never).flag == "ok");
    }
}

TEST_CASE("extrap: cells are grouped, ordered by (j, i), and --drop-flagged drops") {
    std::vector<TempsRecord> pts;
    for (auto p : points_of(5, 4, {{{1, 2.5, 0.1}}, {{2, 3.0, 0.1}}})) pts.push_back(p);
    for (auto p : points_of(6, 3, {{{1, 2.0, 0.1}}})) pts.push_back(p);
    for (auto p : points_of(4, 4, {{{2, 2.0, 0.1}}, {{1, 1.5, 0.1}}})) pts.push_back(p);
    auto rows = vt::extrapolate(pts, defaults);
    REQUIRE(rows.size() == 3);
    CHECK((rows[0].i == 6 && rows[0].j == 3));
    CHECK(rows[0].flag == "too_few_forces");
    CHECK((rows[1].i == 4 && rows[1].j == 4));
    CHECK(rows[1].Teff == Approx(1.0).epsilon(1e-12));
    CHECK((rows[2].i == 5 && rows[2].j == 4));
    vt::ExtrapOptions drop;
    drop.drop_flagged = true;
    auto kept = vt::extrapolate(pts, drop);
    REQUIRE(kept.size() == 2);
    CHECK(kept[0].flag == "ok");
    CHECK(kept[1].flag == "ok");
}

TEST_CASE("extrap: the teff table reads back what was written") {
    vt::Header h;
    h.add("scene.cells.nx", "11");
    std::vector<vt::TeffRow> rows = {{5, 3, 2.25, 0.125, -0.013, 0.002, 0.7, 4, "ok"},
                                     {6, 3, NAN, NAN, NAN, NAN, NAN, 1, "too_few_forces"}};
    std::FILE* f = std::tmpfile();
    REQUIRE(f);
    vt::write_teff(f, h, rows);
    std::rewind(f);
    vt::Table t = vt::read_table(f, "mem.teff", "teff", vt::teff_columns());
    std::fclose(f);
    auto back = vt::teff_rows(t);
    REQUIRE(back.size() == 2);
    CHECK(back[0].Teff == 2.25);
    CHECK(back[0].slope == -0.013);
    CHECK(back[0].n == 4);
    CHECK(back[1].flag == "too_few_forces");
    CHECK(std::isnan(back[1].Teff));
    CHECK(t.header.find("scene.cells.nx") == std::optional<std::string>("11"));
}

TEST_CASE("extrap: with errors taken at the line the fit is its own fixed point") {
    // The default weights are 1 / (sigma_i line(f_i) / T_i)^2 with the line
    // the fit itself: refitting with those weights, in closed form, must give
    // the same line back, and it differs from the plain fit off an exact line.
    auto pts = points_of(4, 6, {{{1, 3.1, 0.1}}, {{2, 3.5, 0.2}}, {{4, 4.6, 0.15}}, {{5, 4.9, 0.3}}});
    auto r = vt::fit_cell(4, 6, pts, defaults);
    REQUIRE(r.flag == "ok");
    auto at_line = pts;
    for (auto& p : at_line) p.T_err *= (r.Teff + r.slope * p.f) / p.T;
    const Closed c = closed_form(at_line);
    CHECK(r.Teff == Approx(c.a).epsilon(1e-10));
    CHECK(r.slope == Approx(c.b).epsilon(1e-10));
    CHECK(r.Teff_err == Approx(std::sqrt(c.var_a)).epsilon(1e-9));
    CHECK(r.chi2_dof == Approx(c.chi2 / 2).epsilon(1e-8));
    CHECK(std::fabs(r.Teff - closed_form(pts).a) > 1e-6);
}

TEST_CASE("extrap: errors proportional to T do not bias Teff low") {
    // T(f) = 2 exactly at every force, each point off by a relative
    // fluctuation +-20 % with error 20 % of its own value: plain weights
    // favour the low points, weights at the line do not (symmetric pairs).
    std::vector<TempsRecord> pts;
    for (double f : {0.1, 0.2, 0.4, 0.5})
        for (double d : {-0.2, 0.2}) pts.push_back(point(3, 3, f, 2 * (1 + d), 0.2 * 2 * (1 + d)));
    vt::ExtrapOptions plain;
    plain.model_weights = false;
    const double biased = vt::fit_cell(3, 3, pts, plain).Teff;
    const double fixed = vt::fit_cell(3, 3, pts, defaults).Teff;
    CHECK(biased < 2 * 0.95);  // plain: 1/sigma^2 weights pull towards 1.6
    CHECK(fixed == Approx(2).epsilon(0.02));
}
