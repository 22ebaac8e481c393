// cellify: trajectory stream -> counts table (SPEC section 5, docs/formats/counts.md).
#include <boost/program_options.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>

#include "cli.hpp"
#include "counts.hpp"
#include "errors.hpp"
#include "header.hpp"
#include "io.hpp"
#include "options.hpp"
#include "trajectory.hpp"

namespace po = boost::program_options;

int main(int argc, char** argv) {
    return vt::run_tool("cellify", [&] {
        vt::CountOptions opt;
        std::string input = "-";
        double ell = 0;
        int nx = 0, ny = 0;
        std::string frame;
        po::options_description visible(
            "Usage: cellify [options] [TRAJECTORY|-]\n"
            "Counts cell transitions of a trajectory stream (binary or text, file or standard input)\n"
            "and writes the counts table on standard output; frames, particle-frames and the rate on\n"
            "standard error. The grid comes from the stream's scene.cells.* header keys unless given.\n"
            "Example: dem pipelines/scenes/uniform.ini | cellify --blocks 32 > base.counts\n\n"
            "Options");
        visible.add_options()
            ("help,h", "show this help and exit")
            ("ell", po::value(&ell), "cell side (default: scene.cells.ell of the stream)")
            ("nx", po::value(&nx), "cells across (default: scene.cells.nx)")
            ("ny", po::value(&ny), "cells up (default: scene.cells.ny)")
            ("frame", po::value(&frame),
             "vessel (height above the moving bottom) or lab (default: scene.cells.frame)")
            ("blocks", po::value(&opt.blocks)->default_value(32),
             "number of blocks for the error bars: block_frames = ceil((frames - 1) / blocks)")
            ("block-frames", po::value(&opt.block_frames), "frame pairs per block (instead of --blocks)")
            ("species", po::value(&opt.species), "count only this species (default: every particle)")
            ("allow-truncated", "count the complete frames of a stream that ends early (the counts "
                                "header then says 'truncated yes')");
        po::options_description hidden;
        hidden.add_options()("input", po::value(&input));
        po::variables_map vm;
        if (!vt::parse_options(argc, argv, visible, hidden, {"input", 1}, vm)) return 0;
        if (vm.count("ell")) opt.grid.ell = ell;
        if (vm.count("nx")) opt.grid.nx = nx;
        if (vm.count("ny")) opt.grid.ny = ny;
        if (vm.count("frame")) opt.grid.frame = frame;
        if (vm.count("block-frames")) {
            if (!vm["blocks"].defaulted()) throw vt::InputError("give --blocks or --block-frames, not both");
            if (opt.block_frames < 1) throw vt::InputError("--block-frames must be >= 1");
        }

        const auto start = std::chrono::steady_clock::now();
        vt::InputFile in(input);
        vt::TrajectoryReader reader(in.get(), in.name(), vm.count("allow-truncated") > 0);
        vt::CountSummary summary;
        vt::Counts counts = vt::count_trajectory(reader, in.name(), opt, summary);
        counts.header.add_provenance("cellify", vt::command_line(argc, argv));
        vt::write_counts(stdout, counts);
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

        const std::string warning = summary.warning();
        if (!warning.empty()) std::cerr << "cellify: " << warning << "\n";
        char rate[96];
        std::snprintf(rate, sizeof rate, "%.3g s (%.3g particle-frames/s)", seconds,
                      seconds > 0 ? static_cast<double>(summary.particle_frames) / seconds : 0.0);
        std::cerr << "cellify: " << summary.frames << " frames" << (summary.truncated ? " (truncated stream)" : "")
                  << ", " << summary.particle_frames << " particle-frames, " << counts.blocks << " blocks of "
                  << counts.block_frames << " frame pairs, " << rate << "\n";
        return 0;
    });
}
