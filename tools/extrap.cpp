// extrap: per cell, the weighted straight line T(f) = Teff + slope f through
// the temps tables' points; Teff is the zero-force temperature.
#include <boost/program_options.hpp>
#include <cstdio>
#include <iostream>

#include "cli.hpp"
#include "extrapolate.hpp"
#include "options.hpp"

namespace po = boost::program_options;

int main(int argc, char** argv) {
    return vt::run_tool("extrap", [&] {
        vt::ExtrapOptions opt;
        std::vector<std::string> inputs;
        po::options_description visible(
            "Usage: extrap [options] TEMPS...\n"
            "Fits T(f) = Teff + slope*f per cell (weights 1/T_err^2) over all rows of the\n"
            "temps tables (one per force or probe group; '-' = standard input) and writes\n"
            "the teff table on standard output. Rows whose flag is not 'ok' are not fitted.\n"
            "Example:\n"
            "  extrap f0.1.temps f0.2.temps f0.4.temps f0.5.temps > uniform.teff\n"
            "Options");
        visible.add_options()("help,h", "show this help and exit")(
            "max-rel-error", po::value(&opt.max_rel_error)->default_value(opt.max_rel_error),
            "flag large_error when Teff_err/Teff is above this")(
            "min-p-value", po::value(&opt.min_p_value)->default_value(opt.min_p_value),
            "flag poor_fit when the chi^2 probability of the line is below this (0: never)")(
            "drop-flagged", po::bool_switch(&opt.drop_flagged),
            "leave cells whose flag is not 'ok' out of the output")(
            "data-weights", po::bool_switch(),
            "plain weights 1/T_err^2 instead of the errors taken at the fitted line (docs/analysis.md)");
        po::options_description hidden;
        hidden.add_options()("temps", po::value(&inputs));
        po::variables_map vm;
        if (!vt::parse_options(argc, argv, visible, hidden, {"temps", -1}, vm)) return 0;
        opt.model_weights = !vm["data-weights"].as<bool>();

        vt::TeffTable table = vt::extrapolate_files(inputs, opt);
        table.header.add_provenance("extrap", vt::command_line(argc, argv));
        vt::write_teff(stdout, table.header, table.rows);
        std::cerr << "extrap: " << vt::flag_summary(table.rows) << "\n";
        return 0;
    });
}
