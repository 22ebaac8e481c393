// cellify: trajectory stream -> counts table (SPEC section 5, docs/formats/counts.md).
#include <boost/program_options.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>

#include "checkpoint.hpp"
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
        vt::CountCheckpoints ck;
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
                                "header then says 'truncated yes')")
            ("checkpoint", po::value(&ck.path),
             "keep the count's state in FILE (atomically; the one before kept as FILE.prev) every "
             "--checkpoint-every and, instead of a table, when the stream ends short of its frames "
             "(its upstream was stopped); exit status 3 then")
            ("checkpoint-every", po::value(&ck.every),
             "stream time between checkpoints, on the same frames as dem --checkpoint-every (default: a "
             "checkpoint only at a short end)")
            ("resume", po::value(&ck.resume),
             "continue the count of this checkpoint; the input is the rest of its stream (what dem "
             "--resume writes)");
        po::options_description hidden;
        hidden.add_options()("input", po::value(&input));
        po::variables_map vm;
        if (!vt::parse_options(argc, argv, visible, hidden, {"input", 1}, vm,
                               "SIGINT or SIGTERM stops the count of a file at the next frame with --checkpoint; the "
                               "count of a pipe\ngoes on to the stream's end, where its upstream stopped. "
                               "docs/formats/checkpoint.md. Exit status: 0 done,\n1 runtime failure, 2 bad input or "
                               "usage, 3 stopped (checkpoint written).\n"))
            return 0;
        if (vm.count("ell")) opt.grid.ell = ell;
        if (vm.count("nx")) opt.grid.nx = nx;
        if (vm.count("ny")) opt.grid.ny = ny;
        if (vm.count("frame")) opt.grid.frame = frame;
        if (vm.count("block-frames")) {
            if (!vm["blocks"].defaulted()) throw vt::InputError("give --blocks or --block-frames, not both");
            if (opt.block_frames < 1) throw vt::InputError("--block-frames must be >= 1");
        }
        if (vm.count("checkpoint") && vm.count("allow-truncated"))
            throw vt::InputError("give --checkpoint or --allow-truncated, not both (with --checkpoint a short "
                                 "stream is a stop to resume from)");
        if (vm.count("checkpoint-every") && (ck.path.empty() || !(ck.every > 0) || !std::isfinite(ck.every)))
            throw vt::InputError("--checkpoint-every needs --checkpoint FILE and a time > 0");

        const auto start = std::chrono::steady_clock::now();
        vt::InputFile in(input, true);
        vt::CountSummary summary;
        std::optional<vt::Counts> counts =
            vt::count_checkpointed(in.get(), in.name(), opt, vm.count("allow-truncated") > 0, ck, summary);
        if (!counts) return vt::exit_stopped;
        // Checkpointing options are run control, not provenance: a table
        // counted in stopped-and-resumed pieces is that of one count.
        counts->header.add_provenance("cellify", vt::command_line(argc, argv, vt::run_control_options()));
        vt::write_counts(stdout, *counts);
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

        const std::string warning = summary.warning();
        if (!warning.empty()) std::cerr << "cellify: " << warning << "\n";
        // The rate of this process: the pairs an earlier one counted left out.
        const long long pairs = summary.frames - 1, before = std::max(summary.resumed_frames - 1, 0LL);
        const double mine = static_cast<double>(summary.particle_frames) * static_cast<double>(pairs - before) /
                            static_cast<double>(pairs);
        char rate[96];
        std::snprintf(rate, sizeof rate, "%.3g s (%.3g particle-frames/s)", seconds,
                      seconds > 0 ? mine / seconds : 0.0);
        std::cerr << "cellify: " << summary.frames << " frames" << (summary.truncated ? " (truncated stream)" : "")
                  << (summary.resumed_frames ? " (resumed after " + std::to_string(summary.resumed_frames) + ")" : "")
                  << ", " << summary.particle_frames << " particle-frames, " << counts->blocks << " blocks of "
                  << counts->block_frames << " frame pairs, " << rate << "\n";
        return 0;
    });
}
