// The Verlet neighbour list: no contact is ever missed.
// 1. The engine, through its forces: at every step of dense, violent runs
//    the accelerations equal those of a brute-force O(N^2) evaluation of
//    SPEC §3's normal law over every pair and wall. A pair in contact that
//    were missing from the list would lack its force.
// 2. Neighbours itself, driven by random motion: every pair closer than the
//    cutoff is listed, in canonical order, after every update, whether or
//    not it rebuilt, with displacements in any frame; the tangential
//    history of a pair survives a rebuild.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>
#include <vector>

#include "dem/engine.hpp"
#include "dem/neighbours.hpp"
#include "rng.hpp"
#include "support/dem_scene.hpp"

namespace {

// Brute-force accelerations of the frictionless engine state after a step:
// positions x, y; dashpots on the predicted velocity p = v_half + a_old dt/2,
// with v_half = v - a_new dt/2. `scale` receives, per disk, the sum of the
// magnitudes of the terms, for the round-off tolerance.
void brute_force(const vt::Engine& e, const std::vector<double>& ax_old, const std::vector<double>& ay_old,
                 std::vector<double>& ax, std::vector<double>& ay, std::vector<double>& scale) {
    const vt::State& s = e.state();
    const vt::Scene& sc = e.scene();
    const std::size_t n = e.size();
    const double h = sc.dt / 2;
    std::vector<double> px(n), py(n);
    for (std::size_t k = 0; k < n; ++k) {
        px[k] = s.vx[k] - h * s.ax[k] + h * ax_old[k];
        py[k] = s.vy[k] - h * s.ay[k] + h * ay_old[k];
    }
    std::vector<double> fx(n, 0), fy(n, 0);
    scale.assign(n, 0);
    auto add = [&](std::size_t k, double f, double nx, double ny) {  // force f (-n) on disk k
        fx[k] -= f * nx;
        fy[k] -= f * ny;
        scale[k] += std::fabs(f);
    };
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j) {
            const double dx = s.x[j] - s.x[i], dy = s.y[j] - s.y[i];
            const double reach = e.radius()[i] + e.radius()[j];
            if (dx * dx + dy * dy >= reach * reach) continue;
            const double d = std::sqrt(dx * dx + dy * dy);
            const vt::ContactLaw law = sc.pair_law(e.species_of(i), e.species_of(j));
            const double nx = dx / d, ny = dy / d;
            const double f = law.k * (reach - d) - law.eta * ((px[j] - px[i]) * nx + (py[j] - py[i]) * ny);
            add(i, f, nx, ny);    // on i: -f n
            add(j, -f, nx, ny);   // on j: +f n
        }
    const double yb = e.bottom(), vb = e.bottom_velocity();
    for (std::size_t k = 0; k < n; ++k) {
        const double r = e.radius()[k];
        const vt::ContactLaw law = sc.wall_law(e.species_of(k));
        // (overlap, outward normal from the disk to the wall, wall's normal velocity)
        const double walls[3][4] = {{r - s.x[k], -1, 0, 0}, {s.x[k] + r - sc.width, 1, 0, 0}, {r - (s.y[k] - yb), 0, -1, -vb}};
        for (const auto& w : walls) {
            if (w[0] <= 0) continue;
            const double vn = w[3] - (px[k] * w[1] + py[k] * w[2]);
            add(k, law.k * w[0] - law.eta * vn, w[1], w[2]);
        }
        const double m = sc.species[e.species_of(k)].mass;
        ax[k] = fx[k] / m;
        ay[k] = fy[k] / m - sc.g;
        scale[k] /= m;
    }
}

// Runs `steps` steps one at a time, comparing the engine's accelerations
// with the brute-force ones after each; returns the largest relative
// deviation.
double worst_force_deviation(vt::Engine& e, std::int64_t steps) {
    const vt::State& s = e.state();
    std::vector<double> ax_old, ay_old, ax(e.size()), ay(e.size()), scale;
    double worst = 0;
    for (std::int64_t step = 0; step < steps; ++step) {
        ax_old = s.ax;
        ay_old = s.ay;
        e.run(1);
        brute_force(e, ax_old, ay_old, ax, ay, scale);
        for (std::size_t k = 0; k < e.size(); ++k) {
            const double dev = std::hypot(ax[k] - s.ax[k], ay[k] - s.ay[k]) / (scale[k] + e.scene().g);
            worst = std::max(worst, dev);
        }
    }
    return worst;
}

}  // namespace

TEST_CASE("neighbours: the engine's forces match brute force at every step of violent runs", "[dem][neighbours]") {
    // The uniform scene frictionless: 100 disks falling from their lattice
    // onto a plate shaken at Gamma = 1.61, then at Gamma = 6; and the
    // segregated scene (two species, per-pair laws). Round-off: the
    // reconstruction of the predicted velocity and the summation order,
    // ~1e-15 of the largest term.
    const double omega6 = std::sqrt(6 * 98 / 4.11);
    struct Case {
        const char* scene;
        std::vector<std::string> overrides;
    };
    for (const Case& c : {Case{"uniform", {"friction.mu=0"}},
                          Case{"uniform", {"friction.mu=0", "drive.omega=" + std::to_string(omega6)}},
                          Case{"segregated", {"friction.mu=0"}}}) {
        vt::Engine e(vt_test::paper_scene(c.scene, c.overrides));
        const double worst = worst_force_deviation(e, 12000);
        INFO(c.scene << " " << c.overrides.back() << ": largest relative deviation " << worst << ", "
                     << e.stats().rebuilds << " rebuilds, largest overlap " << e.stats().max_overlap);
        CHECK(worst < 1e-12);
        CHECK(e.stats().rebuilds > 100);     // the list was rebuilt many times
        CHECK(e.stats().max_overlap > 0.3);  // violent: deep contacts
    }
}

TEST_CASE("neighbours: every pair within the cutoff is listed after every update", "[dem][neighbours]") {
    // Disks in a vessel of width W moving at random, some beyond the walls
    // (a deep wall overlap) and some in jumps larger than their skins, each
    // disk with a skin of its own, drawn anew for every build, and some
    // skins beyond the largest (clamped); the list must hold every pair
    // closer than the cutoff (2 r_max) at all times.
    for (const bool every_pair : {false, true})
    for (const double width : {1.2, 11.0, 40.0}) {
        const std::size_t n = 120;
        const double cutoff = 1.0, max_skin = 0.3;
        vt::Rng rng(static_cast<std::uint64_t>(width * 10));
        std::vector<double> x(n), y(n), skin(n);
        auto draw_skins = [&] {
            for (double& s : skin) s = rng.uniform() < 0.05 ? 1.0 : 0.02 + 0.3 * rng.uniform();
        };
        const double height = static_cast<double>(n) * 0.8 / width;  // dense: ~1 disk per 0.8 area
        for (std::size_t k = 0; k < n; ++k) {
            x[k] = -0.4 + (width + 0.8) * rng.uniform();
            y[k] = height * rng.uniform();
        }
        vt::Neighbours nb;
        nb.configure(n, cutoff, max_skin, width, false);
        if (nb.use_all_pairs(every_pair) != every_pair)
            WARN("this CPU has no AVX-512: the list is built by the columns");
        draw_skins();
        REQUIRE(nb.build(x.data(), y.data(), skin.data()) == vt::Neighbours::all_finite);
        std::int64_t missing = 0, malformed = 0, checks = 0;
        std::vector<int> listed;  // listed[i n + j]: times the pair (i, j) is in the list
        for (int step = 0; step < 2000; ++step) {
            for (std::size_t k = 0; k < n; ++k) {
                const double jump = rng.uniform() < 0.001 ? 1.0 : 0.02;  // now and then a big one
                x[k] += jump * (rng.uniform() - 0.5);
                y[k] += jump * (rng.uniform() - 0.5);
            }
            draw_skins();
            REQUIRE(nb.update(x.data(), y.data(), skin.data()) == vt::Neighbours::all_finite);
            for (std::size_t k = 0; k < n; ++k) {
                malformed += !(nb.skin()[k] >= 0 && nb.skin()[k] <= max_skin);
                malformed += nb.trigger2()[k] != nb.skin()[k] * nb.skin()[k];
            }
            listed.assign(n * n, 0);
            for (std::size_t p = 0; p < nb.pairs(); ++p) {
                const std::uint32_t i = nb.first()[p], j = nb.second()[p];
                malformed += !(i < j && j < n) || listed[i * n + j]++ != 0;  // ordered, no duplicates
                // In canonical (first, second) order: the force sums, and so
                // the trajectory, depend on it (neighbours.hpp).
                if (p > 0) {
                    const std::uint32_t pi = nb.first()[p - 1], pj = nb.second()[p - 1];
                    malformed += !(pi < i || (pi == i && pj < j));
                }
            }
            for (std::uint32_t i = 0; i < n; ++i)
                for (std::uint32_t j = i + 1; j < n; ++j)
                    if (std::hypot(x[j] - x[i], y[j] - y[i]) < cutoff) {
                        ++checks;
                        missing += listed[i * n + j] == 0;
                    }
        }
        INFO("width " << width << (every_pair ? " by every pair" : " by the columns") << ": " << checks
                      << " contacts checked, " << nb.builds() << " builds");
        CHECK(checks > 10000);
        CHECK(missing == 0);
        CHECK(malformed == 0);
        CHECK(nb.builds() < 2000);  // it does not rebuild at every step
    }
}

TEST_CASE("neighbours: in any frame the list stays complete; in the bed's it is rebuilt far less often",
          "[dem][neighbours]") {
    // A dense bed that rides up and down as one, up to 0.1 cutoffs per
    // update (the paper's bed rides its bottom at up to 25 d per time unit,
    // 0.02 d per step), while each disk jiggles by up to 0.005. Every disk's
    // skin is 0.1. Displacements measured in the lab (frame_dy = 0), in the
    // bed's frame (frame_dy = the bed's rise since the last build) and in a
    // frame that jumps at random (any common offset keeps the guarantee,
    // neighbours.hpp): every pair closer than the cutoff is listed after
    // every update in all three. In the lab the common motion alone passes
    // the skin within a few updates; in the bed's frame the jiggle needs
    // hundreds.
    const std::size_t n = 120;
    const double width = 11, cutoff = 1, max_skin = 0.3;
    enum Frame { lab, bed, random_jumps };
    auto run = [&](Frame frame, std::int64_t& missing, std::int64_t& checks) {
        vt::Rng rng(7);
        std::vector<double> x(n), y(n), skin(n, 0.1);
        for (std::size_t k = 0; k < n; ++k) {
            x[k] = width * rng.uniform();
            y[k] = 8.8 * rng.uniform();
        }
        vt::Neighbours nb;
        nb.configure(n, cutoff, max_skin, width, false);
        REQUIRE(nb.build(x.data(), y.data(), skin.data()) == vt::Neighbours::all_finite);
        double rise = 0;  // the bed's since the last build
        for (int step = 0; step < 2000; ++step) {
            const double common = 0.1 * std::sin(2 * M_PI * step / 100.0);
            for (std::size_t k = 0; k < n; ++k) {
                x[k] += 0.005 * (rng.uniform() - 0.5);
                y[k] += common + 0.005 * (rng.uniform() - 0.5);
            }
            rise += common;
            const double frame_dy = frame == lab ? 0 : frame == bed ? rise : 10 * (rng.uniform() - 0.5);
            const std::int64_t before = nb.builds();
            REQUIRE(nb.update(x.data(), y.data(), skin.data(), frame_dy) == vt::Neighbours::all_finite);
            if (nb.builds() != before) rise = 0;
            std::vector<char> listed(n * n, 0);
            for (std::size_t p = 0; p < nb.pairs(); ++p) listed[nb.first()[p] * n + nb.second()[p]] = 1;
            for (std::uint32_t i = 0; i < n; ++i)
                for (std::uint32_t j = i + 1; j < n; ++j)
                    if (std::hypot(x[j] - x[i], y[j] - y[i]) < cutoff) {
                        ++checks;
                        missing += !listed[i * n + j];
                    }
        }
        return nb.builds();
    };
    std::int64_t builds[3], missing[3] = {}, checks[3] = {};
    for (const Frame f : {lab, bed, random_jumps}) builds[f] = run(f, missing[f], checks[f]);
    INFO("builds: lab " << builds[lab] << ", bed " << builds[bed] << ", random jumps " << builds[random_jumps]);
    for (const Frame f : {lab, bed, random_jumps}) {
        CHECK(checks[f] > 100000);
        CHECK(missing[f] == 0);
    }
    CHECK(builds[lab] > 500);            // the common motion passes the skin every few updates
    CHECK(10 * builds[bed] < builds[lab]);
}

TEST_CASE("neighbours: the engine measures displacements in the bed's frame", "[dem][neighbours]") {
    // 49 disks 1.4 d apart, all rising at 20 d per time unit, without
    // gravity, contacts or a moving bottom: no disk moves relative to the
    // bed's frame, so the list is rebuilt only when the frame has parted
    // from the bottom by the skins' cap, 0.5 d (the wall candidates'
    // margin): every ceil(0.5 / (20 dt)) = 31 steps, 3 times in 100 steps.
    // Measured in the lab, each disk's skin would be 0.05 d + 10 steps at
    // 20 d per time unit, 0.21 d, passed every 14 steps: 7 builds.
    const vt::Scene scene =
        vt_test::paper_scene("uniform", {"gravity.g=0", "drive.amplitude=0", "particles.count=49", "friction.mu=0"});
    REQUIRE(std::ceil(0.5 / (20 * scene.dt)) == 31);
    vt::Engine e(scene);
    for (std::size_t k = 0; k < 49; ++k) e.place(k, 1.3 + 1.4 * (k % 7), 2 + 1.4 * (k / 7), 0, 20);
    e.prepare();
    const std::int64_t before = e.stats().rebuilds;
    e.run(100);
    CHECK(e.stats().rebuilds - before == 3);
    CHECK(e.stats().max_overlap == 0);  // nothing touched
}

TEST_CASE("neighbours: the wide sweep and the build by every pair list the pairs the one-at-a-time sweep does",
          "[dem][neighbours]") {
    // sweep.hpp: eight candidates at a time (AVX-512) must keep exactly the
    // candidates one at a time keeps, and so must the build that tests
    // every pair of a small bed (all_pairs.hpp). Beds at the paper's density (~1 disk
    // per unit area) and at four times it, where a window's area (some 1.6
    // by 1.2 to 3.2 by 1.8 at these skins and columns) holds ~8 to ~23
    // candidates on average and so spans one to three blocks of eight, one
    // to 25 columns, skins drawn per disk with some at the cap, and pairs
    // placed at exactly their reach (kept by neither: the test is `<`).
    vt::Neighbours wide, one, every;
    std::int64_t pairs = 0, states = 0;
    for (const double width : {1.2, 11.0, 40.0}) {
        for (const double area : {1.0, 0.25}) {
            const std::size_t n = 200;
            const double cutoff = 1.0, max_skin = 0.3;
            vt::Rng rng(static_cast<std::uint64_t>(width * 100 + area * 10));
            std::vector<double> x(n), y(n), skin(n);
            wide.configure(n, cutoff, max_skin, width, false);
            one.configure(n, cutoff, max_skin, width, false);
            every.configure(n, cutoff, max_skin, width, false);
            if (!wide.use_wide_sweep(true)) WARN("this CPU has no AVX-512: both lists come from the one-at-a-time sweep");
            REQUIRE_FALSE(one.use_wide_sweep(false));
            REQUIRE_FALSE(wide.use_all_pairs(false));
            REQUIRE_FALSE(one.use_all_pairs(false));
            if (!every.use_all_pairs(true)) WARN("this CPU has no AVX-512: no build by every pair");
            const double height = static_cast<double>(n) * area / width;
            for (int round = 0; round < 200; ++round) {
                for (std::size_t k = 0; k < n; ++k) {
                    x[k] = -0.4 + (width + 0.8) * rng.uniform();
                    y[k] = height * rng.uniform();
                    skin[k] = rng.uniform() < 0.2 ? max_skin : max_skin * rng.uniform();
                }
                // Disk 1 at exactly its pair's reach, 1.5, above disk 0:
                // same x, heights a whole number and that plus 1.5 (exact).
                skin[0] = skin[1] = 0.25;
                x[1] = x[0];
                y[0] = std::floor(y[0]);
                y[1] = y[0] + cutoff + 0.5;
                REQUIRE(wide.build(x.data(), y.data(), skin.data()) == vt::Neighbours::all_finite);
                REQUIRE(one.build(x.data(), y.data(), skin.data()) == vt::Neighbours::all_finite);
                REQUIRE(every.build(x.data(), y.data(), skin.data()) == vt::Neighbours::all_finite);
                REQUIRE(wide.pairs() == one.pairs());
                REQUIRE(every.pairs() == one.pairs());
                bool same = true, reach_pair = false;
                for (std::size_t p = 0; p < one.pairs(); ++p) {
                    same = same && wide.first()[p] == one.first()[p] && wide.second()[p] == one.second()[p];
                    same = same && every.first()[p] == one.first()[p] && every.second()[p] == one.second()[p];
                    reach_pair = reach_pair || (one.first()[p] == 0 && one.second()[p] == 1);
                }
                REQUIRE(same);
                REQUIRE_FALSE(reach_pair);
                pairs += static_cast<std::int64_t>(one.pairs());
                ++states;
            }
        }
    }
    INFO(pairs << " pairs in " << states << " states");
    CHECK(pairs > 100 * states);  // the beds are dense enough to test something
}

TEST_CASE("neighbours: the springs carried by runs are the merge walk's, bit for bit", "[dem][neighbours]") {
    // Two lists with history over the same random beds, one carrying the
    // springs by runs (springs.hpp, where the CPU has AVX-512), one by the
    // merge walk. Before each rebuild every pair gets the same spring in
    // both, +0, -0 or not zero; the disks then move so that pairs leave and
    // join the list. Dense beds give runs longer than one block of sixteen.
    vt::Neighbours wide, walk;
    std::int64_t carried = 0, differing = 0;
    std::size_t longest = 0;
    for (const bool every_pair : {false, true})  // the runs' ends from the counting sort, or the build by every pair
    for (const double area : {1.0, 0.25}) {
        const std::size_t n = 200;
        const double width = 11, cutoff = 1.0, max_skin = 0.3;
        vt::Rng rng(static_cast<std::uint64_t>(area * 100));
        std::vector<double> x(n), y(n), skin(n);
        const double height = static_cast<double>(n) * area / width;
        for (std::size_t k = 0; k < n; ++k) {
            x[k] = width * rng.uniform();
            y[k] = height * rng.uniform();
            skin[k] = max_skin * rng.uniform();
        }
        wide.configure(n, cutoff, max_skin, width, true);
        walk.configure(n, cutoff, max_skin, width, true);
        if (!wide.use_wide_carry(true)) WARN("this CPU has no AVX-512: both lists carry by the merge walk");
        REQUIRE_FALSE(walk.use_wide_carry(false));
        if (wide.use_all_pairs(every_pair) != every_pair || walk.use_all_pairs(every_pair) != every_pair)
            WARN("this CPU has no AVX-512: the lists are built by the columns");
        REQUIRE(wide.build(x.data(), y.data(), skin.data()) == vt::Neighbours::all_finite);
        REQUIRE(walk.build(x.data(), y.data(), skin.data()) == vt::Neighbours::all_finite);
        for (int round = 0; round < 100; ++round) {
            REQUIRE(wide.pairs() == walk.pairs());
            for (std::size_t p = 0; p < wide.pairs(); ++p) {
                const double u = rng.uniform();
                wide.xi()[p] = walk.xi()[p] = u < 0.4 ? 0.0 : u < 0.5 ? -0.0 : u - 0.75;
            }
            for (std::size_t k = 0; k < n; ++k) {
                x[k] += 0.1 * (rng.uniform() - 0.5);
                y[k] += 0.1 * (rng.uniform() - 0.5);
            }
            REQUIRE(wide.build(x.data(), y.data(), skin.data()) == vt::Neighbours::all_finite);
            REQUIRE(walk.build(x.data(), y.data(), skin.data()) == vt::Neighbours::all_finite);
            REQUIRE(wide.pairs() == walk.pairs());
            for (std::size_t p = 0, run = 0; p < wide.pairs(); ++p) {
                std::uint64_t a, b;
                std::memcpy(&a, &wide.xi()[p], sizeof a);
                std::memcpy(&b, &walk.xi()[p], sizeof b);
                differing += a != b;
                carried += b != 0;
                run = p > 0 && walk.first()[p] == walk.first()[p - 1] ? run + 1 : 1;
                longest = std::max(longest, run);
            }
        }
    }
    INFO(carried << " springs carried, longest run " << longest);
    CHECK(differing == 0);
    CHECK(carried > 10000);
    CHECK(longest > 16);
}

TEST_CASE("neighbours: the build by every pair lists a heap whole, from one disk to the most it takes",
          "[dem][neighbours]") {
    // Every disk within reach of every other: all n (n - 1) / 2 pairs, in
    // canonical order, as the columns list them, for beds of one disk, of
    // less than a block of eight, of whole blocks and a disk more, and at
    // the largest size built by every pair; one disk more is built by the
    // columns (neighbours.hpp).
    const std::size_t most = vt::Neighbours::max_all_pairs;
    for (const std::size_t n : {std::size_t{1}, std::size_t{2}, std::size_t{7}, std::size_t{8}, std::size_t{9},
                                std::size_t{16}, std::size_t{17}, most, most + 1}) {
        vt::Rng rng(n);
        std::vector<double> x(n), y(n), skin(n);
        for (std::size_t k = 0; k < n; ++k) {
            x[k] = 5 + 0.3 * rng.uniform();
            y[k] = 2 + 0.3 * rng.uniform();
            skin[k] = 0.1 * rng.uniform();
        }
        vt::Neighbours every, columns;
        every.configure(n, 1.0, 0.3, 11.0, false);
        columns.configure(n, 1.0, 0.3, 11.0, false);
        REQUIRE_FALSE(columns.use_all_pairs(false));
        const bool by_pairs = every.use_all_pairs(true);
        if (n > most) CHECK_FALSE(by_pairs);
        else if (!by_pairs) WARN("this CPU has no AVX-512: no build by every pair");
        REQUIRE(every.build(x.data(), y.data(), skin.data()) == vt::Neighbours::all_finite);
        REQUIRE(columns.build(x.data(), y.data(), skin.data()) == vt::Neighbours::all_finite);
        INFO(n << " disks");
        REQUIRE(every.pairs() == n * (n - 1) / 2);
        REQUIRE(columns.pairs() == every.pairs());
        std::size_t p = 0, wrong = 0;
        for (std::uint32_t i = 0; i < n; ++i)
            for (std::uint32_t j = i + 1; j < n; ++j, ++p)
                wrong += every.first()[p] != i || every.second()[p] != j || columns.first()[p] != i ||
                         columns.second()[p] != j;
        CHECK(wrong == 0);
    }
}

TEST_CASE("neighbours: a non-finite position is reported", "[dem][neighbours]") {
    std::vector<double> x = {1, 2, 3}, y = {1, 1, 1}, skin = {0.15, 0.15, 0.15};
    vt::Neighbours nb;
    nb.configure(3, 1, 0.15, 10, false);
    REQUIRE(nb.build(x.data(), y.data(), skin.data()) == vt::Neighbours::all_finite);
    y[1] = std::nan("");
    CHECK(nb.update(x.data(), y.data(), skin.data()) == 1);
    // An infinity counts too, and the first bad disk is the one named.
    y[1] = 1;
    x[2] = -INFINITY;
    CHECK(nb.build(x.data(), y.data(), skin.data()) == 2);
    x[0] = INFINITY;
    CHECK(nb.build(x.data(), y.data(), skin.data()) == 0);
    // The integrator measures the displacements itself (Engine::run): a NaN
    // counts as moved (Neighbours::displaced), and so asks for the build
    // that reports it.
    CHECK(vt::Neighbours::displaced(std::nan(""), 0, 0, 0, 0, 1) == 1);
    CHECK(vt::Neighbours::displaced(0.1, 0, 0.1, 0, 0, 1) == 0);
    // Measured relative to the frame: a disk risen with it has not moved.
    CHECK(vt::Neighbours::displaced(0, 0, 2, 0, 2, 1) == 0);
    CHECK(vt::Neighbours::displaced(0, 0, 2, 0, 0, 1) == 1);
}

TEST_CASE("neighbours: skins are clamped to [0, max_skin]", "[dem][neighbours]") {
    // A skin wider than the columns were made for would lose pairs; a NaN
    // or negative one would never ask for a rebuild.
    std::vector<double> x = {1, 2, 3, 4}, y = {1, 1, 1, 1}, skin = {0.1, 7, -1, std::nan("")};
    vt::Neighbours nb;
    nb.configure(4, 1, 0.25, 10, false);
    REQUIRE(nb.build(x.data(), y.data(), skin.data()) == vt::Neighbours::all_finite);
    CHECK(nb.skin()[0] == 0.1);
    CHECK(nb.skin()[1] == 0.25);
    CHECK(nb.skin()[2] == 0);
    CHECK(nb.skin()[3] == 0);
    // Pairs within cutoff + s_i + s_j: (0, 1) at 1 < 1 + 0.1 + 0.25, (1, 2)
    // at 1 < 1.25; (2, 3) at 1, not below 1 + 0 + 0.
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
    for (std::size_t p = 0; p < nb.pairs(); ++p) pairs.emplace_back(nb.first()[p], nb.second()[p]);
    using P = std::pair<std::uint32_t, std::uint32_t>;
    CHECK(pairs == std::vector<P>{{0, 1}, {1, 2}});
}

TEST_CASE("neighbours: disks pushed past a side wall are in the edge column", "[dem][neighbours]") {
    // A deep impact takes a centre past the wall (x < 0 or x > width): such
    // a disk belongs to the edge column, and its pairs with disks inside are
    // listed. Cutoff 1 and skins of 0.25 in a vessel 6 wide: four columns
    // of 1.5.
    std::vector<double> x = {-0.4, 0.5, 6.3, 5.2, 3}, y = {1, 1.2, 1, 1.3, 1}, skin(x.size(), 0.25);
    vt::Neighbours nb;
    nb.configure(x.size(), 1, 0.25, 6, false);
    REQUIRE(nb.build(x.data(), y.data(), skin.data()) == vt::Neighbours::all_finite);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
    for (std::size_t p = 0; p < nb.pairs(); ++p) pairs.emplace_back(nb.first()[p], nb.second()[p]);
    using P = std::pair<std::uint32_t, std::uint32_t>;
    CHECK(pairs == std::vector<P>{{0, 1}, {2, 3}});
}

TEST_CASE("neighbours: the tangential history of a pair survives a rebuild", "[dem][neighbours]") {
    // A row of disks in contact; give each pair a history, move every disk
    // by more than its skin so that the list is rebuilt (in another order,
    // with pairs added and lost), and find each surviving pair's xi.
    const std::size_t n = 8;
    std::vector<double> x(n), y(n, 2), skin(n, 0.15);
    for (std::size_t k = 0; k < n; ++k) x[k] = 0.5 + 0.95 * static_cast<double>(k);
    vt::Neighbours nb;
    nb.configure(n, 1, 0.15, 10, true);
    REQUIRE(nb.build(x.data(), y.data(), skin.data()) == vt::Neighbours::all_finite);
    // Only touching pairs (neighbours in the row) carry a history.
    for (std::size_t p = 0; p < nb.pairs(); ++p)
        nb.xi()[p] = nb.second()[p] == nb.first()[p] + 1 ? 0.001 * (nb.first()[p] + 1) : 0;
    // Shift the row up and pull the last disk away from the others.
    for (std::size_t k = 0; k < n; ++k) y[k] += 0.2;
    x[n - 1] += 2;
    const std::int64_t before = nb.builds();
    REQUIRE(nb.update(x.data(), y.data(), skin.data()) == vt::Neighbours::all_finite);
    REQUIRE(nb.builds() == before + 1);
    std::size_t found = 0;
    for (std::size_t p = 0; p < nb.pairs(); ++p) {
        const std::uint32_t i = nb.first()[p], j = nb.second()[p];
        INFO("pair " << i << " " << j);
        CHECK(j != n - 1);  // the pulled disk is out of reach of everyone
        if (j == i + 1) {
            CHECK(nb.xi()[p] == 0.001 * (i + 1));
            ++found;
        } else {
            CHECK(nb.xi()[p] == 0);
        }
    }
    CHECK(found == n - 2);
}

TEST_CASE("neighbours: stats().rebuilds counts every list build across set_skin()", "[dem][neighbours]") {
    // set_skin() configures the list afresh and builds it; the count goes
    // on. bench-skins takes a run's builds as the difference of the count
    // across it, after a warm-up and set_skin(): when configure() restarted
    // the count, that difference was the run's builds less the warm-up's
    // (docs/performance.md, session 13).
    const vt::Scene scene = vt_test::paper_scene("uniform", {"friction.mu=0.5"});
    vt::Engine e(scene);
    CHECK(e.stats().rebuilds == 1);  // the constructor's build
    e.run(6000);
    const std::int64_t warm = e.stats().rebuilds;
    CHECK(warm > 1);
    e.set_skin(0.05, 10);
    CHECK(e.stats().rebuilds == warm + 1);
    const std::int64_t steps = 3000;
    e.run(steps);
    const std::int64_t builds = e.stats().rebuilds - (warm + 1);
    // The list is rebuilt at least every time the bottom could have moved
    // the largest skin (Engine::start_lists), and at most every step.
    const double bottom_steps = e.skin_cap() / (std::fabs(scene.amplitude * scene.omega) * scene.dt);
    INFO("warm-up " << warm << " builds, then " << builds << " in " << steps << " steps");
    CHECK(builds >= static_cast<std::int64_t>(std::floor(static_cast<double>(steps) / std::floor(bottom_steps))));
    CHECK(builds <= steps);
}

TEST_CASE("neighbours: the trajectory does not depend on the skins", "[dem][neighbours]") {
    // The list is in canonical (first, second) order and pairs out of
    // contact add nothing, so the force sums, and every bit of the state,
    // are the same whenever the list was rebuilt: the default skins (0.05
    // diameters plus 10 steps at each disk's speed), one skin of 0.1
    // diameters for all, and one of 0.7, give the same run (thousands of
    // rebuilds at different steps). A contact the list missed would break
    // the identity.
    for (const char* scene : {"uniform", "segregated"})
        for (const char* mu : {"friction.mu=0", "friction.mu=0.5"}) {
            std::vector<vt::State> runs;
            std::vector<std::int64_t> builds;
            for (const auto& [floor, horizon] : {std::pair{0.05, 10.0}, std::pair{0.1, 0.0}, std::pair{0.7, 0.0}}) {
                vt::Engine e(vt_test::paper_scene(scene, {mu}));
                e.set_skin(floor, horizon);
                e.run(20000);
                runs.push_back(e.state());
                builds.push_back(e.stats().rebuilds);
            }
            INFO(scene << " " << mu << ": rebuilds " << builds[0] << ", " << builds[1] << ", " << builds[2]);
            CHECK(builds[1] > builds[0]);
            CHECK(builds[0] > builds[2]);
            for (std::size_t r = 1; r < runs.size(); ++r) {
                CHECK(runs[r].x == runs[0].x);
                CHECK(runs[r].y == runs[0].y);
                CHECK(runs[r].vx == runs[0].vx);
                CHECK(runs[r].vy == runs[0].vy);
                CHECK(runs[r].w == runs[0].w);
            }
        }
}

namespace {

// Both paper scenes (one species and two), with and without friction, run
// 20 000 steps with the engine's path `use` on and off: the same bits.
void check_same_runs(bool (vt::Engine::*use)(bool), const char* unavailable) {
    for (const char* scene : {"uniform", "segregated"})
    for (const char* mu : {"friction.mu=0", "friction.mu=0.5"}) {
        vt::Engine on(vt_test::paper_scene(scene, {mu}));
        vt::Engine off(vt_test::paper_scene(scene, {mu}));
        if (!(on.*use)(true)) WARN(unavailable);
        REQUIRE_FALSE((off.*use)(false));
        on.run(20000);
        off.run(20000);
        INFO(scene << " " << mu);
        CHECK(on.stats().rebuilds == off.stats().rebuilds);
        CHECK(on.state().x == off.state().x);
        CHECK(on.state().y == off.state().y);
        CHECK(on.state().vx == off.state().vx);
        CHECK(on.state().vy == off.state().vy);
        CHECK(on.state().w == off.state().w);
        CHECK(on.state().xi_bottom == off.state().xi_bottom);
    }
}

}  // namespace

TEST_CASE("neighbours: the trajectory does not depend on how the contact law gathers its inputs", "[dem][neighbours]") {
    // Where the CPU has AVX-512 the touch test and the law's inputs come
    // from per-disk records (dem/records.hpp), one pair at a time
    // elsewhere.
    check_same_runs(&vt::Engine::use_contact_records,
                    "this CPU has no AVX-512: both runs gather one quantity at a time");
}

TEST_CASE("neighbours: the trajectory does not depend on how the list is built", "[dem][neighbours]") {
    // The 100-disk paper scenes are built by every pair where the CPU has
    // AVX-512, and by the columns otherwise.
    check_same_runs(&vt::Engine::use_all_pairs, "this CPU has no AVX-512: both runs build the list by the columns");
}
