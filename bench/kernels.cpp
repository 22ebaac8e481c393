// bench-kernels: two kernels of dem's step timed alone, on states of the
// scene, where a whole run's time drifts with the machine by more than a
// single change to them is worth (docs/performance.md, session 11):
//   touch: the touch test and the gathering of the contact law's inputs
//     (ContactRecords::touch, where the CPU has AVX-512) over every listed
//     pair of a state, batch after batch, as Engine::pair_forces runs it;
//   build: the neighbour-list build (Neighbours::build) with the skins the
//     engine gives (Engine::list_skins), by the columns and, where the bed
//     is small enough (Neighbours::max_all_pairs) and the CPU has AVX-512,
//     by every pair, which is the engine's choice there.
// The states are `snapshots` of the landed bed, `spacing` steps apart (a
// build's usual interval). The touch test runs `passes` times in a row on
// each state, so that its records and list are in L1 as in a run of the
// 100-disk bed, where the step has just written the records and the list
// stays from step to step; in turn over all 400 states (3.8 MB) they came
// from L3, at twice the time per pair (docs/performance.md, session 22).
// The build visits the states in turn, `passes` times, so that its sort
// starts from the previous state's order as in a run. Each kernel is timed
// `rounds` times interleaved; the fastest round counts.
#include <boost/program_options.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "cli.hpp"
#include "dem/engine.hpp"
#include "dem/neighbours.hpp"
#include "dem/pair_law.hpp"
#include "dem/records.hpp"
#include "errors.hpp"
#include "header.hpp"
#include "options.hpp"
#include "scene.hpp"
#include "table.hpp"

namespace po = boost::program_options;

namespace {

struct Settings {
    std::string scene = "pipelines/scenes/uniform.ini";
    std::vector<std::string> overrides;
    double warmup_time = 50;
    int snapshots = 400, spacing = 10, rounds = 5, passes = 50;
};

struct Snapshot {
    std::vector<double> x, y, vx, vy, w, skin;
};

// The states, each with the skins the engine would build its list with,
// and the cap the list puts on them (`cap`, a length).
std::vector<Snapshot> snapshots(const vt::Scene& scene, const Settings& st, double& cap) {
    vt::Engine e(scene);
    e.run(std::llround(st.warmup_time / scene.dt));
    cap = e.skin_cap();
    std::vector<Snapshot> out(static_cast<std::size_t>(st.snapshots));
    for (Snapshot& s : out) {
        e.run(st.spacing);
        const vt::State& now = e.state();
        s.x = now.x, s.y = now.y, s.vx = now.vx, s.vy = now.vy;
        s.w = scene.friction() ? now.w : std::vector<double>(now.x.size(), 0.0);
        s.skin.resize(now.x.size());
        e.list_skins(s.skin.data());
    }
    return out;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Everything the touch pass of one state reads: its list, springs and records.
struct TouchInput {
    std::vector<std::uint32_t> first, second;
    std::vector<double> xi;
    vt::ContactRecords records;
};

void run(const Settings& st, const std::string& command) {
    const vt::Scene scene = vt::load_scene(st.scene, st.overrides);
    if (scene.multi_species)
        throw vt::InputError(st.scene + ": one species only (the one-pass touch test is that case's)");
    double cap = 0;
    const std::vector<Snapshot> states = snapshots(scene, st, cap);
    const std::size_t n = states.front().x.size();
    const double d = 2 * scene.species.front().radius(), reach = d;
    const bool friction = scene.friction();
    auto configured = [&] {
        vt::Neighbours nb;
        nb.configure(n, d, cap, scene.width, friction);
        return nb;
    };

    const bool records = vt::ContactRecords::available();
    std::vector<TouchInput> touch_in(states.size());
    vt::Neighbours lists = configured();
    const std::vector<double> radius(n, 0.5 * d);
    double listed = 0;  // pairs per state
    for (std::size_t s = 0; s < states.size(); ++s) {
        const Snapshot& a = states[s];
        lists.build(a.x.data(), a.y.data(), a.skin.data());
        listed += static_cast<double>(lists.pairs()) / static_cast<double>(states.size());
        if (!records) continue;
        TouchInput& t = touch_in[s];
        t.first.assign(lists.first(), lists.first() + lists.pairs());
        t.second.assign(lists.second(), lists.second() + lists.pairs());
        t.xi.assign(lists.pairs(), 0.0);
        // The half-step velocities stand in for the predicted ones: the
        // same amount of work.
        t.records.build(n, {a.x.data(), a.y.data(), a.vx.data(), a.vy.data(), a.w.data(), a.vx.data(),
                            a.vy.data(), a.w.data(), radius.data()},
                        friction);
    }

    // The build both ways where the bed is small enough to test every pair
    // (Neighbours::use_all_pairs), so that the cost of each is seen.
    vt::Neighbours by_columns = configured(), by_pairs = configured();
    by_columns.use_all_pairs(false);
    const bool all_pairs = by_pairs.use_all_pairs(true);
    double touch = INFINITY, build = INFINITY, build_pairs = INFINITY;  // seconds of the fastest round
    auto batch = std::make_unique<vt::PairBatch>();
    std::vector<std::uint32_t> touching;
    double contacts = 0;  // per round
    for (int r = 0; r < st.rounds; ++r) {
        if (records) {
            contacts = 0;
            const auto t0 = std::chrono::steady_clock::now();
            for (TouchInput& t : touch_in)
                for (int p = 0; p < st.passes; ++p) {
                    if (touching.size() < t.first.size() + 8) touching.resize(t.first.size() + 8);
                    for (std::size_t k = 0, q0 = 0; k < t.first.size();) {
                        const std::size_t c = t.records.touch(k, t.first.size(), t.first.data(), t.second.data(),
                                                              reach, friction, t.xi.data(), touching.data() + q0,
                                                              *batch);
                        q0 += c;
                        contacts += static_cast<double>(c);
                    }
                }
            touch = std::min(touch, seconds_since(t0));
        }
        auto time_builds = [&](vt::Neighbours& nb, double& fastest) {
            const auto t0 = std::chrono::steady_clock::now();
            for (int p = 0; p < st.passes; ++p)
                for (const Snapshot& a : states) nb.build(a.x.data(), a.y.data(), a.skin.data());
            fastest = std::min(fastest, seconds_since(t0));
        };
        time_builds(by_columns, build);
        if (all_pairs) time_builds(by_pairs, build_pairs);
    }
    const double calls = static_cast<double>(st.passes) * static_cast<double>(states.size());

    vt::Header h;
    h.add("scene", st.scene);
    for (const auto& o : st.overrides) h.add("set", o);
    h.add("friction_mu", scene.mu);
    h.add("snapshots", std::to_string(st.snapshots));
    h.add("spacing_steps", std::to_string(st.spacing));
    h.add("passes", std::to_string(st.passes));
    h.add("rounds", std::to_string(st.rounds));
    h.add_provenance("bench-kernels", command);
    vt::TableWriter t(stdout, "kernels", 1, h, {"kernel", "ns_per_call", "ns_per_pair", "pairs_per_call"});
    const double touch_call = records ? 1e9 * touch / calls : std::nan(""), build_call = 1e9 * build / calls;
    const double pairs_call = all_pairs ? 1e9 * build_pairs / calls : std::nan("");
    for (const auto& [kernel, ns] : {std::pair{"touch", touch_call}, std::pair{"build-columns", build_call},
                                     std::pair{"build-all-pairs", pairs_call}}) {
        t.cell(std::string(kernel));
        t.cell(ns);
        t.cell(ns / listed);
        t.cell(listed);
        t.end_row();
    }
    if (records)
        std::fprintf(stderr, "bench-kernels: touch %.1f ns per pass (%.1f listed pairs, %.1f contacts, %.2f ns/pair)\n",
                     touch_call, listed, contacts / calls, touch_call / listed);
    else
        std::fprintf(stderr, "bench-kernels: touch: this CPU has no AVX-512, the engine tests one pair at a time\n");
    std::fprintf(stderr, "bench-kernels: build by the columns %.0f ns per build (%.1f listed pairs, %.2f ns/pair)\n",
                 build_call, listed, build_call / listed);
    if (all_pairs)
        std::fprintf(stderr, "bench-kernels: build by every pair %.0f ns per build (%.2f ns/pair)\n", pairs_call,
                     pairs_call / listed);
    else
        std::fprintf(stderr, "bench-kernels: build by every pair: not on this CPU, or more than %zu disks\n",
                     vt::Neighbours::max_all_pairs);
}

}  // namespace

int main(int argc, char** argv) {
    return vt::run_tool("bench-kernels", [&] {
        Settings st;
        po::options_description opts(
            "Usage: bench-kernels [options]\n"
            "Two kernels of dem's step timed alone on states of the scene: the touch test and gathering of\n"
            "the contact law (touch, where the CPU has AVX-512) and the neighbour-list build, by the columns\n"
            "(build-columns) and, up to 200 disks where the CPU has AVX-512, by every pair (build-all-pairs,\n"
            "the engine's choice there), in ns per call and per listed pair; a table on standard output, a\n"
            "summary on standard error.\n"
            "Example: taskset -c 0 bench-kernels --set friction.mu=0 > kernels.tsv\nOptions");
        opts.add_options()("help,h", "show this help and exit")
            ("scene", po::value(&st.scene)->default_value(st.scene), "the scene (run from the source tree), one species")
            ("set", po::value(&st.overrides)->composing(), "override a scene key, SECTION.KEY=VALUE (repeatable)")
            ("snapshots", po::value(&st.snapshots)->default_value(st.snapshots), "states of the bed timed")
            ("spacing", po::value(&st.spacing)->default_value(st.spacing), "steps between the states")
            ("passes", po::value(&st.passes)->default_value(st.passes),
             "passes per round: of the touch test on each state in a row, of the build over the states")
            ("rounds", po::value(&st.rounds)->default_value(st.rounds), "interleaved rounds; the fastest counts")
            ("warmup-time", po::value(&st.warmup_time)->default_value(st.warmup_time),
             "simulated time run before the first state (the bed has landed)");
        po::variables_map vm;
        if (!vt::parse_options(argc, argv, opts, {}, {}, vm)) return 0;
        if (st.snapshots < 1 || st.spacing < 1 || st.passes < 1 || st.rounds < 1 || !(st.warmup_time >= 0))
            throw vt::InputError("need --snapshots, --spacing, --passes, --rounds >= 1 and --warmup-time >= 0");
        run(st, vt::command_line(argc, argv));
        return 0;
    });
}
