#pragma once
// The linear spring-dashpot contact and its calibration (SPEC section 3).
// A contact type is given as (k, eta) or as (e, t_c); the other pair follows
// from the two-body reduced mass m_eff:
//   omega0^2 = k / m_eff,  gamma = eta / (2 m_eff),
//   t_c = pi / sqrt(omega0^2 - gamma^2),  e = exp(-gamma t_c).
#include <cmath>
#include <string>

namespace vt {

struct ContactLaw {
    double k = 0;    // spring constant (force per overlap)
    double eta = 0;  // dashpot, a force coefficient (force per relative velocity)
};

struct Calibration {
    double k = 0, eta = 0;
    double e = 0;    // coefficient of restitution (0 when overdamped)
    double tc = 0;   // contact duration (nan when overdamped: no rebound)
    double tau = 0;  // the time scale that sets dt (see time_scale)
    bool overdamped = false;
};

// (k, eta) -> (e, t_c). k > 0, eta >= 0.
Calibration calibrate_from_k_eta(double k, double eta, double m_eff);
// (e, t_c) -> (k, eta). 0 < e <= 1, t_c > 0.
Calibration calibrate_from_e_tc(double e, double tc, double m_eff);

// The contact's time scale for the step size. For the well underdamped
// contacts of every scene it is t_c (SPEC: dt = t_c / steps_per_contact).
// Near and beyond critical damping t_c grows without bound (or does not
// exist) while the explicit dashpot needs gamma*dt small, so there it is
// pi/gamma; the two agree at gamma = omega0/sqrt(2) (e = exp(-pi)).
double time_scale(double k, double eta, double m_eff);

}  // namespace vt
