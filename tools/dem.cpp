// dem: simulate a scene and write its trajectory stream on stdout.
#include <boost/program_options.hpp>
#include <cstdio>

#include "checkpoint.hpp"
#include "cli.hpp"
#include "dem/simulate.hpp"
#include "options.hpp"

namespace po = boost::program_options;

int main(int argc, char** argv) {
    return vt::run_tool("dem", [&] {
        po::options_description desc(
            "dem: simulate a vibrated bed (2D soft-sphere DEM) and write its trajectory stream on stdout.\n\n"
            "Usage: dem [options] SCENE.ini > run.traj\n"
            "Example: dem --duration 10 --set friction.mu=0 pipelines/scenes/uniform.ini | cellify > run.counts\n\n"
            "Options");
        desc.add_options()("help,h", "this help")(
            "calibrate", po::bool_switch(),
            "print k, eta, analytic and measured e and t_c of every contact type as a table, then exit")(
            "describe", po::bool_switch(), "print the resolved scene (every scene.* key, derived ones too), then exit");
        vt::add_simulation_options(desc);
        po::variables_map vm;
        const std::string note = std::string("The trajectory format is described in docs/formats/trajectory.md; "
                                             "the scene keys and their defaults in docs/scenes.md.\n") +
                                 vt::stopping_help;
        if (!vt::parse_options(argc, argv, desc, {}, {"scene", 1}, vm, note.c_str())) return 0;
        const vt::SimulationRequest req = vt::simulation_request(vm);
        const vt::Scene scene = vt::load_scene(req.scene_path, req.overrides);
        vt::prepare_stream_stdout();
        if (vm["describe"].as<bool>()) {
            const vt::Header echo = scene.echo();
            for (const auto& [k, v] : echo.entries()) std::printf("%s %s\n", k.c_str(), v.c_str());
            return 0;
        }
        // Checkpointing options are run control, not provenance: a stream
        // made in stopped-and-resumed pieces has the header of one made at once.
        const std::string command = vt::command_line(argc, argv, vt::run_control_options());
        if (vm["calibrate"].as<bool>()) {
            vt::write_calibration(scene, stdout, "dem", command);
            return 0;
        }
        return vt::simulate(scene, {}, req, stdout, "dem", command) ? 0 : vt::exit_stopped;
    });
}
