// correct: the (1 + sqrt 2) neighbour-angle correction T0 = Teff (1+sqrt2)/(1+S)
// of every cell of a teff table, with the flow field of the baseline run.
#include <boost/program_options.hpp>
#include <cstdio>
#include <iostream>

#include "cli.hpp"
#include "correction.hpp"
#include "errors.hpp"
#include "options.hpp"

namespace po = boost::program_options;

int main(int argc, char** argv) {
    return vt::run_tool("correct", [&] {
        vt::CorrectOptions opt;
        std::string flow, teff;
        po::options_description visible(
            "Usage: correct --flow FLOW.tsv TEFF.tsv\n"
            "Corrects Teff of every cell for the angles of its 8 neighbours' flow vectors\n"
            "(S = sum_k -Jhat_k . e_perp, T0 = Teff (1+sqrt2) / (1+S)) and writes the t0\n"
            "table, with the summary over the cells used, on standard output.\n"
            "TEFF.tsv may be '-' (standard input).\n"
            "Example:\n"
            "  correct --flow baseline.flow uniform.teff > uniform.t0\n"
            "Options");
        visible.add_options()("help,h", "show this help and exit")(
            "flow", po::value(&flow)->value_name("FLOW.tsv"), "the baseline flow table (required)")(
            "min-denom-sigmas", po::value(&opt.min_denom_sigmas)->default_value(opt.min_denom_sigmas),
            "flag unstable_denominator when |1+S| is within this many errors of 0");
        po::options_description hidden;
        hidden.add_options()("teff", po::value(&teff));
        po::variables_map vm;
        if (!vt::parse_options(argc, argv, visible, hidden, {"teff", 1}, vm)) return 0;
        if (flow.empty()) throw vt::InputError("--flow FLOW.tsv is required (see --help)");
        if (teff.empty()) throw vt::InputError("no teff table given (use '-' for standard input)");

        vt::T0Table table = vt::correct_files(teff, flow, opt);
        table.header.add_provenance("correct", vt::command_line(argc, argv));
        vt::write_t0(stdout, table.header, table.rows, table.summary);
        std::cerr << "correct: " << vt::flag_summary(table.rows) << "; " << vt::describe(table.summary) << "\n";
        return 0;
    });
}
