// Stiff, elastic, overdamped and violently or gently driven scenes: the
// engine stays accurate where it should, refuses what it cannot integrate,
// and fails with a message naming the step and the particle, never with a
// NaN.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "contact.hpp"
#include "dem/calibrate.hpp"
#include "dem/engine.hpp"
#include "errors.hpp"
#include "support/dem_scene.hpp"

using Catch::Matchers::Contains;

namespace {

constexpr int phases = 1024;  // as in test_collision.cpp

double rel(double measured, double exact) { return std::fabs(measured / exact - 1); }

}  // namespace

TEST_CASE("extreme: k x 1000 with the automatic dt keeps e and t_c within 0.5 %", "[dem][extreme]") {
    const vt::Scene paper = vt_test::paper_scene("uniform");
    // eta as in the paper (e -> 0.992) and eta x sqrt(1000) (the paper's e
    // again, on a contact 1000 times stiffer).
    for (const char* eta : {"6", "189.73665961010275"}) {
        const vt::Scene stiff = vt_test::paper_scene("uniform", {"contact.k=3e6", std::string("contact.eta=") + eta});
        // dt follows the stiffest contact: t_c / 50.
        const vt::Calibration law = vt::calibrate_from_k_eta(3e6, std::stod(eta), 0.5);
        CHECK(stiff.dt == Approx(law.tc / 50).epsilon(1e-12));
        CHECK(stiff.dt < paper.dt / 25);
        for (const auto& m : vt::calibrate_scene(stiff, phases)) {
            INFO("eta " << eta << ", " << m.name << ": e " << m.e_mean << " vs " << m.analytic.e);
            CHECK(rel(m.e_mean, m.analytic.e) < 0.005);
            CHECK(rel(m.tc_mean, m.analytic.tc) < 0.005);
        }
    }
}

TEST_CASE("extreme: fewer than 10 steps per contact are refused", "[dem][extreme]") {
    CHECK_THAT(vt_test::error_message<vt::InputError>([] { vt_test::paper_scene("uniform", {"run.steps_per_contact=9"}); }),
               Contains("run.steps_per_contact") && Contains("9"));
    CHECK_THROWS_AS(vt_test::paper_scene("uniform", {"run.steps_per_contact=0"}), vt::InputError);
    CHECK_THROWS_AS(vt_test::paper_scene("uniform", {"run.steps_per_contact=-50"}), vt::InputError);
    const vt::Scene ten = vt_test::paper_scene("uniform", {"run.steps_per_contact=10"});
    CHECK(ten.dt == Approx(vt::calibrate_from_k_eta(3000, 6, 0.5).tc / 10).epsilon(1e-12));
}

TEST_CASE("extreme: eta = 0 rebounds with e = 1 within the method's error", "[dem][extreme]") {
    // Given as (e, t_c) = (1, 0.04): eta = 0 exactly. Without a dashpot the
    // only error of a collision is the spring's switching kink, at most
    // (omega0 dt)^2 / 8 relative (test_collision.cpp), zero in the mean over
    // phases up to the phase sampling (the per-phase error is continuous and
    // of variation ~(omega0 dt)^2 / 4, so its midpoint mean over `phases`
    // phases is off by at most (omega0 dt)^2 / phases).
    for (const char* wall_factor : {"2", "1"}) {  // 1: the wall's t_c is not a whole number of steps
        const vt::Scene scene = vt_test::scene_from_text(
            std::string("[vessel]\nwidth = 11\nwall_factor = ") + wall_factor +
            "\n[drive]\namplitude = 0\nomega = 0\n[particles]\ncount = 1\n[contact]\ne = 1\ntc = 0.04\n");
        REQUIRE(scene.species[0].law.eta == 0);
        for (const auto& m : vt::calibrate_scene(scene, phases)) {
            const double w0dt = std::sqrt(m.analytic.k / m.m_eff) * scene.dt;
            INFO("wall_factor " << wall_factor << ", " << m.name << ": mean e - 1 = " << m.e_mean - 1
                                << ", worst |e - 1| = " << m.e_worst);
            CHECK(m.analytic.e == 1);
            CHECK(std::fabs(m.e_mean - 1) <= w0dt * w0dt / phases);
            CHECK(m.e_worst <= w0dt * w0dt / 8 * (1 + w0dt));
            CHECK(rel(m.tc_mean, m.analytic.tc) < 0.005);
        }
    }
    // And a whole driven bed of elastic disks runs (the drive heats it
    // without bound; 2e4 steps stay far from any limit).
    vt::Engine bed(vt_test::paper_scene("uniform", {"contact.eta=0"}));
    bed.run(20000);
    CHECK(vt_test::all_finite(bed));
}

TEST_CASE("extreme: above critical damping a dropped disk comes to rest on the floor", "[dem][extreme]") {
    // eta = 200: 2.6 x critical (2 sqrt(k m_eff) = 77.5 for two disks and
    // for a disk on the wall alike). dt then comes from pi / gamma.
    const vt::Scene scene = vt_test::paper_scene(
        "uniform", {"contact.eta=200", "particles.count=1", "drive.amplitude=0", "friction.mu=0"});
    REQUIRE(scene.species[0].law.overdamped);
    CHECK(scene.dt == Approx(M_PI / 200 / 50).epsilon(1e-12));
    vt::Engine e(scene);
    const double r = scene.species[0].radius(), static_overlap = scene.g / scene.wall_law(0).k;
    e.place(0, 5.5, 2 + r, 0, 0);
    e.prepare();
    const vt::State& s = e.state();
    bool touched = false, lost_contact = false;
    // 3 time units: the slow overdamped mode decays at
    // gamma - sqrt(gamma^2 - omega0^2) = 15.6 per unit time on the wall.
    const std::int64_t steps = static_cast<std::int64_t>(3 / scene.dt);
    for (std::int64_t k = 0; k < steps; ++k) {
        e.run(1);
        REQUIRE(vt_test::all_finite(e));
        const bool contact = s.y[0] - e.bottom() < r;
        lost_contact |= touched && !contact;
        touched |= contact;
    }
    CHECK(touched);
    CHECK_FALSE(lost_contact);  // no rebound at all
    INFO("at rest: vy " << s.vy[0] << ", height " << s.y[0] << " vs " << r - static_overlap);
    CHECK(std::fabs(s.vy[0]) < 1e-9);
    CHECK(s.y[0] == Approx(r - static_overlap).margin(1e-9));
    // --calibrate reports no rebound, and no NaN in e.
    for (const auto& m : vt::calibrate_scene(scene, 2)) {
        INFO(m.name);
        CHECK(m.analytic.overdamped);
        CHECK_FALSE(m.rebound);
        CHECK(std::isnan(m.tc_mean));
        CHECK(std::isfinite(m.e_mean));
        CHECK(m.e_mean < 1e-3);
    }
}

TEST_CASE("extreme: at Gamma = 0.5 the bed never leaves the plate", "[dem][extreme]") {
    // Below Gamma = 1 the plate never accelerates downwards faster than g:
    // the bed stays pressed on it, so at every step some disk touches the
    // bottom (the lowest centre is less than a radius above it). The same
    // measure on the paper's Gamma = 1.61 shows the bed taking off.
    auto highest_lowest = [](const vt::Scene& scene) {
        vt::Engine e(scene);
        const std::int64_t settle = static_cast<std::int64_t>(8 / scene.dt);    // ~8 drive periods
        const std::int64_t watch = static_cast<std::int64_t>(6.5 / scene.dt);  // ~6.4 periods
        e.run(settle);
        double worst = 0;
        for (std::int64_t k = 0; k < watch; ++k) {
            e.run(1);
            worst = std::max(worst, vt_test::lowest_height(e));
        }
        REQUIRE(vt_test::all_finite(e));
        return worst;
    };
    const double r = 0.5;
    const vt::Scene gentle = vt_test::paper_scene("uniform", {"drive.amplitude=" + std::to_string(0.5 * 98 / (6.2 * 6.2))});
    REQUIRE(gentle.acceleration() == Approx(0.5).epsilon(1e-6));
    const double gentle_gap = highest_lowest(gentle);
    INFO("Gamma 0.5: highest position of the lowest disk above the bottom " << gentle_gap);
    CHECK(gentle_gap < r);
    const double paper_gap = highest_lowest(vt_test::paper_scene("uniform"));
    INFO("Gamma 1.61: " << paper_gap);
    CHECK(paper_gap > r);  // at some instant no disk touches the plate
}

TEST_CASE("extreme: at Gamma = 6 the bed runs 1e5 steps without NaN", "[dem][extreme]") {
    // Gamma = 6 with the paper's amplitude A = 4.11: omega = sqrt(6 g / A).
    const double omega = std::sqrt(6 * 98 / 4.11);
    vt::Engine e(vt_test::paper_scene("uniform", {"drive.omega=" + std::to_string(omega)}));
    REQUIRE(e.scene().acceleration() == Approx(6).epsilon(1e-6));
    try {
        e.run(100000);
        CHECK(e.state().step == 100000);
        CHECK(vt_test::all_finite(e));
        e.check_state();
    } catch (const vt::RuntimeFailure& f) {
        // The one acceptable stop: a disk thrown out of the open vessel.
        CHECK_THAT(f.what(), Contains("left the vessel") && Contains("particle") && Contains("step"));
    }
}

TEST_CASE("extreme: at Gamma = 6 by amplitude the run stops with a message, not a NaN", "[dem][extreme]") {
    // A = 15.3 at the paper's omega: the bottom moves at up to 95 disk
    // diameters per time unit and the paper's soft wall (k = 6000) cannot
    // stop a disk hitting it within two diameters of overlap. The engine
    // must then stop with RuntimeFailure naming the step and the particle
    // (or, if it copes, run on with finite values).
    vt::Engine e(vt_test::paper_scene("uniform", {"drive.amplitude=15.3"}));
    try {
        e.run(100000);
        CHECK(vt_test::all_finite(e));
    } catch (const vt::RuntimeFailure& f) {
        const std::string what = f.what();
        INFO(what);
        CHECK_THAT(what, Contains("step ") && Contains("particle "));
        CHECK((what.find("left the vessel") != std::string::npos || what.find("run.max_wall_overlap") != std::string::npos));
        CHECK(what.find("nan") == std::string::npos);
    }
}

TEST_CASE("extreme: aborts name the step and the particle", "[dem][extreme]") {
    const vt::Scene scene = vt_test::paper_scene("uniform", {"particles.count=2", "drive.amplitude=0", "run.max_overlap=0.5"});
    SECTION("a NaN") {
        vt::Engine e(scene);
        e.place(1, std::nan(""), 3, 0, 0);
        CHECK_THAT(vt_test::error_message<vt::RuntimeFailure>([&] { e.prepare(); }),
                   Contains("step 0") && Contains("particle 2") && Contains("NaN"));
    }
    SECTION("a NaN arising during the run, at the step it arises") {
        vt::Engine e(scene);
        e.run(100);
        // A blow-up of disk 2's velocity, injected without prepare(): the
        // next drift makes its position NaN, which no other disk's motion
        // need reveal (a stale neighbour list would carry it on silently).
        e.place(1, e.state().x[1], e.state().y[1], std::nan(""), 0);
        CHECK_THAT(vt_test::error_message<vt::RuntimeFailure>([&] { e.run(1000); }),
                   Contains("step 101 ") && Contains("particle 2 ") && Contains("NaN"));
    }
    SECTION("an overlap beyond run.max_overlap") {
        vt::Engine e(scene);
        e.place(0, 5, 3, 0, 0);
        e.place(1, 5.4, 3, 0, 0);  // overlap 0.6 diameters
        CHECK_THAT(vt_test::error_message<vt::RuntimeFailure>([&] { e.prepare(); }),
                   Contains("step 0") && Contains("particle 1") && Contains("particle 2") && Contains("run.max_overlap"));
    }
    SECTION("an overlap growing beyond the limit while running") {
        vt::Engine e(scene);
        e.place(0, 4, 3, 50, 0);  // head-on at relative speed 100: far too fast for k = 3000
        e.place(1, 7, 3, -50, 0);
        e.prepare();
        CHECK_THAT(vt_test::error_message<vt::RuntimeFailure>([&] { e.run(1000); }),
                   Contains("step ") && Contains("run.max_overlap"));
    }
    SECTION("a disk that left the open vessel") {
        vt::Engine e(scene);
        e.place(0, 5, 5000, 0, 0);
        CHECK_THAT(vt_test::error_message<vt::RuntimeFailure>([&] { e.prepare(); }),
                   Contains("particle 1") && Contains("left the vessel"));
    }
}
