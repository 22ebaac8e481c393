#pragma once
// Calibration of each contact type of a scene (dem --calibrate, SPEC §3):
// the analytic (k, eta, e, t_c) and e, t_c measured by a simulated head-on
// collision with the engine itself at the scene's time step.
//
// A single collision's measured e depends on where in a step the contact
// begins and ends (the dashpot switches on and off between two steps, a
// first-order effect of either sign); the bed samples those phases
// uniformly, so the figure that matters is the mean over phases, which is
// second order in dt. Both are reported: the mean over `phases` evenly
// spread impact phases, and the largest deviation of a single phase, which
// is bounded by about e * eta dt / m_eff (two switches of gamma dt each;
// measured 0.95-0.98 of that bound, tests/unit/test_collision.cpp).
#include <string>
#include <vector>

#include "scene.hpp"

namespace vt {

struct ContactCalibration {
    std::string name;        // "a-b" for two species, "a-wall" for a disk against a wall
    Calibration analytic;    // from the contact's k and eta with its reduced mass
    double m_eff = 0;
    double e_mean = 0, tc_mean = 0;      // measured, mean over phases
    double e_worst = 0, tc_worst = 0;    // largest |measured - analytic| of one phase
    bool rebound = true;                 // false: overdamped, the disks never separate
};

// One head-on collision: contact type between species a and b (b < 0: the
// left wall), the contact beginning a fraction `phase` in (0,1] into a step.
// Returns measured (e, t_c); t_c is nan without rebound.
std::pair<double, double> head_on_collision(const Scene& scene, std::size_t a, long b, double phase);

// Every contact type of the scene: each species pair and each species
// against a wall.
std::vector<ContactCalibration> calibrate_scene(const Scene& scene, int phases);

}  // namespace vt
