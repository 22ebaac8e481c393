#include "dem/simulate.hpp"

#include <chrono>
#include <cmath>
#include <iostream>
#include <sstream>

#include "checkpoint.hpp"
#include "cli.hpp"
#include "dem/calibrate.hpp"
#include "dem/engine.hpp"
#include "errors.hpp"
#include "interrupt.hpp"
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
        ("checkpoint", po::value<std::string>(),
         "write the run's whole state to FILE (atomically; the one before kept as FILE.prev) every "
         "--checkpoint-every and when stopped (docs/formats/checkpoint.md)")
        ("checkpoint-every", po::value<double>(),
         "stream time between checkpoints, each at the first frame at or after a multiple of it "
         "(default: a checkpoint only when stopped)")
        ("resume", po::value<std::string>(),
         "continue the run of this checkpoint (same scene and options), writing the stream after the "
         "checkpoint's stream_bytes: no header, the frames that follow")
        ("stop-after", po::value<double>(),
         "stop as on SIGTERM at the first frame at or after this stream time (tests)")
        ("scene", po::value<std::string>(), "the scene file (also the positional argument)");
}

const char* const stopping_help =
    "SIGINT or SIGTERM stops the run after the frame in progress, writes the --checkpoint (if given), flushes the\n"
    "stream and exits with status 3; --resume continues it (docs/formats/checkpoint.md). Exit status: 0 done,\n"
    "1 runtime failure, 2 bad input or usage, 3 stopped.\n";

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
    if (vm.count("checkpoint")) r.checkpoint = vm["checkpoint"].as<std::string>();
    if (vm.count("resume")) r.resume = vm["resume"].as<std::string>();
    if (vm.count("checkpoint-every")) {
        r.checkpoint_every = vm["checkpoint-every"].as<double>();
        if (r.checkpoint.empty()) throw InputError("--checkpoint-every needs --checkpoint FILE");
        if (!(r.checkpoint_every > 0) || !std::isfinite(r.checkpoint_every))
            throw InputError("--checkpoint-every must be a time > 0");
    }
    if (vm.count("stop-after")) {
        r.stop_after = vm["stop-after"].as<double>();
        if (!(*r.stop_after >= 0)) throw InputError("--stop-after must be a time >= 0");
    }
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

// The checkpoint of dem or probe: the position in the stream, the engine,
// and the stream's header, which a resumed run must reproduce.
void save_checkpoint(const std::string& path, const std::string& tool, const Header& stream,
                     const TrajectoryWriter& writer, const Engine& engine) {
    CheckpointWriter w(tool);
    w.add("fingerprint", stream_fingerprint(stream));
    const StreamPosition at = writer.position();
    w.add_int("stream_frames", at.frames);
    w.add_int("stream_bytes", static_cast<long long>(at.bytes));
    engine.save(w);
    w.header("stream_header", stream);
    w.commit(path);
}

// Restores `engine` from the checkpoint at `path` of the run whose stream
// header is `stream`; returns where the stream stands. Refuses (InputError
// naming the file) a checkpoint of another run or of an inconsistent state.
StreamPosition resume_engine(const std::string& path, const std::string& tool, const Header& stream,
                             std::int64_t frames, std::int64_t equilibration, long long sample_every,
                             Engine& engine) {
    const CheckpointReader ck(path, tool);
    const std::string diff = stream_difference(ck.header("stream_header"), stream);
    if (!diff.empty())
        throw InputError(path + ": the checkpoint of another run (another scene, seed or option): its stream has " +
                         diff);
    engine.restore(ck);
    const long long at = ck.get_int("stream_frames"), bytes = ck.get_int("stream_bytes");
    // Written after frame at - 1, which is step equilibration + (at - 1) sample_every.
    if (at < 1 || at >= frames || bytes < 0 || engine.step() != equilibration + (at - 1) * sample_every)
        throw InputError(path + ": inconsistent checkpoint: step " + std::to_string(engine.step()) +
                         " after frame " + std::to_string(at) + " of " + std::to_string(frames));
    return {at, static_cast<std::uint64_t>(bytes)};
}

}  // namespace

bool simulate(const Scene& scene, const std::vector<ForceCell>& forced, const SimulationRequest& req,
              std::FILE* out, const std::string& tool, const std::string& command, const Header& extra) {
    if (!(scene.duration > 0))
        throw InputError(scene.source + ": no duration to emit: set run.duration in the scene or --duration");
    catch_stop_signals();
    const double sample_dt = scene.dt * static_cast<double>(scene.sample_every);
    const std::int64_t intervals = static_cast<std::int64_t>(std::ceil(scene.duration / sample_dt - 1e-9));
    const std::int64_t frames = intervals + 1;
    const std::int64_t equilibration = std::llround(scene.equilibrate / scene.dt);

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
    const int fields = req.velocities ? 4 : 2;
    std::optional<TrajectoryWriter> writer;
    std::int64_t first = 0;  // the first frame this process writes
    if (!req.resume.empty()) {
        const StreamPosition at =
            resume_engine(req.resume, tool, h, frames, equilibration, scene.sample_every, engine);
        writer.emplace(out, !req.text, scene.particles(), fields, at);
        first = at.frames;
        std::fprintf(stderr, "%s: resuming %s after %lld of %lld frames (step %lld)\n", tool.c_str(),
                     req.resume.c_str(), static_cast<long long>(at.frames), static_cast<long long>(frames),
                     static_cast<long long>(engine.step()));
    } else {
        writer.emplace(out, h, !req.text, scene.particles(), fields);
    }

    const CheckpointSchedule schedule(req.checkpoint.empty() ? 0 : req.checkpoint_every, sample_dt);
    const std::int64_t stop_frame = req.stop_after ? first_frame_at(*req.stop_after, sample_dt) : frames;
    const std::int64_t start_step = engine.step();
    const std::int64_t total = equilibration + intervals * scene.sample_every - start_step;  // by this process
    Progress progress(tool, req.progress, total);
    // Frames of positions only leave each run's last half kick owed to the
    // next run (Engine::Velocities).
    const auto leave = req.velocities ? Engine::Velocities::whole : Engine::Velocities::owed;
    // Equilibrate in chunks, for the progress line and to heed a signal.
    // Stopped here, there is no frame to resume from.
    const std::int64_t chunk = std::max<std::int64_t>(scene.sample_every, 100000);
    for (std::int64_t done = first == 0 ? 0 : equilibration; done < equilibration;) {
        if (const int sig = stop_signal()) {
            std::fprintf(stderr, "%s: stopped by %s during the equilibration: no frame written, nothing to resume\n",
                         tool.c_str(), signal_name(sig));
            return false;
        }
        const std::int64_t n = std::min(chunk, equilibration - done);
        engine.run(n, leave);
        done += n;
        progress.update(done);
    }
    int stopped_by = 0;  // the signal, or -1 for --stop-after
    for (std::int64_t f = first; f < frames; ++f) {
        if (f > 0) engine.run(scene.sample_every, leave);
        engine.frame(writer->next_frame(), req.velocities);
        writer->write(engine.time(), engine.bottom());
        progress.update(engine.step() - start_step);
        if (f + 1 == frames) break;  // complete: nothing left to checkpoint
        const int sig = stop_signal();
        stopped_by = sig ? sig : f >= stop_frame ? -1 : 0;
        if (!req.checkpoint.empty() && (stopped_by || schedule.due(f))) {
            engine.settle();
            save_checkpoint(req.checkpoint, tool, h, *writer, engine);
            // The frames so far go to the reader now, so that its checkpoint
            // of the same frame follows closely.
            writer->flush();
            if (std::fflush(out) != 0) throw RuntimeFailure("writing the trajectory failed");
        }
        if (stopped_by) break;
    }
    writer->flush();
    const double secs = progress.seconds();
    const std::int64_t steps = engine.step() - start_step;
    // Contacts per disk and step: over this process's force evaluations,
    // one a step and one at the start (the builds are the engine's whole
    // life's, a checkpoint's included).
    const RunStats& stats = engine.stats();
    const double disk_steps = static_cast<double>(stats.evaluations) * static_cast<double>(engine.size());
    auto per_disk_step = [&](std::int64_t total) {
        return disk_steps > 0 ? static_cast<double>(total) / disk_steps : 0.0;
    };
    std::fprintf(stderr,
                 "%s: %lld steps (%lld equilibration), %lld frames, %.3g s wall, %.3g steps/s, "
                 "largest overlap %.3g diameters, %lld neighbour-list builds, "
                 "%.4g disk-disk and %.4g wall contacts per disk and step\n",
                 tool.c_str(), static_cast<long long>(steps),
                 static_cast<long long>(first == 0 ? equilibration : 0),
                 static_cast<long long>(writer->frames_written() - first), secs,
                 secs > 0 ? static_cast<double>(steps) / secs : 0.0,
                 stats.max_overlap / (2 * engine.radius().front()), static_cast<long long>(stats.rebuilds),
                 per_disk_step(stats.pair_contacts), per_disk_step(stats.wall_contacts));
    if (!stopped_by) return true;
    const std::string why = stopped_by > 0 ? std::string("by ") + signal_name(stopped_by) : "(--stop-after)";
    const long long written = writer->frames_written();
    if (req.checkpoint.empty())
        std::fprintf(stderr, "%s: stopped %s after %lld of %lld frames: the stream is incomplete (no --checkpoint)\n",
                     tool.c_str(), why.c_str(), written, static_cast<long long>(frames));
    else
        std::fprintf(stderr, "%s: stopped %s after %lld of %lld frames: checkpoint %s (continue with --resume %s)\n",
                     tool.c_str(), why.c_str(), written, static_cast<long long>(frames), req.checkpoint.c_str(),
                     req.checkpoint.c_str());
    return false;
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
