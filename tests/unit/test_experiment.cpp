// The one "same experiment" rule (lib/experiment.hpp) that einstein, extrap
// and correct apply between their input tables.
#include <catch2/catch.hpp>

#include "errors.hpp"
#include "experiment.hpp"

TEST_CASE("experiment: tables of different scenes or grids are refused, naming both and the key") {
    vt::Header a, b;
    for (auto* h : {&a, &b}) {
        h->add("scene.cells.nx", "11");
        h->add("scene.run.seed", h == &a ? "1" : "2");  // replicas may differ in seed and duration
        h->add("scene.run.duration", h == &a ? "100" : "400");
        h->add("command", h == &a ? "einstein x" : "einstein y");
        h->add("force_cell", h == &a ? "5 3 0 1 0.1" : "5 3 0 1 0.2");
        h->add("grid", "11 13 1 vessel");
        h->add("species", "a 100 0.5 1");
        h->add("species_filter", "all");
        h->add("blocks", h == &a ? "10" : "20");
    }
    CHECK_NOTHROW(vt::require_same_experiment(a, "A.temps", b, "B.temps"));
    SECTION("a scene key differs: both files, the key and both values") {
        b.set("scene.cells.nx", "12");
        CHECK_THROWS_WITH(vt::require_same_experiment(a, "A.temps", b, "B.temps"),
                          Catch::Contains("A.temps and B.temps describe different scenes or grids: "
                                          "'scene.cells.nx' is '11' in A.temps but '12' in B.temps"));
    }
    SECTION("the grid differs") {
        b.set("grid", "11 13 1 lab");
        CHECK_THROWS_WITH(vt::require_same_experiment(a, "A.temps", b, "B.temps"), Catch::Contains("'grid'"));
    }
    SECTION("a species line more") {
        b.add("species", "b 50 0.5 1");
        CHECK_THROWS_AS(vt::require_same_experiment(a, "A.temps", b, "B.temps"), vt::InputError);
    }
    SECTION("the same species lines in another order") {
        a.add("species", "b 50 0.5 1");
        vt::Header c;
        for (const auto& [k, v] : a.entries())
            if (k != "species") c.add(k, v);
        c.add("species", "b 50 0.5 1");
        c.add("species", "a 100 0.5 1");
        CHECK_THROWS_WITH(vt::require_same_experiment(a, "A.temps", c, "C.temps"), Catch::Contains("'species'"));
    }
    SECTION("another species filter") {
        b.set("species_filter", "a");
        CHECK_THROWS_WITH(vt::require_same_experiment(a, "A.temps", b, "B.temps"),
                          Catch::Contains("'species_filter'"));
    }
    SECTION("a scene key in one file only") {
        b.add("scene.friction.mu", "0.5");
        CHECK_THROWS_WITH(vt::require_same_experiment(a, "A.temps", b, "B.temps"),
                          Catch::Contains("scene.friction.mu") && Catch::Contains("(no such line) in A.temps"));
    }
    SECTION("another run setting than the seed and the duration") {
        b.add("scene.run.sample_every", "20");
        CHECK_THROWS_WITH(vt::require_same_experiment(a, "A.temps", b, "B.temps"),
                          Catch::Contains("'scene.run.sample_every'"));
    }
}
