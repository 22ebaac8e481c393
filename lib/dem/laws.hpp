#pragma once
// Contact-law evaluators (SPEC section 3), written once and used by the one
// generic force loop for disk-disk and disk-wall contacts alike.
//
// Sign conventions: a contact between "i" and "j" (for a wall, the disk is i
// and the wall is j) has overlap delta > 0, unit normal n from i to j,
// tangent t = (-n_y, n_x), relative velocity v = v_j - v_i. The force on j is
// F_n n + F_t t, the force on i is its opposite, and both bodies receive the
// torque -F_t r (r its radius; a wall has none).
#include <cmath>

namespace vt {

// Linear spring-dashpot: F_n = k delta - eta v.n. Not clamped at zero: the
// analytic e and t_c of SPEC §3 are those of the unclamped law.
struct NormalLaw {
    double k, eta;
    double force(double delta, double vn) const { return k * delta - eta * vn; }
};

// Cundall-Strack tangential spring k_t with dashpot eta_t on the accumulated
// tangential displacement xi, capped by Coulomb |F_t| <= mu |F_n|. When the
// cap binds the spring is truncated (k_t xi = -F_t): the contact slides.
struct CoulombLaw {
    double kt, etat, mu;
    // xi advances by the slip velocity at the half step (the midpoint rule);
    // the dashpot acts on the predicted end-of-step slip velocity, like the
    // normal dashpot. Returns F_t and updates xi.
    double force(double& xi, double vt_half, double vt_pred, double fn, double dt) const {
        xi += vt_half * dt;
        double ft = -kt * xi - etat * vt_pred;
        const double cap = mu * std::fabs(fn);
        if (std::fabs(ft) > cap) {
            ft = std::copysign(cap, ft);
            xi = -ft / kt;
        }
        return ft;
    }
};

}  // namespace vt
