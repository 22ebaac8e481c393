#pragma once
// The part of dem and probe after option parsing: run a scene, emit its
// trajectory stream, report progress and a summary on stderr. One driver for
// both tools so that a probe run is the same simulation as a dem run plus
// its forces.
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <boost/program_options/options_description.hpp>
#include <boost/program_options/variables_map.hpp>

#include "scene.hpp"
#include "trajectory.hpp"

namespace vt {

// The options dem and probe share (scene overrides, stream format,
// progress, checkpoints), added to `desc`.
void add_simulation_options(boost::program_options::options_description& desc);

struct SimulationRequest {
    std::string scene_path;
    std::vector<std::string> overrides;  // --set and the shorthand options, in order
    bool text = false, velocities = false, progress = false;
    // Stopping and resuming (docs/formats/checkpoint.md): checkpoint file
    // ("" none), stream time between periodic checkpoints (0: only when
    // stopped), checkpoint to resume ("" none), stream time to stop at.
    std::string checkpoint, resume;
    double checkpoint_every = 0;
    std::optional<double> stop_after;
};
SimulationRequest simulation_request(const boost::program_options::variables_map& vm);
// What --help says of stopping and resuming.
extern const char* const stopping_help;

// Runs the scene's equilibration (not emitted) and then its duration,
// writing `frames` = ceil(duration / sample_dt) + 1 frames to `out`.
// `extra` lines go into the header before the provenance lines of `tool`
// and `command`. Returns false when stopped before the end (SIGINT, SIGTERM,
// --stop-after) at a frame boundary, the checkpoint (if asked for) written
// and the output flushed; with req.resume, continues that checkpoint's run
// and writes the stream's bytes after the checkpoint's offset.
bool simulate(const Scene& scene, const std::vector<ForceCell>& forced, const SimulationRequest& req,
              std::FILE* out, const std::string& tool, const std::string& command, const Header& extra = {});

// dem --calibrate: the calibration table of every contact type on `out`.
void write_calibration(const Scene& scene, std::FILE* out, const std::string& tool, const std::string& command);

}  // namespace vt
