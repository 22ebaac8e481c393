// Scene files (SPEC §4): the paper scenes' values, the documented defaults,
// overrides, the derived time step, the echo into stream headers, and the
// refusals (unknown key, missing key, contradictory pair), each naming the key.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "contact.hpp"
#include "errors.hpp"
#include "header.hpp"
#include "scene.hpp"
#include "support/dem_scene.hpp"

using Catch::Matchers::Contains;

namespace {

// The smallest complete scene: every required key and nothing else.
const std::string minimal =
    "[vessel]\nwidth = 8\n[drive]\namplitude = 1\nomega = 5\n"
    "[particles]\ncount = 10\n[contact]\nk = 3000\neta = 6\n";

std::string input_error(const std::string& ini, const std::vector<std::string>& overrides = {}) {
    return vt_test::error_message<vt::InputError>([&] { vt_test::scene_from_text(ini, overrides); });
}

std::string echoed(const vt::Scene& s, const std::string& key) {
    const auto v = s.echo().find("scene." + key);
    return v ? *v : "(missing)";
}

}  // namespace

TEST_CASE("scene: the paper scenes hold the paper's values", "[dem][scene]") {
    const vt::Scene u = vt_test::paper_scene("uniform");
    CHECK(u.width == 11);
    CHECK(u.wall_factor == 2);
    CHECK(u.amplitude == 4.11);
    CHECK(u.omega == 6.2);
    CHECK(u.g == 98);
    REQUIRE(u.species.size() == 1);
    CHECK_FALSE(u.multi_species);
    CHECK(u.particles() == 100);
    CHECK(u.species[0].diameter == 1);
    CHECK(u.species[0].mass == 1);
    CHECK(u.species[0].law.k == 3000);
    CHECK(u.species[0].law.eta == 6);
    CHECK(u.mu == 0.5);
    CHECK(u.steps_per_contact == 50);
    CHECK(u.acceleration() == Approx(4.11 * 6.2 * 6.2 / 98).epsilon(1e-14));  // 1.61, not the quoted 1.51
    CHECK(u.grid.nx == 11);
    CHECK(u.grid.ny == 13);
    CHECK(u.grid.ell == 1);
    CHECK(u.grid.vessel_frame);
    CHECK((u.region.i_min == 4 && u.region.i_max == 8 && u.region.j_min == 3 && u.region.j_max == 9));

    const vt::Scene u6 = vt_test::paper_scene("uniform-omega6");
    CHECK(u6.omega == 6.0);
    CHECK(u6.acceleration() == Approx(1.51).margin(0.005));

    const vt::Scene s = vt_test::paper_scene("segregated");
    REQUIRE(s.species.size() == 2);
    CHECK(s.multi_species);
    CHECK(s.species[0].name == "soft");
    CHECK(s.species[1].name == "hard");
    CHECK(s.species[0].count == 50);
    CHECK(s.species[1].count == 50);
    CHECK(s.species[0].law.e == Approx(0.67).margin(0.005));
    CHECK(s.species[1].law.e == Approx(0.88).margin(0.005));
    CHECK(s.acceleration() == Approx(1.62).margin(0.01));
    CHECK((s.region.i_min == 3 && s.region.i_max == 9 && s.region.j_min == 2 && s.region.j_max == 9));
    // Species pairs average k and eta; a disk on a wall takes its own values times the wall factor.
    CHECK(s.pair_law(0, 1).k == 2200);
    CHECK(s.pair_law(0, 1).eta == 6);
    CHECK(s.pair_law(1, 0).k == 2200);
    CHECK(s.wall_law(0).k == 6400);
    CHECK(s.wall_law(0).eta == 20);
    CHECK(s.wall_law(1).k == 2400);
    CHECK(s.wall_law(1).eta == 4);
}

TEST_CASE("scene: what a scene leaves out has its documented default", "[dem][scene]") {
    const vt::Scene s = vt_test::scene_from_text(minimal);
    CHECK(s.g == 98);
    CHECK(s.wall_factor == 1);
    CHECK(s.side_walls_move);
    CHECK(std::isnan(s.lid));
    CHECK_FALSE(s.friction());  // no [friction]: frictionless
    CHECK(s.species[0].diameter == 1);
    CHECK(s.species[0].mass == 1);
    CHECK(s.steps_per_contact == 50);
    CHECK(s.sample_every == 2);
    CHECK(s.seed == 1);
    CHECK(s.equilibrate == 0);
    CHECK(s.duration == 0);
    CHECK(s.grid.ell == 1);
    CHECK(s.grid.nx == 8);  // width / ell
    CHECK(s.grid.ny == 8);
    CHECK(s.grid.vessel_frame);
    CHECK((s.region.i_min == 1 && s.region.i_max == 8 && s.region.j_min == 1 && s.region.j_max == 8));
}

TEST_CASE("scene: dt comes from the stiffest contact, walls included", "[dem][scene]") {
    // Disk-disk: k = 3000, eta = 6, m_eff = 1/2. Disk-wall: k and eta times
    // the wall factor, m_eff = 1: at wall factor 2 the two coincide, above
    // it the wall is the stiffer.
    const double tc_pair = vt::calibrate_from_k_eta(3000, 6, 0.5).tc;
    const vt::Scene soft_walls = vt_test::scene_from_text(minimal);
    CHECK(soft_walls.dt == Approx(tc_pair / 50).epsilon(1e-14));
    CHECK(soft_walls.stiffest == "all-all");
    const vt::Scene stiff_walls = vt_test::scene_from_text(minimal, {"vessel.wall_factor=8", "run.steps_per_contact=20"});
    CHECK(stiff_walls.dt == Approx(vt::calibrate_from_k_eta(24000, 48, 1).tc / 20).epsilon(1e-14));
    CHECK(stiff_walls.stiffest == "all-wall");
    // Two species: the stiffer pair sets it.
    const vt::Scene seg = vt_test::paper_scene("segregated");
    CHECK(seg.dt == Approx(vt::calibrate_from_k_eta(3200, 10, 0.5).tc / 50).epsilon(1e-14));
}

TEST_CASE("scene: (e, t_c) is an alternative to (k, eta)", "[dem][scene]") {
    const vt::Calibration c = vt::calibrate_from_k_eta(3000, 6, 0.5);
    const vt::Scene s = vt_test::scene_from_text(
        "[vessel]\nwidth = 8\n[drive]\namplitude = 1\nomega = 5\n[particles]\ncount = 10\n[contact]\ne = " +
        vt::format_double(c.e) + "\ntc = " + vt::format_double(c.tc) + "\n");
    CHECK(s.species[0].law.k == Approx(3000).epsilon(1e-12));
    CHECK(s.species[0].law.eta == Approx(6).epsilon(1e-12));
}

TEST_CASE("scene: overrides replace keys in order", "[dem][scene]") {
    const vt::Scene s = vt_test::paper_scene("uniform", {"friction.mu=0", "run.seed=7", "run.seed=8", "cells.region=1 11 1 13"});
    CHECK_FALSE(s.friction());
    CHECK(s.seed == 8);
    CHECK(s.region.i_max == 11);
    // An override may add a key the file leaves out.
    CHECK(vt_test::scene_from_text(minimal, {"friction.mu=0.3"}).mu == 0.3);
    CHECK_THAT(vt_test::error_message<vt::InputError>([] { vt_test::paper_scene("uniform", {"friction.muu=0"}); }),
               Contains("friction.muu"));
    CHECK_THAT(vt_test::error_message<vt::InputError>([] { vt_test::paper_scene("uniform", {"friction.mu"}); }),
               Contains("friction.mu") && Contains("section.key=value"));
}

TEST_CASE("scene: every resolved value is echoed and reads back exactly", "[dem][scene]") {
    const vt::Scene s = vt_test::paper_scene("uniform");
    CHECK(echoed(s, "vessel.width") == "11");
    CHECK(echoed(s, "cells.nx") == "11");
    CHECK(echoed(s, "cells.ny") == "13");
    CHECK(echoed(s, "cells.ell") == "1");
    CHECK(echoed(s, "cells.frame") == "vessel");
    CHECK(echoed(s, "cells.region") == "4 8 3 9");
    CHECK(echoed(s, "run.seed") == "1");
    CHECK(echoed(s, "contact.k") == "3000");
    CHECK(echoed(s, "friction.mu") == "0.5");
    CHECK(vt::parse_double(echoed(s, "derived.dt"), "echo") == s.dt);
    CHECK(vt::parse_double(echoed(s, "derived.Gamma"), "echo") == s.acceleration());
    CHECK(vt::parse_double(echoed(s, "contact.e"), "echo") == s.species[0].law.e);
    const vt::Scene seg = vt_test::paper_scene("segregated");
    CHECK(echoed(seg, "species.soft.count") == "50");
    CHECK(echoed(seg, "species.hard.k") == "1200");
    // Every echoed key is "scene.<section>.<key>".
    const vt::Header echo = seg.echo();
    for (const auto& [key, value] : echo.entries()) {
        INFO(key << " " << value);
        CHECK(key.rfind("scene.", 0) == 0);
        CHECK_FALSE(value.empty());
    }
}

TEST_CASE("scene: an unknown key is refused, naming the key and its line", "[dem][scene]") {
    const std::string msg = input_error(minimal + "[friction]\nmu = 0.5\nmuu = 0.4\n");
    CHECK_THAT(msg, Contains("friction.muu") && Contains(":13:"));
    CHECK_THAT(input_error(minimal + "[gravity]\nG = 98\n"), Contains("gravity.G"));
    CHECK_THAT(input_error(minimal + "[drift]\nspeed = 1\n"), Contains("drift.speed"));
    CHECK_THAT(input_error(minimal + "[species.a]\ncolour = red\n"), Contains("species.a.colour"));
}

TEST_CASE("scene: a line that is neither a section nor a key is refused, naming it and its line", "[dem][scene]") {
    CHECK_THAT(input_error(minimal + "[friction\nmu = 0.5\n"),
               Contains(":11: expected '[section]' or 'key = value', found '[friction'"));
    CHECK_THAT(input_error(minimal + "  mu 0.5   # no '='\n"), Contains(":11:") && Contains("found 'mu 0.5'"));
    // Boost's own message would never be finished: it replaces its
    // placeholder %invalid_line% by a line that holds it (a fuzzer's find).
    CHECK_THAT(input_error(minimal + "count%invalid_line%]\n"), Contains(":11:") && Contains("found 'count%invalid_line%]'"));
}

TEST_CASE("scene: a missing required key is refused, naming the key", "[dem][scene]") {
    CHECK_THAT(input_error("[drive]\namplitude = 1\nomega = 5\n[particles]\ncount = 10\n[contact]\nk = 3000\neta = 6\n"),
               Contains("vessel.width"));
    CHECK_THAT(input_error("[vessel]\nwidth = 8\n[drive]\nomega = 5\n[particles]\ncount = 10\n[contact]\nk = 3000\neta = 6\n"),
               Contains("drive.amplitude"));
    CHECK_THAT(input_error("[vessel]\nwidth = 8\n[drive]\namplitude = 1\nomega = 5\n[contact]\nk = 3000\neta = 6\n"),
               Contains("particles.count"));
    CHECK_THAT(input_error("[vessel]\nwidth = 8\n[drive]\namplitude = 1\nomega = 5\n[particles]\ncount = 10\n[contact]\nk = 3000\n"),
               Contains("contact.eta"));
    CHECK_THAT(input_error("[vessel]\nwidth = 8\n[drive]\namplitude = 1\nomega = 5\n[particles]\ncount = 10\n"),
               Contains("contact.k"));
    CHECK_THAT(input_error("[vessel]\nwidth = 8\n[drive]\namplitude = 1\nomega = 5\n[particles]\ncount = 10\n[contact]\ne = 0.8\n"),
               Contains("contact.tc"));
    CHECK_THAT(input_error("[vessel]\nwidth = 8\n[drive]\namplitude = 1\nomega = 5\n[species.a]\nk = 3000\neta = 6\n"),
               Contains("species.a.count"));
}

TEST_CASE("scene: a contradictory pair is refused, naming both keys", "[dem][scene]") {
    CHECK_THAT(input_error(minimal + "e = 0.8\n"), Contains("contact.k") && Contains("contact.e"));
    CHECK_THAT(input_error(minimal, {"contact.tc=0.04"}), Contains("contact.tc") && Contains("contact.k"));
    CHECK_THAT(input_error("[vessel]\nwidth = 8\n[drive]\namplitude = 1\nomega = 5\n"
                           "[species.a]\ncount = 5\nk = 3000\neta = 6\ntc = 0.04\n"),
               Contains("species.a.tc") && Contains("species.a.k"));
    CHECK_THAT(input_error(minimal + "[species.a]\ncount = 5\nk = 3000\neta = 6\n"), Contains("[particles]") && Contains("[species"));
}

TEST_CASE("scene: bad values are refused, naming the key", "[dem][scene]") {
    CHECK_THAT(input_error(minimal, {"vessel.width=-1"}), Contains("vessel.width"));
    CHECK_THAT(input_error(minimal, {"vessel.width=wide"}), Contains("vessel.width"));
    CHECK_THAT(input_error(minimal, {"particles.count=0"}), Contains("particles.count"));
    CHECK_THAT(input_error(minimal, {"contact.eta=-1"}), Contains("contact.eta"));
    CHECK_THAT(input_error(minimal, {"friction.mu=-0.1"}), Contains("friction.mu"));
    CHECK_THAT(input_error(minimal, {"cells.region=1 9 1 8"}), Contains("cells.region"));
    CHECK_THAT(input_error(minimal, {"cells.frame=boat"}), Contains("cells.frame"));
    CHECK_THAT(input_error(minimal, {"run.sample_every=0"}), Contains("run.sample_every"));
    CHECK_THAT(input_error(minimal + "[run]\nseed = 1\nseed = 2\n"), Contains("run.seed") && Contains("twice"));
    const std::string e_law = "[vessel]\nwidth = 8\n[drive]\namplitude = 1\nomega = 5\n[particles]\ncount = 10\n[contact]\ntc = 0.04\n";
    CHECK_THAT(input_error(e_law + "e = 0\n"), Contains("contact.e"));
    CHECK_THAT(input_error(e_law + "e = 1.1\n"), Contains("contact.e"));
    CHECK_THAT(vt_test::error_message<vt::InputError>([] { vt::load_scene("/nonexistent/scene.ini"); }),
               Contains("/nonexistent/scene.ini"));
}
