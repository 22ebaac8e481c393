#include "dem/simulate.hpp"

#include <chrono>
#include <cmath>
#include <iostream>
#include <sstream>

#include "cli.hpp"
#include "dem/calibrate.hpp"
#include "dem/engine.hpp"
#include "errors.hpp"
#include "table.hpp"

namespace po = boost::program_options;

namespace vt {

void add_simulation_options(po::options_description& desc) {
    desc.add_options()
        ("duration", po::value<double>(), "simulated time emitted (default: the scene's run.duration)")
        ("equilibrate", po::value<double>(), "time simulated first and not emitted (default: run.equilibrate)")
        ("seed", po::value<long long>(), "random seed of the initial state (default: run.seed)")
        ("sample-every", po::value<long long>(), "steps between frames (default: run.sample_every)")
        ("velocities", po::bool_switch(), "add vx vy to every particle of a frame")
        ("format", po::value<std::string>()->default_value("binary"), "trajectory format: binary or text")
        ("set", po::value<std::vector<std::string>>()->composing(),
         "override a scene key, SECTION.KEY=VALUE (repeatable), e.g. --set friction.mu=0")
        ("progress", po::bool_switch(), "percent, steps/s and ETA on stderr (default when stderr is a terminal)")
        ("no-progress", po::bool_switch(), "no progress line")
        ("scene", po::value<std::string>(), "the scene file (also the positional argument)");
}

SimulationRequest simulation_request(const po::variables_map& vm) {
    SimulationRequest r;
    if (!vm.count("scene")) throw InputError("no scene file given (usage: TOOL [options] SCENE.ini)");
    r.scene_path = vm["scene"].as<std::string>();
    if (vm.count("set")) r.overrides = vm["set"].as<std::vector<std::string>>();
    auto shorthand = [&](const char* opt, const char* key) {
        if (!vm.count(opt)) return;
        std::ostringstream v;
        v.precision(17);
        if (std::string(opt) == "seed" || std::string(opt) == "sample-every") v << vm[opt].as<long long>();
        else v << vm[opt].as<double>();
        r.overrides.push_back(std::string(key) + "=" + v.str());
    };
    shorthand("duration", "run.duration");
    shorthand("equilibrate", "run.equilibrate");
    shorthand("seed", "run.seed");
    shorthand("sample-every", "run.sample_every");
    const std::string format = vm["format"].as<std::string>();
    if (format != "binary" && format != "text")
        throw InputError("--format: expected 'binary' or 'text', found '" + format + "'");
    r.text = format == "text";
    r.velocities = vm["velocities"].as<bool>();
    r.progress = vm["progress"].as<bool>() || (stderr_is_tty() && !vm["no-progress"].as<bool>());
    return r;
}

namespace {

class Progress {
public:
    Progress(const std::string& tool, bool on, std::int64_t total) : tool_(tool), on_(on), total_(total) {}
    void update(std::int64_t done) {
        if (!on_) return;
        const auto now = std::chrono::steady_clock::now();
        if (now - last_ < std::chrono::milliseconds(500) && done < total_) return;
        last_ = now;
        const double secs = std::chrono::duration<double>(now - start_).count();
        const double rate = secs > 0 ? static_cast<double>(done) / secs : 0;
        const double eta = rate > 0 ? static_cast<double>(total_ - done) / rate : 0;
        std::fprintf(stderr, "\r%s: %5.1f%%  %.3g steps/s  ETA %.0f s   ", tool_.c_str(),
                     total_ ? 100.0 * static_cast<double>(done) / static_cast<double>(total_) : 100.0, rate, eta);
        if (done >= total_) std::fputc('\n', stderr);
    }
    double seconds() const {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    }

private:
    std::string tool_;
    bool on_;
    std::int64_t total_;
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_ = start_;
};

}  // namespace

void simulate(const Scene& scene, const std::vector<ForceCell>& forced, const SimulationRequest& req,
              std::FILE* out, const std::string& tool, const std::string& command, const Header& extra) {
    if (!(scene.duration > 0))
        throw InputError(scene.source + ": no duration to emit: set run.duration in the scene or --duration");
    const double sample_dt = scene.dt * static_cast<double>(scene.sample_every);
    const std::int64_t intervals = static_cast<std::int64_t>(std::ceil(scene.duration / sample_dt - 1e-9));
    const std::int64_t frames = intervals + 1;
    const std::int64_t equilibration = std::llround(scene.equilibrate / scene.dt);
    const std::int64_t total = equilibration + intervals * scene.sample_every;

    Engine engine(scene, forced);
    std::vector<SpeciesInfo> species;
    for (const auto& sp : scene.species) species.push_back({sp.name, sp.count, sp.radius(), sp.mass});
    Header h = TrajectoryMeta::stream_keys(!req.text, scene.particles(), species, scene.reference_mass(), scene.g,
                                           sample_dt, frames, req.velocities);
    h.add("width", scene.width);
    h.add("seed", std::to_string(scene.seed));
    h.append(scene.echo());
    for (const auto& fc : forced) h.add("force_cell", format_force_cell(fc));
    h.append(extra);
    h.add_provenance(tool, command);
    TrajectoryWriter writer(out, h, !req.text, scene.particles(), req.velocities ? 4 : 2);

    Progress progress(tool, req.progress, total);
    // Equilibrate in chunks so that progress can be shown.
    const std::int64_t chunk = std::max<std::int64_t>(scene.sample_every, 100000);
    for (std::int64_t done = 0; done < equilibration;) {
        const std::int64_t n = std::min(chunk, equilibration - done);
        engine.run(n);
        done += n;
        progress.update(done);
    }
    std::vector<float> buf(static_cast<std::size_t>(scene.particles()) * (req.velocities ? 4 : 2));
    for (std::int64_t f = 0; f < frames; ++f) {
        if (f > 0) engine.run(scene.sample_every);
        engine.frame(buf.data(), req.velocities);
        writer.write(engine.state().t, engine.bottom(), buf.data());
        progress.update(equilibration + f * scene.sample_every);
    }
    const double secs = progress.seconds();
    std::fprintf(stderr,
                 "%s: %lld steps (%lld equilibration), %lld frames, %.3g s wall, %.3g steps/s, "
                 "largest overlap %.3g diameters, %lld neighbour-list builds\n",
                 tool.c_str(), static_cast<long long>(total), static_cast<long long>(equilibration),
                 static_cast<long long>(frames), secs, secs > 0 ? static_cast<double>(total) / secs : 0.0,
                 engine.stats().max_overlap / (2 * engine.radius().front()),
                 static_cast<long long>(engine.stats().rebuilds));
}

void write_calibration(const Scene& scene, std::FILE* out, const std::string& tool, const std::string& command) {
    Header h = scene.echo();
    // 1024 phases: the worst phase sits in a narrow window where the exit
    // wraps round a step, which coarse sampling misses.
    constexpr int phases = 1024;
    h.add("phases", std::to_string(phases));
    h.add_provenance(tool, command);
    TableWriter t(out, "calibration", 1, h,
                  {"contact", "m_eff", "k", "eta", "e", "tc", "e_measured", "e_worst_dev", "tc_measured",
                   "tc_worst_dev", "dt", "steps_per_tc"});
    for (const auto& c : calibrate_scene(scene, phases)) {
        t.cell(c.name);
        t.cell(c.m_eff);
        t.cell(c.analytic.k);
        t.cell(c.analytic.eta);
        t.cell(c.analytic.e);
        t.cell(c.analytic.tc);
        t.cell(c.e_mean);
        t.cell(c.e_worst);
        t.cell(c.tc_mean);
        t.cell(c.tc_worst);
        t.cell(scene.dt);
        t.cell(c.rebound ? c.analytic.tc / scene.dt : std::nan(""));
        t.end_row();
        std::fprintf(stderr, "%s: %-12s e = %.5f (measured %.5f, worst phase off by %.2g), t_c = %.5f (measured %.5f)%s\n",
                     tool.c_str(), c.name.c_str(), c.analytic.e, c.e_mean, c.e_worst, c.analytic.tc, c.tc_mean,
                     c.rebound ? "" : "  [overdamped: no rebound]");
    }
}

}  // namespace vt
