// bench-discretisation: what each digit of accuracy of the DEM costs. For
// every steps_per_contact it prints one row of a table (stdout):
// - the phase-mean error of e and t_c against the analytic values, for the
//   contact type of the scene where it is largest (calibrate_scene, the
//   figure dem --calibrate reports; the bed samples the phases uniformly);
// - the energy error of an elastic (eta = 0), frictionless, gravity-free gas
//   of 50 disks in a closed fixed box with the scene's spring, over a fixed
//   simulated time (so every row sees the same collisions);
// - the cost: ns per step of the scene itself (Engine::run after a short
//   warm-up), and the core-seconds per unit of simulated time it implies.
// Used by pipelines/convergence.sh (docs/convergence.md).
#include <boost/program_options.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "dem/calibrate.hpp"
#include "dem/engine.hpp"
#include "errors.hpp"
#include "options.hpp"
#include "scene.hpp"
#include "support/gas.hpp"
#include "table.hpp"

namespace po = boost::program_options;

namespace {

struct Settings {
    std::string scene = "pipelines/scenes/uniform.ini";
    std::vector<std::string> overrides;
    std::vector<int> steps_per_contact{10, 20, 25, 50, 100, 200, 400};
    int phases = 1024;
    double gas_time = 400;
    int gas_seeds = 4;
    long long timing_steps = 200000;
    double warmup_time = 2;
};

std::vector<std::string> with(std::vector<std::string> overrides, const std::string& extra) {
    overrides.push_back(extra);
    return overrides;
}

// The gas of tests/unit/test_conservation.cpp (vt_test::place_gas,
// tests/support/gas.hpp): 50 disks on a pitch-2 lattice in a 20 x 20 box
// with a lid (area fraction 0.1), speed 1 in random directions, walls twice
// as stiff, nothing moving, no gravity, no damping, no friction. Velocity
// Verlet conserves a modified energy; what it loses is the switching of
// each contact between two steps, an error of either sign per collision
// ~ (omega0 dt)^2, so the total random-walks.
std::vector<std::string> gas_overrides(const Settings& st, int spc) {
    std::vector<std::string> o = st.overrides;
    for (const char* kv : {"vessel.width=20", "vessel.lid=20", "vessel.side_walls=fixed", "vessel.wall_factor=2",
                           "drive.amplitude=0", "gravity.g=0", "particles.count=50", "contact.eta=0",
                           "friction.mu=0"})
        o.push_back(kv);
    o.push_back("run.steps_per_contact=" + std::to_string(spc));
    return o;
}

struct EnergyError {
    double rms_final = 0;  // rms over seeds of |E(end)/E0 - 1|
    double worst = 0;      // largest |E/E0 - 1| over the checkpoints of every seed
};

EnergyError gas_energy_error(const Settings& st, int spc) {
    const vt::Scene scene = vt::load_scene(st.scene, gas_overrides(st, spc));
    const std::int64_t steps = std::llround(st.gas_time / scene.dt);
    constexpr int checkpoints = 100;
    EnergyError out;
    for (int seed = 1; seed <= st.gas_seeds; ++seed) {
        vt::Engine engine(scene);
        vt_test::place_gas(engine, static_cast<std::uint64_t>(seed) + 6);
        const double e0 = engine.energy();
        std::int64_t done = 0;
        double last = 0;
        for (int c = 1; c <= checkpoints; ++c) {
            const std::int64_t target = steps * c / checkpoints;
            engine.run(target - done);
            done = target;
            last = std::fabs(engine.energy() / e0 - 1);
            out.worst = std::max(out.worst, last);
        }
        out.rms_final += last * last;
    }
    out.rms_final = std::sqrt(out.rms_final / st.gas_seeds);
    return out;
}

// ns per step of the scene itself, after `warmup_time` (the bed has landed
// and is shaken: the neighbour list rebuilds at its working rate). The
// fastest of three passes of a third of the steps each: on a shared machine
// the slower passes measure the other jobs.
double ns_per_step(const Settings& st, int spc) {
    const vt::Scene scene = vt::load_scene(st.scene, with(st.overrides, "run.steps_per_contact=" + std::to_string(spc)));
    vt::Engine engine(scene);
    engine.run(std::llround(st.warmup_time / scene.dt));
    const std::int64_t pass = std::max<std::int64_t>(1, st.timing_steps / 3);
    double best = 0;
    for (int p = 0; p < 3; ++p) {
        const auto start = std::chrono::steady_clock::now();
        engine.run(pass);
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (p == 0 || s < best) best = s;
    }
    return 1e9 * best / static_cast<double>(pass);
}

void run(const Settings& st, const std::string& command) {
    const vt::Scene base = vt::load_scene(st.scene, st.overrides);
    vt::Header h;
    h.add("scene", st.scene);
    for (const auto& o : st.overrides) h.add("set", o);
    for (const auto& c : vt::calibrate_scene(base, 1))
        h.add("contact", c.name + " e " + vt::format_double(c.analytic.e) + " tc " + vt::format_double(c.analytic.tc));
    h.add("phases", std::to_string(st.phases));
    h.add("gas", base.multi_species ? "none (a multi-species scene: energy columns nan)"
                                    : "50 disks, 20 x 20 closed box, eta 0, mu 0, g 0, walls x2, speed 1");
    h.add("gas_time", st.gas_time);
    h.add("gas_seeds", std::to_string(st.gas_seeds));
    h.add("timing_steps", std::to_string(st.timing_steps));
    h.add("timing_warmup_time", st.warmup_time);
    h.add("friction_mu", base.mu);
    h.add_provenance("bench-discretisation", command);
    vt::TableWriter t(stdout, "discretisation", 1, h,
                      {"steps_per_contact", "dt", "e_rel_err", "e_contact", "tc_rel_err", "tc_contact",
                       "e_worst_phase_rel", "energy_rms", "energy_max", "ns_per_step", "core_s_per_time"});
    for (const int spc : st.steps_per_contact) {
        const vt::Scene scene =
            vt::load_scene(st.scene, with(st.overrides, "run.steps_per_contact=" + std::to_string(spc)));
        // The contact type with the largest |phase-mean error|, separately for e and t_c.
        double e_err = 0, tc_err = 0, e_phase = 0;
        std::string e_name, tc_name;
        for (const auto& c : vt::calibrate_scene(scene, st.phases)) {
            if (!c.rebound) continue;  // overdamped: no e or t_c to compare
            const double de = (c.e_mean - c.analytic.e) / c.analytic.e;
            const double dtc = (c.tc_mean - c.analytic.tc) / c.analytic.tc;
            if (e_name.empty() || std::fabs(de) > std::fabs(e_err)) e_err = de, e_name = c.name;
            if (tc_name.empty() || std::fabs(dtc) > std::fabs(tc_err)) tc_err = dtc, tc_name = c.name;
            e_phase = std::max(e_phase, c.e_worst / c.analytic.e);
        }
        const EnergyError gas = base.multi_species ? EnergyError{std::nan(""), std::nan("")} : gas_energy_error(st, spc);
        const double ns = ns_per_step(st, spc);
        t.cell(static_cast<long long>(spc));
        t.cell(scene.dt);
        t.cell(e_name.empty() ? std::nan("") : e_err);
        t.cell(e_name.empty() ? std::string("none") : e_name);
        t.cell(tc_name.empty() ? std::nan("") : tc_err);
        t.cell(tc_name.empty() ? std::string("none") : tc_name);
        t.cell(e_name.empty() ? std::nan("") : e_phase);
        t.cell(gas.rms_final);
        t.cell(gas.worst);
        t.cell(ns);
        t.cell(ns * 1e-9 / scene.dt);
        t.end_row();
        std::fflush(stdout);
        std::fprintf(stderr, "bench-discretisation: %d steps per contact: e %+.2e, t_c %+.2e, energy %.2e, %.0f ns/step\n",
                     spc, e_err, tc_err, gas.rms_final, ns);
    }
}

}  // namespace

int main(int argc, char** argv) {
    return vt::run_tool("bench-discretisation", [&] {
        Settings st;
        std::string spc_list;
        po::options_description opts(
            "Usage: bench-discretisation [options]\n"
            "Per steps_per_contact: the phase-mean error of e and t_c against the analytic values (the\n"
            "worst contact type), the energy error of an elastic gas over a fixed simulated time, and\n"
            "ns per step of the scene; a table on standard output.\n"
            "Example: bench-discretisation --phases 256 --gas-time 100 > dt.tsv\nOptions");
        opts.add_options()("help,h", "show this help and exit")
            ("scene", po::value(&st.scene)->default_value(st.scene), "the scene (run from the source tree)")
            ("set", po::value(&st.overrides)->composing(), "override a scene key, SECTION.KEY=VALUE (repeatable)")
            ("steps-per-contact", po::value(&spc_list)->default_value("10 20 25 50 100 200 400"),
             "the values to measure, space-separated")
            ("phases", po::value(&st.phases)->default_value(st.phases), "impact phases per contact type")
            ("gas-time", po::value(&st.gas_time)->default_value(st.gas_time), "simulated time of the gas")
            ("gas-seeds", po::value(&st.gas_seeds)->default_value(st.gas_seeds), "gases (initial directions) averaged")
            ("timing-steps", po::value(&st.timing_steps)->default_value(st.timing_steps),
             "steps timed per value (three passes, the fastest counts)")
            ("warmup-time", po::value(&st.warmup_time)->default_value(st.warmup_time),
             "simulated time run before the timing");
        po::variables_map vm;
        if (!vt::parse_options(argc, argv, opts, {}, {}, vm)) return 0;
        st.steps_per_contact.clear();
        std::istringstream in(spc_list);
        for (std::string w; in >> w;)
            st.steps_per_contact.push_back(static_cast<int>(vt::parse_int(w, "--steps-per-contact")));
        if (st.steps_per_contact.empty()) throw vt::InputError("--steps-per-contact: no value given");
        if (st.phases < 1 || !(st.gas_time > 0) || st.gas_seeds < 1 || st.timing_steps < 1 || !(st.warmup_time >= 0))
            throw vt::InputError("need --phases >= 1, --gas-time > 0, --gas-seeds >= 1, --timing-steps >= 1, "
                                 "--warmup-time >= 0");
        run(st, vt::command_line(argc, argv));
        return 0;
    });
}
