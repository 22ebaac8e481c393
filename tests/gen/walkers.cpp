// gen-walkers: a trajectory stream of independent lattice walkers with exactly
// known hop probabilities, to test cellify + einstein (and the `validate`
// campaign) against exact answers. See --help for the model.
#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <vector>

#include "cli.hpp"
#include "errors.hpp"
#include "options.hpp"
#include "header.hpp"
#include "rng.hpp"
#include "trajectory.hpp"

namespace po = boost::program_options;

namespace {

// Hop probabilities per frame out of one cell, to its four neighbours.
struct Hops {
    double xp = 0, xm = 0, yp = 0, ym = 0;
};

struct Model {
    int nx = 5, ny = 4;
    double ell = 1;
    bool vessel = true;
    double hop = 0.1, drift_x = 0, drift_y = 0, temperature = 1, mass = 1, gravity = 98;
    std::vector<std::string> cell_hops, forces;
};

std::string cell_name(int i, int j) { return "(" + std::to_string(i) + "," + std::to_string(j) + ")"; }

// The exact hop table, cell index (i-1) + nx (j-1); validates the options.
std::vector<Hops> hop_table(const Model& m, std::vector<vt::ForceCell>& forced) {
    std::vector<double> base(static_cast<std::size_t>(m.nx) * m.ny, m.hop);
    auto index = [&](int i, int j, const std::string& what) {
        if (i < 1 || i > m.nx || j < 1 || j > m.ny)
            throw vt::InputError(what + ": cell " + cell_name(i, j) + " outside the " + std::to_string(m.nx) +
                                 " x " + std::to_string(m.ny) + " grid");
        return static_cast<std::size_t>((i - 1) + m.nx * (j - 1));
    };
    for (const auto& s : m.cell_hops) {
        int i, j;
        double p;
        char extra;
        if (std::sscanf(s.c_str(), "%d %d %lf %c", &i, &j, &p, &extra) != 3)
            throw vt::InputError("--cell-hop expects 'I J P', found '" + s + "'");
        base[index(i, j, "--cell-hop")] = p;
    }
    std::vector<Hops> hops(base.size());
    for (std::size_t c = 0; c < base.size(); ++c)
        hops[c] = {base[c] + m.drift_x / 2, base[c] - m.drift_x / 2, base[c] + m.drift_y / 2,
                   base[c] - m.drift_y / 2};
    std::vector<char> is_forced(base.size(), 0);
    for (const auto& s : m.forces) {
        const vt::ForceCell fc = vt::parse_force_cell(s, "--force");
        const std::size_t c = index(fc.i, fc.j, "--force");
        if (is_forced[c]) throw vt::InputError("--force: cell " + cell_name(fc.i, fc.j) + " forced twice");
        is_forced[c] = 1;
        // The force component along each lattice axis biases the hops along
        // it: p(+-) = p exp(+-f_a ell / 2T), detailed balance at temperature T.
        const double f = fc.f_over_mg * m.mass * m.gravity;
        const double ax = f * fc.ex * m.ell / (2 * m.temperature), ay = f * fc.ey * m.ell / (2 * m.temperature);
        hops[c].xp *= std::exp(ax), hops[c].xm *= std::exp(-ax);
        hops[c].yp *= std::exp(ay), hops[c].ym *= std::exp(-ay);
        forced.push_back(fc);
    }
    for (std::size_t c = 0; c < hops.size(); ++c) {
        const Hops& h = hops[c];
        if (!(h.xp >= 0 && h.xm >= 0 && h.yp >= 0 && h.ym >= 0 && h.xp + h.xm + h.yp + h.ym <= 1))
            throw vt::InputError("cell " + cell_name(int(c % m.nx) + 1, int(c / m.nx) + 1) +
                                 ": hop probabilities x+ " + vt::format_double(h.xp) + ", x- " +
                                 vt::format_double(h.xm) + ", y+ " + vt::format_double(h.yp) + ", y- " +
                                 vt::format_double(h.ym) + " must be >= 0 and add up to at most 1");
    }
    return hops;
}

}  // namespace

int main(int argc, char** argv) {
    return vt::run_tool("gen-walkers", [&] {
        Model m;
        long long walkers = 100, frames = 1000;
        unsigned long long seed = 1;
        double sample_dt = 0.01, amplitude = 0, omega = 1;
        std::string frame = "vessel", format = "binary";
        po::options_description opts(
            "Usage: gen-walkers [options] > walkers.traj\n"
            "Writes a trajectory stream (SPEC section 5) of independent walkers on the cell centres of an\n"
            "NX x NY grid of side ELL, with exactly known hop probabilities, for testing cellify and\n"
            "einstein against exact answers.\n\n"
            "Model. Each frame a walker in cell (i,j) hops to (i+-1, j) with probability p_x+- and to\n"
            "(i, j+-1) with p_y+-, or stays; with P the cell's hop probability (--hop, --cell-hop):\n"
            "  p_x+- = P +- DX/2,  p_y+- = P +- DY/2                        (--drift-x DX, --drift-y DY)\n"
            "and in a forced cell 'I J EX EY F_OVER_MG' (--force), with f = F_OVER_MG * mass * gravity,\n"
            "  p_x+- *= exp(+-f EX ELL / 2T),  p_y+- *= exp(+-f EY ELL / 2T)   (--temperature T).\n"
            "A walker that leaves the grid is written one frame at the centre of the outside cell it\n"
            "hopped to, then re-enters at a uniformly random cell (not a counted move: its first frame\n"
            "is outside). So in every cell, exactly: Pxout = p_x+ + p_x-, Pyout = p_y+ + p_y-,\n"
            "J = ELL (p_x+ - p_x-, p_y+ - p_y-); without forcing J = ELL (DX, DY), and along a lattice\n"
            "axis in a forced cell einstein's T is (f ELL/2) / sinh(f ELL/2T).\n"
            "Positions: x = (i - 1/2) ELL, y = y_bottom + (j - 1/2) ELL (vessel frame) or (j - 1/2) ELL\n"
            "(lab frame), y_bottom = A sin(omega t), t = n sample_dt. The header carries the grid as\n"
            "scene.cells.*, the model as scene.walkers.*, the forced cells as force_cell lines.\n"
            "Example: gen-walkers --nx 4 --ny 3 --drift-x 0.04 --seed 2 | cellify > walkers.counts\n\n"
            "Options");
        opts.add_options()
            ("help,h", "show this help and exit")
            ("nx", po::value(&m.nx)->default_value(m.nx), "cells across")
            ("ny", po::value(&m.ny)->default_value(m.ny), "cells up")
            ("ell", po::value(&m.ell)->default_value(m.ell), "cell side")
            ("frame", po::value(&frame)->default_value(frame),
             "vessel or lab: the frame the walkers' cells are in")
            ("walkers", po::value(&walkers)->default_value(walkers), "number of walkers")
            ("frames", po::value(&frames)->default_value(frames), "number of frames")
            ("seed", po::value(&seed)->default_value(seed), "random seed")
            ("sample-dt", po::value(&sample_dt)->default_value(sample_dt), "time between frames")
            ("hop", po::value(&m.hop)->default_value(m.hop, "0.1"),
             "P: hop probability per frame to each neighbour")
            ("cell-hop", po::value(&m.cell_hops)->composing(), "'I J P': another P in cell (I,J) (repeatable)")
            ("drift-x", po::value(&m.drift_x)->default_value(m.drift_x), "DX: p_x+ - p_x- in every cell")
            ("drift-y", po::value(&m.drift_y)->default_value(m.drift_y), "DY: p_y+ - p_y- in every cell")
            ("force", po::value(&m.forces)->composing(),
             "'I J EX EY F_OVER_MG': a forced cell, written as a force_cell line (repeatable)")
            ("temperature", po::value(&m.temperature)->default_value(m.temperature), "T of the forced hops")
            ("mass", po::value(&m.mass)->default_value(m.mass), "particle mass (header key mass)")
            ("gravity", po::value(&m.gravity)->default_value(m.gravity), "gravity (header key gravity)")
            ("amplitude", po::value(&amplitude)->default_value(amplitude), "A of the bottom's motion")
            ("omega", po::value(&omega)->default_value(omega), "omega of the bottom's motion")
            ("format", po::value(&format)->default_value(format), "binary or text");
        po::variables_map vm;
        if (!vt::parse_options(argc, argv, opts, {}, {}, vm)) return 0;
        if (frame != "vessel" && frame != "lab") throw vt::InputError("--frame must be vessel or lab");
        if (format != "binary" && format != "text") throw vt::InputError("--format must be binary or text");
        if (m.nx < 1 || m.ny < 1 || !(m.ell > 0) || walkers < 1 || frames < 0 || !(sample_dt > 0) ||
            !(m.temperature > 0) || !(m.mass > 0) || !(m.gravity >= 0))
            throw vt::InputError("need nx, ny, walkers >= 1, frames >= 0 and ell, sample-dt, temperature, "
                                 "mass > 0, gravity >= 0");
        m.vessel = frame == "vessel";
        std::vector<vt::ForceCell> forced;
        const std::vector<Hops> hops = hop_table(m, forced);

        vt::Header h = vt::TrajectoryMeta::stream_keys(format == "binary", walkers, {}, m.mass, m.gravity,
                                                       sample_dt, frames, false);
        h.add("scene.cells.ell", m.ell);
        h.add("scene.cells.nx", std::to_string(m.nx));
        h.add("scene.cells.ny", std::to_string(m.ny));
        h.add("scene.cells.frame", frame);
        h.add("scene.walkers.hop", m.hop);
        for (const auto& s : m.cell_hops) h.add("scene.walkers.cell_hop", s);
        h.add("scene.walkers.drift_x", m.drift_x);
        h.add("scene.walkers.drift_y", m.drift_y);
        h.add("scene.walkers.temperature", m.temperature);
        h.add("scene.drive.amplitude", amplitude);
        h.add("scene.drive.omega", omega);
        h.add("scene.run.duration", static_cast<double>(frames) * sample_dt);
        h.add("scene.run.seed", std::to_string(seed));
        h.add("seed", std::to_string(seed));
        for (const auto& fc : forced) h.add("force_cell", vt::format_force_cell(fc));
        h.add_provenance("gen-walkers", vt::command_line(argc, argv));
        vt::TrajectoryWriter writer(stdout, h, format == "binary", walkers, 2);

        vt::Rng rng(seed);
        std::vector<int> ci(walkers), cj(walkers);
        auto enter = [&](std::size_t w) {
            ci[w] = 1 + static_cast<int>(rng.below(m.nx));
            cj[w] = 1 + static_cast<int>(rng.below(m.ny));
        };
        for (std::size_t w = 0; w < ci.size(); ++w) enter(w);
        std::vector<float> data(2 * walkers);
        for (long long n = 0; n < frames; ++n) {
            const double t = static_cast<double>(n) * sample_dt, yb = amplitude * std::sin(omega * t);
            for (std::size_t w = 0; w < ci.size(); ++w) {
                data[2 * w] = static_cast<float>((ci[w] - 0.5) * m.ell);
                data[2 * w + 1] = static_cast<float>((m.vessel ? yb : 0.0) + (cj[w] - 0.5) * m.ell);
            }
            writer.write(t, yb, data.data());
            for (std::size_t w = 0; w < ci.size(); ++w) {
                if (ci[w] < 1 || ci[w] > m.nx || cj[w] < 1 || cj[w] > m.ny) {
                    enter(w);
                    continue;
                }
                const Hops& p = hops[(ci[w] - 1) + m.nx * (cj[w] - 1)];
                const double u = rng.uniform();
                if (u < p.xp) ++ci[w];
                else if (u < p.xp + p.xm) --ci[w];
                else if (u < p.xp + p.xm + p.yp) ++cj[w];
                else if (u < p.xp + p.xm + p.yp + p.ym) --cj[w];
            }
        }
        writer.flush();
        return 0;
    });
}
