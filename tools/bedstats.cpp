// bedstats: bulk figures of a bed from its trajectory stream.
#include <boost/program_options.hpp>
#include <algorithm>
#include <cmath>

#include "bedstats.hpp"
#include "cli.hpp"
#include "errors.hpp"
#include "io.hpp"
#include "options.hpp"

namespace po = boost::program_options;

int main(int argc, char** argv) {
    return vt::run_tool("bedstats", [&] {
        po::options_description desc(
            "bedstats: mean height above the bottom, <vx^2> and the time-averaged vertical velocity per column\n"
            "(vessel frame), each with a standard error from block means; table on stdout, summary on stderr.\n\n"
            "Usage: bedstats [options] [TRAJECTORY|-]\n"
            "Example: dem --velocities --duration 200 pipelines/scenes/uniform.ini | bedstats\n\n"
            "Options");
        desc.add_options()("help,h", "this help")("columns", po::value<int>(),
                                                  "number of columns (default: the header's width, one per unit)")(
            "blocks", po::value<int>()->default_value(32), "blocks for the standard errors")(
            "allow-truncated", po::bool_switch(), "keep the complete frames of a truncated stream")(
            "input", po::value<std::string>()->default_value("-"), "trajectory (also positional; - is stdin)");
        po::variables_map vm;
        if (!vt::parse_options(argc, argv, desc, {}, {"input", 1}, vm)) return 0;
        vt::InputFile file(vm["input"].as<std::string>(), true);
        vt::TrajectoryReader in(file.get(), file.name(), vm["allow-truncated"].as<bool>());
        const auto w = in.meta().header.find("width");
        if (!w) throw vt::InputError(file.name() + ": the header has no 'width'; bedstats needs the vessel width");
        const double width = vt::parse_double(*w, file.name() + ": header key 'width'");
        if (!(width > 0)) throw vt::InputError(file.name() + ": header key 'width': expected a width > 0, found " + *w);
        // One column per unit of width; capped before the cast, bed_stats refuses what is too many.
        const int columns =
            vm.count("columns") ? vm["columns"].as<int>() : static_cast<int>(std::min(std::round(width), 1e9));
        const vt::BedStats s = vt::bed_stats(in, width, columns, vm["blocks"].as<int>());
        vt::Header source = in.meta().header;
        if (in.truncated()) source.add("truncated", "yes: kept " + std::to_string(in.frames_read()) + " frames");
        vt::write_bed_stats(s, source, stdout, vt::command_line(argc, argv));
        std::fprintf(stderr,
                     "bedstats: %lld frames; height %.4g +- %.2g; <vx^2> %.4g +- %.2g; vy(centre) - vy(walls) = %.4g +- "
                     "%.2g (%s)\n",
                     s.frames, s.height.mean, s.height.err, s.vx2.mean, s.vx2.err, s.centre_minus_walls.mean,
                     s.centre_minus_walls.err,
                     std::isnan(s.centre_minus_walls.mean) ? "unknown"
                     : s.centre_minus_walls.mean > 2 * s.centre_minus_walls.err ? "up in the centre, down at the walls"
                     : s.centre_minus_walls.mean < -2 * s.centre_minus_walls.err ? "down in the centre, up at the walls"
                                                                               : "not resolved");
        return 0;
    });
}
