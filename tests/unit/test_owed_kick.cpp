// The closing half kick left owed between run() calls (Engine::Velocities):
// 1. runs that leave it owed, paid by the next run or by settle(), give the
//    bits of runs that pay it at once, in every variant of the step loop
//    (friction or not, one species or two, external forces), though the
//    owing engine holds the last step's forces where the paying one holds
//    accelerations (the next step's sweep or settle() divides them);
// 2. while it is owed, whatever would read the velocities refuses, and
//    positions, step and time are there to read;
// 3. place() and prepare() pay it before they change the state.
#include <catch2/catch.hpp>

#include <stdexcept>
#include <vector>

#include "checkpoint.hpp"
#include "dem/engine.hpp"
#include "support/dem_scene.hpp"
#include "support/same_state.hpp"

using vt_test::check_same_state;

TEST_CASE("owed kick: runs that owe the closing half kick give the bits of runs that pay it", "[dem]") {
    for (const vt_test::LoopVariant& c : vt_test::step_loop_variants()) {
        INFO(c.name);
        vt::Engine paid(c.scene, c.forced), owed(c.scene, c.forced);
        // Through the landing and into the shaken bed, in calls of a frame's
        // length; the owing engine pays now and then, by a run and by settle().
        for (int call = 0; call < 4000; ++call) {
            paid.run(2);
            owed.run(2, call % 1000 == 500 ? vt::Engine::Velocities::whole : vt::Engine::Velocities::owed);
        }
        REQUIRE(owed.kick_owed());
        std::vector<float> fa(2 * paid.size()), fb(2 * owed.size());
        paid.frame(fa.data(), false);
        owed.frame(fb.data(), false);  // positions only: no kick needed
        CHECK(fa == fb);
        CHECK(owed.step() == paid.state().step);
        CHECK(owed.time() == paid.state().t);
        owed.settle();
        CHECK_FALSE(owed.kick_owed());
        check_same_state(paid, owed);
        // And on from a paid state, the first step with its single opening kick.
        paid.run(3);
        owed.run(3, vt::Engine::Velocities::owed);
        owed.run(0);  // nothing to step: pays what is owed
        check_same_state(paid, owed);
    }
}

TEST_CASE("owed kick: what reads the velocities refuses while the kick is owed", "[dem]") {
    vt::Engine e(vt_test::paper_scene("uniform"));
    e.run(10, vt::Engine::Velocities::owed);
    REQUIRE(e.kick_owed());
    std::vector<float> frame(4 * e.size());
    CHECK_THROWS_AS(e.state(), std::logic_error);
    CHECK_THROWS_AS(e.energy(), std::logic_error);
    CHECK_THROWS_AS(e.frame(frame.data(), true), std::logic_error);
    vt::CheckpointWriter w("dem");
    CHECK_THROWS_AS(e.save(w), std::logic_error);
    CHECK_NOTHROW(e.frame(frame.data(), false));
    CHECK(e.step() == 10);
    e.settle();
    CHECK_NOTHROW(e.state());
    CHECK_NOTHROW(e.energy());
    CHECK_NOTHROW(e.save(w));
}

TEST_CASE("owed kick: place() and prepare() pay it first", "[dem]") {
    for (const char* mu : {"friction.mu=0", "friction.mu=0.5"}) {
        INFO(mu);
        const vt::Scene scene = vt_test::paper_scene("uniform", {mu});
        vt::Engine paid(scene), owed(scene);
        paid.run(5000);
        owed.run(5000, vt::Engine::Velocities::owed);
        // Disk 0 put back where it is, with a new velocity; the others keep theirs.
        const double x = paid.state().x[0], y = paid.state().y[0];
        paid.place(0, x, y, 0.25, -0.5, 0.1);
        owed.place(0, x, y, 0.25, -0.5, 0.1);
        CHECK_FALSE(owed.kick_owed());
        check_same_state(paid, owed);
        paid.run(100);
        owed.run(100, vt::Engine::Velocities::owed);
        paid.prepare();
        owed.prepare();
        check_same_state(paid, owed);
    }
}
