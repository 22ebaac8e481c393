// The external force of a probe run acts on exactly the disks whose centre
// is in a forced cell (vessel frame), with magnitude (f/mg) m g along e.
#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>
#include <unistd.h>

#include "dem/engine.hpp"
#include "errors.hpp"
#include "probe.hpp"

namespace {

vt::Scene two_disks() {
    char path[] = "/tmp/vt-probe-scene-XXXXXX";
    const int fd = mkstemp(path);
    REQUIRE(fd >= 0);
    close(fd);
    std::ofstream(path) << "[vessel]\nwidth = 11\n[drive]\namplitude = 0.5\nomega = 3\n"
                           "[particles]\ncount = 2\n[contact]\nk = 3000\neta = 6\n[cells]\nnx = 11\nny = 13\n";
    vt::Scene s = vt::load_scene(path);
    std::remove(path);
    return s;
}

}  // namespace

TEST_CASE("a forced cell pushes the disks inside it, and only those", "[probe]") {
    const vt::Scene scene = two_disks();
    const vt::ForceCell fc{3, 4, 0.6, 0.8, 0.5};
    vt::Engine e(scene, {fc});
    // The bottom is at A sin(0) = 0 at t = 0: cell (3,4) is x in [2,3), h in [3,4).
    e.place(0, 2.5, 3.5, 0, 0);
    e.place(1, 7.5, 3.5, 0, 0);
    e.prepare();
    const double f = 0.5 * 1 * 98;
    CHECK(e.state().ax[0] == Approx(f * 0.6).epsilon(1e-14));
    CHECK(e.state().ay[0] == Approx(f * 0.8 - 98).epsilon(1e-14));
    CHECK(e.state().ax[1] == 0);
    CHECK(e.state().ay[1] == Approx(-98).epsilon(1e-14));
}

TEST_CASE("the forced cell follows the bottom (vessel frame)", "[probe]") {
    const vt::Scene scene = two_disks();
    vt::Engine e(scene, {{3, 1, 1, 0, 0.5}});
    // Near the top of the stroke (y_b ~ 0.5) a disk 0.9 above the bottom
    // is at lab height ~1.4: vessel row 1 (forced) but lab row 2.
    e.run(static_cast<std::int64_t>(0.5 / scene.dt));  // t = 0.5, y_b = 0.5 sin(1.5) = 0.499
    REQUIRE(e.bottom() > 0.45);
    e.place(0, 2.5, e.bottom() + 0.9, 0, e.bottom_velocity());
    e.place(1, 7.5, 8, 0, 0);
    e.prepare();
    CHECK(e.state().ax[0] == Approx(0.5 * 98).epsilon(1e-14));
}

TEST_CASE("forced cells are checked against the grid and each other", "[probe]") {
    const vt::Scene scene = two_disks();
    vt::ProbeRequest r;
    r.f_over_mg = 0.1;
    r.direction = vt::parse_direction("3,4");
    CHECK(r.direction->first == Approx(0.6));
    r.cells = vt::parse_cell_list("4,4 7,4");
    const auto cells = vt::forced_cells(scene, r).forced;
    REQUIRE(cells.size() == 2);
    CHECK(cells[1].i == 7);
    CHECK(cells[1].ey == Approx(0.8));
    r.cells = vt::parse_cell_list("4,4 6,4");
    CHECK_THROWS_AS(vt::forced_cells(scene, r), vt::InputError);
    r.cells = vt::parse_cell_list("0,4");
    CHECK_THROWS_AS(vt::forced_cells(scene, r), vt::InputError);
}
