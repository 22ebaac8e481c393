// Coulomb friction: a disk thrown without spin along a fixed floor slides,
// decelerating at mu g, until it rolls at 2 v0 / 3.
//
// Analysis. On the floor the normal force is m g; while the disk slides the
// Coulomb cap binds, F_t = mu m g, so v falls at mu g and the spin
// (I = m r^2 / 2) grows at 2 mu g / r. Whatever the tangential spring and
// dashpot do, the one tangential impulse J enters both m dv = J and
// I dw = J r (the engine uses the arm r in the torque and in the contact
// velocity v + w r alike), so once the contact sticks (v + w r = 0):
// v = v0 - v0 / 3 = 2 v0 / 3, exactly, and at t = v0 / (3 mu g).
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "dem/engine.hpp"
#include "support/dem_scene.hpp"

namespace {

constexpr double g = 98, mu = 0.5, v0 = 20;

// The uniform scene's disk and contact law (k = 3000, eta = 6, walls x2) on
// a still floor 100 wide; friction mu (0: off).
vt::Scene floor_scene(double friction) {
    return vt_test::paper_scene("uniform", {"particles.count=1", "vessel.width=100", "drive.amplitude=0",
                                            "friction.mu=" + std::to_string(friction)});
}

// The disk resting on the floor at its static overlap m g / k_wall, thrown
// along +x at v0 without spin.
void throw_disk(vt::Engine& e) {
    const vt::Scene& s = e.scene();
    const double r = s.species[0].radius(), k_wall = s.wall_law(0).k;
    e.place(0, 5, r - s.species[0].mass * g / k_wall, v0, 0, 0);
    e.prepare();
}

}  // namespace

TEST_CASE("friction: a sliding disk decelerates at mu g and ends rolling at 2 v0 / 3", "[dem][friction]") {
    const vt::Scene scene = floor_scene(mu);
    REQUIRE(scene.friction());
    REQUIRE(scene.g == g);
    vt::Engine e(scene);
    throw_disk(e);
    const vt::State& s = e.state();
    const double r = scene.species[0].radius();

    // Slide until the contact point stops slipping.
    std::vector<double> t, v;
    while (s.vx[0] + s.w[0] * r > 0) {
        t.push_back(s.t);
        v.push_back(s.vx[0]);
        e.run(1);
        REQUIRE(s.step < 10000);
    }
    const double t_stick = s.t;
    // The slip ends at v0 / (3 mu g), to within the step.
    CHECK(t_stick == Approx(v0 / (3 * mu * g)).margin(2 * scene.dt));

    // The deceleration over the middle 80 % of the sliding phase. There the
    // cap binds at every step and the normal force is m g (the disk starts
    // at its static overlap, at rest vertically), so the only errors are
    // round-off; 1e-6 leaves room for the fit over ~130 points.
    const std::size_t a = t.size() / 10, b = t.size() - t.size() / 10;
    const std::vector<double> tm(t.begin() + a, t.begin() + b), vm(v.begin() + a, v.begin() + b);
    const double deceleration = -vt_test::fitted_slope(tm, vm);
    INFO("deceleration " << deceleration << " over " << tm.size() << " steps");
    CHECK(deceleration == Approx(mu * g).epsilon(1e-6));
    CHECK(std::fabs(s.vy[0]) < 1e-9);  // no vertical motion was excited

    // Let the tangential spring's oscillation die out (its decay time is
    // ~0.1): the disk rolls at 2 v0 / 3, the contact point at rest.
    e.run(static_cast<std::int64_t>(2.0 / scene.dt));
    INFO("rolling speed " << s.vx[0] << ", slip " << s.vx[0] + s.w[0] * r);
    CHECK(s.vx[0] == Approx(2 * v0 / 3).epsilon(0.01));
    CHECK(std::fabs(s.vx[0] + s.w[0] * r) < 1e-6 * v0);
    // Rolling costs nothing: still 2 v0 / 3 a second later.
    const double rolling = s.vx[0];
    e.run(static_cast<std::int64_t>(1.0 / scene.dt));
    CHECK(s.vx[0] == Approx(rolling).epsilon(1e-9));
}

TEST_CASE("friction: without friction the disk slides on for ever", "[dem][friction]") {
    const vt::Scene scene = floor_scene(0);
    REQUIRE_FALSE(scene.friction());
    vt::Engine e(scene);
    throw_disk(e);
    e.run(static_cast<std::int64_t>(1.0 / scene.dt));
    CHECK(e.state().vx[0] == v0);  // no tangential force at all: not even round-off
    CHECK(e.state().w.empty());    // and no rotation state
}
