// Throughput of the simulator on the uniform scene, with and without
// friction, as `dem` runs it: binary stream at the scene's sampling
// interval, written to /dev/null. Prints steps/s and records/s.
#include <boost/program_options.hpp>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "cli.hpp"
#include "dem/simulate.hpp"
#include "errors.hpp"
#include "header.hpp"
#include "options.hpp"

namespace po = boost::program_options;

int main(int argc, char** argv) {
    return vt::run_tool("bench-dem", [&] {
        std::vector<std::string> args;
        po::options_description opts(
            "Usage: bench-dem [SCENE.ini [STEPS]]\n"
            "Steps/s of dem on the scene (default pipelines/scenes/uniform.ini, run from the source tree),\n"
            "frictionless and with friction (mu = 0.5), STEPS steps each (default 2000000) from the lattice\n"
            "start, binary stream at the scene's sampling interval to /dev/null.\n"
            "Example: bench-dem pipelines/scenes/uniform.ini 500000\nOptions");
        opts.add_options()("help,h", "show this help and exit");
        po::options_description hidden;
        hidden.add_options()("args", po::value(&args));
        po::variables_map vm;
        if (!vt::parse_options(argc, argv, opts, hidden, {"args", -1}, vm)) return 0;
        if (args.size() > 2)
            throw vt::InputError("expected at most SCENE.ini and STEPS, found " + std::to_string(args.size()) +
                                 " arguments");
        const std::string scene_path = args.empty() ? "pipelines/scenes/uniform.ini" : args[0];
        const long long steps = args.size() > 1 ? vt::parse_int(args[1], "STEPS") : 2'000'000;
        if (steps < 1) throw vt::InputError("STEPS: expected at least 1, found " + args[1]);
        std::FILE* null = std::fopen("/dev/null", "wb");
        if (!null) throw vt::RuntimeFailure("cannot open /dev/null");
        // Unbuffered, as dem's stdout (vt::prepare_stream_stdout): the
        // trajectory writer's blocks go to write(2) as they are.
        std::setvbuf(null, nullptr, _IONBF, 0);
        // The time step does not depend on friction: STEPS steps are one duration for both.
        const double duration = static_cast<double>(steps) * vt::load_scene(scene_path, {}).dt;
        for (const char* mu : {"0", "0.5"}) {
            vt::SimulationRequest req;
            req.scene_path = scene_path;
            req.overrides = {std::string("friction.mu=") + mu, "run.equilibrate=0",
                             "run.duration=" + std::to_string(duration)};
            const vt::Scene scene = vt::load_scene(scene_path, req.overrides);
            const auto t0 = std::chrono::steady_clock::now();
            vt::simulate(scene, {}, req, null, "bench-dem", "bench-dem");
            const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            const double frames = static_cast<double>(steps) / static_cast<double>(scene.sample_every);
            const bool frictionless = mu[0] == '0' && mu[1] == 0;
            std::printf("dem %-12s %lld steps  %.3g s  %.3g steps/s  %.3g particle-steps/s  %.3g records/s "
                        "(target %s steps/s)\n",
                        frictionless ? "frictionless" : "friction", steps, secs, static_cast<double>(steps) / secs,
                        static_cast<double>(steps) / secs * scene.particles(), frames * scene.particles() / secs,
                        frictionless ? "1e6" : "0.7e6");
        }
        std::fclose(null);
        return 0;
    });
}
