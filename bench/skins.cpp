// bench-skins: what the neighbour list's skins cost (docs/performance.md,
// session 5). For every floor:horizon setting (Engine::set_skin: each disk's
// skin is floor diameters plus the distance it covers in horizon steps at
// its speed relative to the bed's mean vertical velocity) it prints one
// row: ns per step of the scene (the fastest of the rounds, the settings
// interleaved so that a machine whose speed drifts favours none), the
// steps per list build, and the listed pairs per step.
// The trajectory is the same for every setting (tests/unit/test_neighbours.cpp);
// only the cost differs.
#include <boost/program_options.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "dem/engine.hpp"
#include "errors.hpp"
#include "header.hpp"
#include "options.hpp"
#include "scene.hpp"
#include "table.hpp"

namespace po = boost::program_options;

namespace {

struct Skin {
    double floor, horizon;
};

struct Settings {
    std::string scene = "pipelines/scenes/uniform.ini";
    std::vector<std::string> overrides;
    std::vector<Skin> skins;
    long long steps = 300000;
    double warmup_time = 50;
    int rounds = 5;
    long long pair_every = 100;  // steps between samples of the list's length
};

struct Measured {
    double best_seconds = 0;
    long long builds = 0;
    double pairs = 0;
};

// The bed after the warm-up (deterministic: the same state every time).
vt::Engine landed(const vt::Scene& scene, const Settings& st, const Skin& skin) {
    vt::Engine e(scene);
    e.run(std::llround(st.warmup_time / scene.dt));
    e.set_skin(skin.floor, skin.horizon);
    return e;
}

// One timed run of `steps` from the landed bed; in the first round also the
// same run again sampling the list's length (untimed: the sampling breaks
// the run into short calls).
void measure(const vt::Scene& scene, const Settings& st, const Skin& skin, Measured& m, bool first) {
    vt::Engine e = landed(scene, st, skin);
    const long long before = e.stats().rebuilds;
    const auto start = std::chrono::steady_clock::now();
    e.run(st.steps);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (first || s < m.best_seconds) m.best_seconds = s;
    if (!first) return;
    m.builds = e.stats().rebuilds - before;
    vt::Engine sampled = landed(scene, st, skin);
    double sum = 0;
    long long samples = 0;
    for (long long done = 0; done < st.steps; done += st.pair_every, ++samples) {
        sampled.run(st.pair_every);
        sum += static_cast<double>(sampled.listed_pairs());
    }
    m.pairs = sum / static_cast<double>(samples);
}

void run(const Settings& st, const std::string& command) {
    const vt::Scene scene = vt::load_scene(st.scene, st.overrides);
    std::vector<Measured> m(st.skins.size());
    for (int r = 0; r < st.rounds; ++r)
        for (std::size_t k = 0; k < st.skins.size(); ++k) measure(scene, st, st.skins[k], m[k], r == 0);
    vt::Header h;
    h.add("scene", st.scene);
    for (const auto& o : st.overrides) h.add("set", o);
    h.add("friction_mu", scene.mu);
    h.add("steps", std::to_string(st.steps));
    h.add("warmup_time", st.warmup_time);
    h.add("rounds", std::to_string(st.rounds));
    h.add_provenance("bench-skins", command);
    vt::TableWriter t(stdout, "skins", 1, h,
                      {"floor_diameters", "horizon_steps", "ns_per_step", "steps_per_build", "listed_pairs"});
    for (std::size_t k = 0; k < st.skins.size(); ++k) {
        const double ns = 1e9 * m[k].best_seconds / static_cast<double>(st.steps);
        const double per_build = m[k].builds > 0 ? static_cast<double>(st.steps) / static_cast<double>(m[k].builds)
                                                 : std::nan("");
        t.cell(st.skins[k].floor);
        t.cell(st.skins[k].horizon);
        t.cell(ns);
        t.cell(per_build);
        t.cell(m[k].pairs);
        t.end_row();
        std::fprintf(stderr, "bench-skins: %g:%g  %.0f ns/step, %.2f steps/build, %.1f listed pairs\n",
                     st.skins[k].floor, st.skins[k].horizon, ns, per_build, m[k].pairs);
    }
}

std::vector<Skin> parse_skins(const std::string& list) {
    std::vector<Skin> out;
    std::istringstream in(list);
    for (std::string w; in >> w;) {
        const auto colon = w.find(':');
        if (colon == std::string::npos)
            throw vt::InputError("--skins: expected FLOOR:HORIZON, found '" + w + "'");
        out.push_back({vt::parse_double(w.substr(0, colon), "--skins floor"),
                       vt::parse_double(w.substr(colon + 1), "--skins horizon")});
    }
    if (out.empty()) throw vt::InputError("--skins: no value given");
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    return vt::run_tool("bench-skins", [&] {
        Settings st;
        std::string skins;
        po::options_description opts(
            "Usage: bench-skins [options]\n"
            "Per skin setting FLOOR:HORIZON (each disk's skin: FLOOR diameters plus the distance it\n"
            "covers in HORIZON steps at its speed relative to the bed's mean vertical velocity, at most\n"
            "0.5 diameters or the floor): ns per step of the scene, steps per neighbour-list build and\n"
            "listed pairs; a table on standard output.\n"
            "Example: bench-skins --set friction.mu=0 --skins '0.05:10 0.25:0' > skins.tsv\nOptions");
        opts.add_options()("help,h", "show this help and exit")
            ("scene", po::value(&st.scene)->default_value(st.scene), "the scene (run from the source tree)")
            ("set", po::value(&st.overrides)->composing(), "override a scene key, SECTION.KEY=VALUE (repeatable)")
            ("skins", po::value(&skins)->default_value("0.05:10 0.08:8 0.05:14 0.25:0"),
             "the settings to measure, space-separated FLOOR:HORIZON (0.05:10 is the engine's default; "
             "0.25:0, one skin of 0.25 d for all, session 4's rule in the cap's wider columns)")
            ("steps", po::value(&st.steps)->default_value(st.steps), "steps timed per setting and round")
            ("rounds", po::value(&st.rounds)->default_value(st.rounds), "interleaved rounds; the fastest counts")
            ("warmup-time", po::value(&st.warmup_time)->default_value(st.warmup_time),
             "simulated time run before the timing (the bed has landed)");
        po::variables_map vm;
        if (!vt::parse_options(argc, argv, opts, {}, {}, vm)) return 0;
        st.skins = parse_skins(skins);
        if (st.steps < 1 || st.rounds < 1 || !(st.warmup_time >= 0))
            throw vt::InputError("need --steps >= 1, --rounds >= 1, --warmup-time >= 0");
        run(st, vt::command_line(argc, argv));
        return 0;
    });
}
