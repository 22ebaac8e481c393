// einstein: counts tables -> the flow table (baseline) or the temps table
// (baseline + probes), SPEC section 5, docs/formats/flow.md and temps.md.
#include <boost/program_options.hpp>
#include <cstdio>
#include <iostream>

#include "cli.hpp"
#include "counts.hpp"
#include "einstein.hpp"
#include "errors.hpp"
#include "options.hpp"

namespace po = boost::program_options;

int main(int argc, char** argv) {
    return vt::run_tool("einstein", [&] {
        std::vector<std::string> base_paths, paths;
        po::options_description visible(
            "Usage: einstein BASE.counts...                          (flow table)\n"
            "       einstein --base BASE.counts [--base ...] PROBE.counts...   (temps table)\n"
            "Without --base: the flow table of baseline (f = 0) counts files; with --base: the temps\n"
            "table for every force_cell line of the probe files, P_perp from the baselines and J_perp\n"
            "from the probes. Several files of one role are replicas: their blocks are combined.\n"
            "Every J, P and T has a delete-one-block jackknife error. Output on standard output.\n"
            "Example: einstein base-1.counts base-2.counts > base.flow\n"
            "         einstein --base base-1.counts --base base-2.counts probe-0.1.counts > probe.temps\n\n"
            "Options");
        visible.add_options()
            ("help,h", "show this help and exit")
            ("base", po::value(&base_paths),
             "a baseline counts file (repeat for replicas); switches to the temps table");
        po::options_description hidden;
        hidden.add_options()("input", po::value(&paths));
        po::variables_map vm;
        if (!vt::parse_options(argc, argv, visible, hidden, {"input", -1}, vm)) return 0;
        if (paths.empty())
            throw vt::InputError(base_paths.empty() ? "no counts file given (see --help)"
                                                    : "no probe counts file given after the --base files");

        auto read_all = [](const std::vector<std::string>& list) {
            std::vector<vt::Counts> out;
            for (const auto& p : list) out.push_back(vt::read_counts(p));
            return out;
        };
        const std::vector<vt::Counts> inputs = read_all(paths);
        if (base_paths.empty()) {
            const auto rows = vt::compute_flow(inputs);
            if (inputs.front().header.has("force_cell"))
                std::cerr << "einstein: note: " << inputs.front().source
                          << " has force_cell lines: this is the flow of forced runs, not a baseline\n";
            vt::Header h = vt::einstein_header(inputs, {});
            h.add_provenance("einstein", vt::command_line(argc, argv));
            vt::write_flow_table(stdout, h, rows);
        } else {
            const std::vector<vt::Counts> base = read_all(base_paths);
            const auto rows = vt::compute_temps(base, inputs);
            vt::Header h = vt::einstein_header(base, inputs);
            h.add_provenance("einstein", vt::command_line(argc, argv));
            vt::write_temps_table(stdout, h, rows);
        }
        return 0;
    });
}
