// probe: dem with a small force f e_perp on chosen cells.
#include <boost/program_options.hpp>
#include <cstdio>

#include "checkpoint.hpp"
#include "cli.hpp"
#include "dem/simulate.hpp"
#include "errors.hpp"
#include "options.hpp"
#include "probe.hpp"

namespace po = boost::program_options;

int main(int argc, char** argv) {
    return vt::run_tool("probe", [&] {
        po::options_description desc(
            "probe: the dem simulation with a force f e_perp (f = f_over_mg m g) on every disk whose centre is in a\n"
            "forced cell (vessel frame, the scene's grid); e_perp from the baseline flow table or --direction.\n"
            "Writes the trajectory stream on stdout; its header records every forced cell.\n\n"
            "Usage: probe [dem options] --flow FLOW.tsv --cells \"i,j i,j ...\" --f-over-mg F SCENE.ini\n"
            "Example: probe --flow flow.tsv --cells \"4,3 8,3\" --f-over-mg 0.2 --duration 100 "
            "pipelines/scenes/uniform.ini | cellify > probe.counts\n\n"
            "Options");
        desc.add_options()("help,h", "this help")("flow", po::value<std::string>(),
                                                  "baseline flow table (einstein) giving e_perp of each cell")(
            "direction", po::value<std::string>(), "explicit direction ex,ey for every forced cell, instead of --flow")(
            "cells", po::value<std::string>(), "forced cells, \"i,j i,j ...\" (1-based)")(
            "f-over-mg", po::value<double>(), "force magnitude in units of m g (> 0)")(
            "min-spacing", po::value<int>()->default_value(3),
            "smallest Chebyshev distance between forced cells")(
            "skip-unresolved", po::bool_switch(),
            "drop cells the flow table gives no direction (recorded as skipped_cell lines) instead of refusing");
        vt::add_simulation_options(desc);
        po::variables_map vm;
        if (!vt::parse_options(argc, argv, desc, {}, {"scene", 1}, vm, vt::stopping_help)) return 0;
        if (!vm.count("cells")) throw vt::InputError("--cells is required");
        if (!vm.count("f-over-mg")) throw vt::InputError("--f-over-mg is required");
        const vt::SimulationRequest req = vt::simulation_request(vm);
        const vt::Scene scene = vt::load_scene(req.scene_path, req.overrides);
        vt::ProbeRequest pr;
        pr.cells = vt::parse_cell_list(vm["cells"].as<std::string>());
        pr.f_over_mg = vm["f-over-mg"].as<double>();
        if (vm.count("flow")) pr.flow_path = vm["flow"].as<std::string>();
        if (vm.count("direction")) pr.direction = vt::parse_direction(vm["direction"].as<std::string>());
        pr.min_spacing = vm["min-spacing"].as<int>();
        pr.skip_unresolved = vm["skip-unresolved"].as<bool>();
        const vt::ProbePlan plan = vt::forced_cells(scene, pr);
        for (const auto& [k, v] : plan.skipped.entries())
            std::fprintf(stderr, "probe: cell %s skipped: no flow direction\n", v.c_str());
        vt::prepare_stream_stdout();
        const std::string command = vt::command_line(argc, argv, vt::run_control_options());
        return vt::simulate(scene, plan.forced, req, stdout, "probe", command, plan.skipped) ? 0 : vt::exit_stopped;
    });
}
