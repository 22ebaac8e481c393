// Head-on collisions, disk-disk and disk-wall, for every contact type of the
// paper scenes: the measured e and t_c against the analytic values of SPEC
// §3, and the order at which the error falls with dt.
//
// Error model (the tolerances below come from it). A contact begins and ends
// between two steps; the integrator (velocity Verlet, dashpot on the
// predicted velocity v + a dt) integrates each step's force by the
// trapezoidal rule, so the step in which the contact switches on (or off)
// gets the wrong impulse:
// - the dashpot force jumps from 0 to eta v at the switch. With a fraction s
//   of the switching step in contact, the trapezoid gives the impulse
//   eta v dt / 2 where eta v s dt is exact: a relative velocity error
//   eta dt (1/2 - s) / m_eff, at most gamma dt = eta dt / (2 m_eff) per
//   switch. First order, of either sign, zero mean over s. A collision has
//   two switches (in and out) whose phases differ by t_c mod dt, so a single
//   collision's e is off by up to 2 gamma dt = eta dt / m_eff relative
//   (attained when t_c is not a whole number of steps, and near the phases
//   where the exit step wraps round when it is);
// - the spring force k delta is continuous at the switch but has a kink: the
//   trapezoid's impulse error is k v dt^2 s (1 - s) / 2, a relative
//   velocity error (omega0 dt)^2 s (1 - s) / 2 per switch, of opposite sign
//   at entry and exit: |error| <= (omega0 dt)^2 / 8 per collision, zero
//   mean over phases;
// - over phases spread evenly, both switching errors average out and what
//   is left is the scheme's second-order error (the dashpot's predicted
//   velocity v + a dt is second order where the half-step velocity is
//   first).
// So: the phase mean is within 0.5 % at 50 steps per contact and falls as
// dt^2; a single phase is within eta dt / m_eff + (omega0 dt)^2 / 8 relative,
// times (1 + omega0 dt) for the next order of the expansion.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "contact.hpp"
#include "dem/calibrate.hpp"
#include "dem/engine.hpp"
#include "support/dem_scene.hpp"

namespace {

// Enough phases that the sampled mean of the first-order sawtooth (a
// residual up to gamma dt / (2 phases)) is far below the second-order error
// being measured, even at 200 steps per contact.
constexpr int phases = 1024;

struct Expected {
    std::string name;
    double k, eta, m_eff;
};

// The contact types of a paper scene and their laws, written out from
// SPEC §3 (pair: the average of the species' k and eta, m_eff = m_a m_b /
// (m_a + m_b); wall: the species' own values times the wall factor, m_eff =
// m), in the order calibrate_scene lists them.
std::vector<Expected> contact_types(const std::string& scene) {
    if (scene == "uniform") return {{"all-all", 3000, 6, 0.5}, {"all-wall", 6000, 12, 1}};
    return {{"soft-soft", 3200, 10, 0.5},
            {"soft-hard", 2200, 6, 0.5},
            {"hard-hard", 1200, 2, 0.5},
            {"soft-wall", 6400, 20, 1},
            {"hard-wall", 2400, 4, 1}};
}

double rel(double measured, double exact) { return std::fabs(measured / exact - 1); }

// A wide vessel at rest without gravity, the scene's disks to follow: the
// collisions set up by hand below meet nothing else.
const std::string still_vessel =
    "[vessel]\nwidth = 40\nwall_factor = 2\n[drive]\namplitude = 0\nomega = 0\n[gravity]\ng = 0\n";
// Two disks of the uniform scene's law (SPEC §3: t_c = 50 steps).
const std::string two_disks = "[particles]\ncount = 2\n[contact]\nk = 3000\neta = 6\n";

}  // namespace

TEST_CASE("collision: calibration formulas reproduce the paper's numbers", "[dem][collision]") {
    // SPEC §3: t_c = pi / sqrt(k/m_eff - (eta/2m_eff)^2), e = exp(-eta t_c / 2m_eff).
    const vt::Calibration c = vt::calibrate_from_k_eta(3000, 6, 0.5);
    CHECK(c.tc == Approx(M_PI / std::sqrt(6000.0 - 36.0)).epsilon(1e-14));
    CHECK(c.e == Approx(std::exp(-6 * c.tc)).epsilon(1e-14));
    CHECK(c.tc == Approx(0.041).margin(0.0005));  // the paper's t_c = 0.041, e = 0.78
    CHECK(c.e == Approx(0.78).margin(0.005));
    // (e, t_c) -> (k, eta) is the inverse.
    const vt::Calibration back = vt::calibrate_from_e_tc(c.e, c.tc, 0.5);
    CHECK(back.k == Approx(3000).epsilon(1e-12));
    CHECK(back.eta == Approx(6).epsilon(1e-12));
    // Segregated species (section 5): e = 0.67 and 0.88.
    CHECK(vt::calibrate_from_k_eta(3200, 10, 0.5).e == Approx(0.67).margin(0.005));
    CHECK(vt::calibrate_from_k_eta(1200, 2, 0.5).e == Approx(0.88).margin(0.005));
}

TEST_CASE("collision: head_on_collision agrees with a collision set up here", "[dem][collision]") {
    // An independent measurement of the same collision through the public
    // Engine interface: two disks approaching at relative speed 1 in the
    // middle of a wide vessel, the contact beginning `phase` into the first
    // step; e from the velocities after separation.
    const vt::Scene paper = vt_test::paper_scene("uniform");
    const vt::Scene mine = vt_test::scene_from_text(still_vessel + two_disks);
    REQUIRE(mine.dt == paper.dt);
    for (double phase : {0.1, 0.5, 0.9}) {
        vt::Engine e(mine);
        const double gap = mine.dt * phase;
        e.place(0, 20 - 0.5 - gap / 2, 7, 0.5, 0);
        e.place(1, 20 + 0.5 + gap / 2, 7, -0.5, 0);
        e.prepare();
        const vt::State& s = e.state();
        while (s.x[1] - s.x[0] >= 1) e.run(1);  // into contact
        while (s.x[1] - s.x[0] < 1) e.run(1);   // and out
        e.run(1);                               // free flight: the velocity is final
        const double e_here = (s.vx[1] - s.vx[0]) / 1.0;
        const double e_lib = vt::head_on_collision(paper, 0, 0, phase).first;
        INFO("phase " << phase);
        CHECK(e_here == Approx(e_lib).epsilon(1e-9));
        CHECK(s.vx[0] + s.vx[1] == Approx(0).margin(1e-13));  // equal masses: no drift of the centre
    }
}

TEST_CASE("collision: phase-mean e and t_c within 0.5 % at 50 steps per contact", "[dem][collision]") {
    for (const std::string name : {"uniform", "segregated"}) {
        const vt::Scene scene = vt_test::paper_scene(name, {"run.steps_per_contact=50"});
        const auto measured = vt::calibrate_scene(scene, phases);
        const auto expected = contact_types(name);
        REQUIRE(measured.size() == expected.size());
        for (std::size_t c = 0; c < measured.size(); ++c) {
            const auto& m = measured[c];
            const auto& x = expected[c];
            INFO(name << " " << m.name);
            CHECK(m.name == x.name);
            CHECK(m.m_eff == x.m_eff);
            CHECK(m.analytic.k == Approx(x.k).epsilon(1e-14));
            CHECK(m.analytic.eta == Approx(x.eta).epsilon(1e-14));
            const double tc = M_PI / std::sqrt(x.k / x.m_eff - std::pow(x.eta / (2 * x.m_eff), 2));
            const double e = std::exp(-x.eta * tc / (2 * x.m_eff));
            CHECK(m.analytic.tc == Approx(tc).epsilon(1e-13));
            CHECK(m.analytic.e == Approx(e).epsilon(1e-13));
            CHECK(m.rebound);
            CHECK(rel(m.e_mean, e) < 0.005);
            CHECK(rel(m.tc_mean, tc) < 0.005);
        }
    }
}

TEST_CASE("collision: a single phase is within the first-order switching bound", "[dem][collision]") {
    for (const std::string name : {"uniform", "segregated"})
        for (int spc : {25, 50, 100}) {
            const vt::Scene scene = vt_test::paper_scene(name, {"run.steps_per_contact=" + std::to_string(spc)});
            for (const auto& m : vt::calibrate_scene(scene, phases)) {
                const double w0dt = std::sqrt(m.analytic.k / m.m_eff) * scene.dt;
                const double bound =
                    m.analytic.e * (m.analytic.eta * scene.dt / m.m_eff + w0dt * w0dt / 8) * (1 + w0dt);
                INFO(name << " " << m.name << " at " << spc << " steps per contact: worst |e - e_analytic| "
                          << m.e_worst << ", bound " << bound);
                CHECK(m.e_worst <= bound);
            }
        }
}

TEST_CASE("collision: the phase-mean error falls as dt^2", "[dem][collision]") {
    // Phase-mean |e error| and |t_c error| at 25, 50, 100, 200 steps per
    // contact; the log-log slope against dt is the order (claimed: 2).
    const std::vector<int> spcs = {25, 50, 100, 200};
    for (const std::string name : {"uniform", "segregated"}) {
        std::vector<std::vector<double>> err_e, err_tc;
        std::vector<double> log_dt;
        for (int spc : spcs) {
            const vt::Scene scene = vt_test::paper_scene(name, {"run.steps_per_contact=" + std::to_string(spc)});
            log_dt.push_back(std::log(scene.dt));
            const auto measured = vt::calibrate_scene(scene, phases);
            err_e.resize(measured.size());
            err_tc.resize(measured.size());
            for (std::size_t c = 0; c < measured.size(); ++c) {
                err_e[c].push_back(std::log(rel(measured[c].e_mean, measured[c].analytic.e)));
                err_tc[c].push_back(std::log(rel(measured[c].tc_mean, measured[c].analytic.tc)));
            }
        }
        const auto names = contact_types(name);
        for (std::size_t c = 0; c < err_e.size(); ++c) {
            const double order_e = vt_test::fitted_slope(log_dt, err_e[c]);
            const double order_tc = vt_test::fitted_slope(log_dt, err_tc[c]);
            INFO(name << " " << names[c].name << ": order of e " << order_e << ", of t_c " << order_tc);
            CHECK(order_e >= 1.7);
            CHECK(order_e <= 2.5);
            CHECK(order_tc >= 1.7);
            CHECK(order_tc <= 2.5);
        }
    }
}

TEST_CASE("collision: the engine counts the steps in contact, disk-disk and wall", "[dem][collision]") {
    // RunStats' contact counts against the positions each step's forces saw
    // (those after its drift, which state() shows after run(1)): a head-on
    // pair in mid-vessel, then a disk against the left wall, g = 0. Either
    // contact lasts t_c = 50 steps (both laws have k/m_eff = 6000 and
    // eta/2m_eff = 6), so 49 to 51 steps touch, whatever the phase. Every
    // path of the force loop: one species and two (of the same law, each
    // pair then looking up its own), frictionless and with friction,
    // through the per-disk records and without. The constructor's
    // evaluation is counted too.
    const std::string& one = two_disks;
    const std::string two = "[species.a]\ncount = 1\nk = 3000\neta = 6\n[species.b]\ncount = 1\nk = 3000\neta = 6\n";
    for (const std::string& disks : {one, two}) {
        for (const char* friction : {"", "[friction]\nmu = 0.5\n"}) {
            for (const bool records : {true, false}) {
                const vt::Scene scene = vt_test::scene_from_text(still_vessel + disks + friction);
                REQUIRE(scene.multi_species == (disks == two));
                vt::Engine e(scene);
                CHECK(e.stats().evaluations == 1);
                e.use_contact_records(records);
                e.place(0, 20 - 0.5 - 0.3 * scene.dt, 7, 0.5, 0);
                e.place(1, 20 + 0.5 + 0.3 * scene.dt, 7, -0.5, 0);
                e.prepare();
                const vt::State& s = e.state();
                const vt::RunStats before = e.stats();
                std::int64_t touching = 0, steps = 0;
                for (; steps < 200; ++steps) {
                    e.run(1);
                    touching += s.x[1] - s.x[0] < 1;
                }
                INFO((disks == two ? "two species" : "one species")
                     << ", friction '" << friction << "', records " << records);
                CHECK(e.stats().evaluations - before.evaluations == steps);
                CHECK(e.stats().pair_contacts - before.pair_contacts == touching);
                CHECK(touching >= 49);
                CHECK(touching <= 51);
                CHECK(e.stats().wall_contacts == before.wall_contacts);

                // Disk 0 into the left wall, disk 1 far from everything.
                e.place(0, 0.5 + 0.6 * scene.dt, 7, -1, 0);
                e.place(1, 30, 7, 0, 0);
                e.prepare();
                const vt::RunStats wall_before = e.stats();
                std::int64_t in_wall = 0;
                for (int k = 0; k < 200; ++k) {
                    e.run(1);
                    in_wall += s.x[0] < 0.5;
                }
                CHECK(e.stats().wall_contacts - wall_before.wall_contacts == in_wall);
                CHECK(in_wall >= 49);
                CHECK(in_wall <= 51);
                CHECK(e.stats().pair_contacts == wall_before.pair_contacts);
            }
        }
    }
}
