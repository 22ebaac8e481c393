// dem: simulate a scene and write its trajectory stream on stdout.
#include <boost/program_options.hpp>
#include <cstdio>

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
        if (!vt::parse_options(argc, argv, desc, {}, {"scene", 1}, vm,
                               "The trajectory format is described in docs/formats/trajectory.md; the scene keys "
                               "and their defaults in docs/scenes.md.\n"))
            return 0;
        const vt::SimulationRequest req = vt::simulation_request(vm);
        const vt::Scene scene = vt::load_scene(req.scene_path, req.overrides);
        static char buffer[1 << 20];
        std::setvbuf(stdout, buffer, _IOFBF, sizeof buffer);
        if (vm["describe"].as<bool>()) {
            const vt::Header echo = scene.echo();
            for (const auto& [k, v] : echo.entries()) std::printf("%s %s\n", k.c_str(), v.c_str());
            return 0;
        }
        if (vm["calibrate"].as<bool>()) vt::write_calibration(scene, stdout, "dem", vt::command_line(argc, argv));
        else vt::simulate(scene, {}, req, stdout, "dem", vt::command_line(argc, argv));
        return 0;
    });
}
