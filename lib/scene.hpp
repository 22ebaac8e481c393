#pragma once
// Scene files (SPEC section 4): Boost.ProgramOptions config syntax,
// "key = value" under "[section]" headings. A scene states only what it
// uses; every key it leaves out has a documented default (docs/scenes.md) or
// switches its feature off. Unknown keys, missing required keys and
// contradictory pairs are InputErrors naming the key.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "contact.hpp"
#include "grid.hpp"
#include "header.hpp"

namespace vt {

struct Species {
    std::string name;
    long long count = 0;
    double diameter = 1, mass = 1;
    Calibration law;  // against a disk of the same species (m_eff = m/2)
    double radius() const { return diameter / 2; }
};

struct Scene {
    std::string source;  // file name, for messages

    // [vessel]
    double width = 0;
    double wall_factor = 1;         // walls and bottom: k and eta times this
    bool side_walls_move = true;    // side walls move with the bottom
    double lid = std::numeric_limits<double>::quiet_NaN();  // lid height above the bottom; nan: none
    // [drive] bottom at y_b(t) = amplitude sin(omega t)
    double amplitude = 0, omega = 0;
    // [gravity]
    double g = 98;
    // [particles] (one species, named "all") or [species.NAME] (several)
    std::vector<Species> species;
    bool multi_species = false;
    // [friction] off when mu == 0
    double mu = 0;
    double kt_over_k = 2.0 / 7.0;   // tangential spring k_t = kt_over_k * k
    double etat_over_eta = 0.5;     // tangential dashpot eta_t = etat_over_eta * eta
    // [run]
    int steps_per_contact = 50;
    double equilibrate = 0, duration = 0;
    long long sample_every = 2;  // converged within errors (docs/convergence.md)
    std::uint64_t seed = 1;
    // Abort when a disk-disk overlap reaches this fraction of the smaller
    // diameter. The paper scenes' soft contacts under their strong drive
    // reach 0.9996 (measured, docs/physics.md), so the default is the
    // physical limit: at 1 two equal centres coincide and the normal is gone.
    double max_overlap = 1.0;
    // Walls are one-sided: any depth is pushed back, so only a runaway goes
    // deep. The paper scenes reach 1.02 diameters at the bottom (measured).
    double max_wall_overlap = 2.0;
    // [cells]
    Grid grid;
    Region region;

    // Derived.
    double dt = 0;                  // min over contact types of their time scale / steps_per_contact
    std::string stiffest;           // which contact type set dt
    double acceleration() const { return amplitude * omega * omega / g; }  // Gamma
    bool friction() const { return mu > 0; }
    long long particles() const;
    double reference_mass() const { return species.front().mass; }  // the m of f = (f/mg) m g

    // Contact law between species a and b (averages, SPEC §3), and of a
    // disk of species a against a wall (its own values times wall_factor).
    ContactLaw pair_law(std::size_t a, std::size_t b) const;
    ContactLaw wall_law(std::size_t a) const;

    // Every resolved value, derived ones included, as "scene.<section>.<key>".
    Header echo() const;
};

// Reads a scene file and applies overrides "section.key=value" in order.
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});

}  // namespace vt
