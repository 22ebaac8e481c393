// Conservation laws of the engine: energy with eta = 0, no gravity and a
// fixed vessel; momentum of disk-disk contacts.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "dem/engine.hpp"
#include "support/dem_scene.hpp"
#include "support/gas.hpp"

TEST_CASE("conservation: energy of a frictionless elastic gas over 1e6 steps", "[dem][conservation]") {
    // 50 disks (area fraction 0.10) in a closed 20 x 20 box, every contact
    // elastic (eta = 0), the paper's k with walls x2, no gravity, nothing
    // moving. Velocity Verlet conserves a modified energy; what it does not
    // conserve is the switching of a contact between two steps: the spring's
    // kink gives each collision an energy error of either sign up to
    // 2 (omega0 dt)^2 / 8 of the collision's normal energy (see
    // test_collision.cpp), so the total energy random-walks over the
    // collisions. At 50 steps per contact that walk reaches ~1e-3 over 1e6
    // steps (measured: rms 1.4e-3 over 8 seeds, mean consistent with zero);
    // at 200 steps per contact each collision's error is 16x smaller and the
    // 1e6 steps hold 4x fewer collisions, ~3e-5 expected (measured rms 2.7e-5
    // over 8 seeds). 1e-4 then tests for what is not the method: a drift
    // from a wrong force or energy bookkeeping, or an instability.
    const vt::Scene scene = vt_test::scene_from_text(
        "[vessel]\nwidth = 20\nlid = 20\nside_walls = fixed\nwall_factor = 2\n"
        "[drive]\namplitude = 0\nomega = 0\n[gravity]\ng = 0\n"
        "[particles]\ncount = 50\ndiameter = 1\nmass = 1\n[contact]\nk = 3000\neta = 0\n"
        "[run]\nsteps_per_contact = 200\n");
    REQUIRE_FALSE(scene.friction());
    vt::Engine engine(scene);
    vt_test::place_gas(engine, 7);
    const double e0 = engine.energy();
    REQUIRE(e0 == Approx(25).epsilon(1e-12));  // no contact at the start: 50 x m v^2 / 2
    double worst = 0;
    for (int chunk = 0; chunk < 100; ++chunk) {
        engine.run(10000);
        worst = std::max(worst, std::fabs(engine.energy() / e0 - 1));
    }
    REQUIRE(engine.state().step == 1000000);
    INFO("largest relative energy error at the 100 checkpoints: " << worst);
    CHECK(worst < 1e-4);
    // The gas did collide: disks have had ~70 collisions each.
    CHECK(engine.stats().max_overlap > 0.01);
}

TEST_CASE("conservation: disk-disk contacts conserve momentum to round-off", "[dem][conservation]") {
    // Four disks of two species (different sizes and masses, so that the
    // pair law is averaged and the reduced mass is asymmetric) meet in the
    // middle of a vessel far wider and taller than their cluster: no wall
    // or bottom contact, no gravity. Dissipative, with and without friction.
    const std::string base =
        "[vessel]\nwidth = 200\n[drive]\namplitude = 0\nomega = 0\n[gravity]\ng = 0\n"
        "[species.light]\ncount = 2\ndiameter = 1\nmass = 1\nk = 3000\neta = 6\n"
        "[species.heavy]\ncount = 2\ndiameter = 1.5\nmass = 3.5\nk = 2000\neta = 10\n";
    for (const std::string friction : {"", "[friction]\nmu = 0.5\n"}) {
        const vt::Scene scene = vt_test::scene_from_text(base + friction);
        vt::Engine engine(scene);
        // Converging on (100, 100), off-centre so that the collisions are oblique.
        engine.place(0, 98.7, 100.1, 2.0, 0.3, 1.0);
        engine.place(1, 101.2, 99.8, -1.7, 0.4, -2.0);
        engine.place(2, 100.2, 98.4, 0.1, 1.9, 0.5);
        engine.place(3, 99.9, 101.6, -0.3, -1.2, 0);
        engine.prepare();
        const vt::State& s = engine.state();
        auto momentum = [&](double& px, double& py, double& scale) {
            px = py = scale = 0;
            for (std::size_t k = 0; k < 4; ++k) {
                const double m = scene.species[engine.species_of(k)].mass;
                px += m * s.vx[k];
                py += m * s.vy[k];
                scale += m * std::hypot(s.vx[k], s.vy[k]);
            }
        };
        double px0, py0, scale;
        momentum(px0, py0, scale);
        double worst = 0;
        for (int step = 0; step < 3000; ++step) {
            engine.run(1);
            double px, py, unused;
            momentum(px, py, unused);
            worst = std::max(worst, std::hypot(px - px0, py - py0) / scale);
            for (std::size_t k = 0; k < 4; ++k)
                REQUIRE(std::max(std::fabs(s.x[k] - 100), std::fabs(s.y[k] - 100)) < 90);  // no wall or bottom contact
        }
        INFO((friction.empty() ? "frictionless" : "with friction") << ": largest |dP| / sum |m v| = " << worst);
        CHECK(engine.stats().max_overlap > 0.02);  // they did collide
        CHECK(worst < 1e-12);
    }
}
