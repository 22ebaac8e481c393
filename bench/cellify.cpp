// bench-cellify: particle-frames/s of cellify's reading and counting on a
// binary stream held in memory (100 disks random-walking in the uniform
// scene's 11 x 13 grid by default). Prints one line; best of --repeat passes.
#include <boost/program_options.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <vector>

#include "cli.hpp"
#include "counts.hpp"
#include "errors.hpp"
#include "options.hpp"
#include "rng.hpp"
#include "trajectory.hpp"

namespace po = boost::program_options;

// A binary stream of `particles` random walkers (steps ~0.1 cell per frame,
// reflected by the walls), so that cell changes are frequent as in dem output.
static std::vector<char> make_stream(long long particles, long long frames) {
    char* buf = nullptr;
    std::size_t size = 0;
    std::FILE* out = open_memstream(&buf, &size);
    if (!out) throw vt::RuntimeFailure("open_memstream failed");
    vt::Header h = vt::TrajectoryMeta::stream_keys(true, particles, {}, 1, 98, 0.01, frames, false);
    h.add("scene.cells.ell", "1");
    h.add("scene.cells.nx", "11");
    h.add("scene.cells.ny", "13");
    h.add("scene.cells.frame", "vessel");
    vt::TrajectoryWriter w(out, h, true, particles, 2);
    vt::Rng rng(1);
    std::vector<float> xy(2 * particles);
    for (long long p = 0; p < particles; ++p) {
        xy[2 * p] = static_cast<float>(11 * rng.uniform());
        xy[2 * p + 1] = static_cast<float>(13 * rng.uniform());
    }
    auto reflect = [](float v, float hi) { return v < 0 ? -v : (v > hi ? 2 * hi - v : v); };
    for (long long n = 0; n < frames; ++n) {
        const double yb = 0.5 * std::sin(0.3 * n);
        std::vector<float> lab(xy);
        for (long long p = 0; p < particles; ++p) lab[2 * p + 1] += static_cast<float>(yb);
        w.write(0.01 * n, yb, lab.data());
        for (long long p = 0; p < particles; ++p) {
            xy[2 * p] = reflect(xy[2 * p] + 0.1f * static_cast<float>(rng.normal()), 11);
            xy[2 * p + 1] = reflect(xy[2 * p + 1] + 0.1f * static_cast<float>(rng.normal()), 13);
        }
    }
    w.flush();
    std::fclose(out);
    std::vector<char> data(buf, buf + size);
    std::free(buf);
    return data;
}

int main(int argc, char** argv) {
    return vt::run_tool("bench-cellify", [&] {
        long long particles = 100, frames = 200000;
        int repeat = 5;
        po::options_description opts("Usage: bench-cellify [options]\nOptions");
        opts.add_options()("help,h", "show this help and exit")
            ("particles", po::value(&particles)->default_value(particles), "particles per frame")
            ("frames", po::value(&frames)->default_value(frames), "frames in the stream")
            ("repeat", po::value(&repeat)->default_value(repeat), "passes; the best is reported");
        po::variables_map vm;
        if (!vt::parse_options(argc, argv, opts, {}, {}, vm)) return 0;
        if (particles < 1 || frames < 2 || repeat < 1)
            throw vt::InputError("need particles >= 1, frames >= 2, repeat >= 1");
        std::vector<char> stream = make_stream(particles, frames);
        double best = 0;
        for (int r = 0; r < repeat; ++r) {
            std::FILE* in = fmemopen(stream.data(), stream.size(), "rb");
            if (!in) throw vt::RuntimeFailure("fmemopen failed");
            const auto start = std::chrono::steady_clock::now();
            vt::TrajectoryReader reader(in, "memory");
            vt::CountSummary summary;
            vt::count_trajectory(reader, "memory", vt::CountOptions{}, summary);
            const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            std::fclose(in);
            best = std::max(best, static_cast<double>(summary.particle_frames) / s);
        }
        std::printf("cellify: %.2g particle-frames/s (target 3e8)\n", best);
        return 0;
    });
}
