// Throughput of the simulator on the uniform scene, with and without
// friction, as `dem` runs it: binary stream at the scene's sampling
// interval, written to /dev/null. Prints steps/s and records/s.
#include <chrono>
#include <cstdio>
#include <string>

#include "dem/simulate.hpp"
#include "errors.hpp"

int main(int argc, char** argv) {
    if (argc > 1 && std::string(argv[1]).rfind("-", 0) == 0) {
        std::printf("usage: bench-dem [SCENE.ini [STEPS]]  (default pipelines/scenes/uniform.ini 2000000)\n"
                    "Steps/s of dem on the scene, frictionless and with friction, stream to /dev/null.\n");
        return 0;
    }
    const std::string scene_path = argc > 1 ? argv[1] : "pipelines/scenes/uniform.ini";
    const long long steps = argc > 2 ? std::stoll(argv[2]) : 2'000'000;
    std::FILE* null = std::fopen("/dev/null", "wb");
    if (!null) return 1;
    for (const char* mu : {"0", "0.5"}) {
        vt::SimulationRequest req;
        req.scene_path = scene_path;
        const vt::Scene probe = vt::load_scene(scene_path, {});
        const double duration = static_cast<double>(steps) * probe.dt;
        req.overrides = {std::string("friction.mu=") + mu, "run.equilibrate=0",
                         "run.duration=" + std::to_string(duration)};
        const vt::Scene scene = vt::load_scene(scene_path, req.overrides);
        const auto t0 = std::chrono::steady_clock::now();
        vt::simulate(scene, {}, req, null, "bench-dem", "bench-dem");
        const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double frames = static_cast<double>(steps) / static_cast<double>(scene.sample_every);
        std::printf("dem %-12s %lld steps  %.3g s  %.3g steps/s  %.3g particle-steps/s  %.3g records/s "
                    "(target %s steps/s)\n",
                    mu[0] == '0' && mu[1] == 0 ? "frictionless" : "friction", steps, secs,
                    static_cast<double>(steps) / secs, static_cast<double>(steps) / secs * scene.particles(),
                    frames * scene.particles() / secs, mu[0] == '0' && mu[1] == 0 ? "1e6" : "0.7e6");
    }
    std::fclose(null);
    return 0;
}
