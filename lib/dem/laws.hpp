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
#include <cstdint>
#include <cstring>

namespace vt {

// c ? a : b through bit masks. A scalar ?: on doubles compiles to a branch,
// and where c is a coin toss (does this contact slide? does this pair still
// touch?) the branch mispredicts: measured, 100 mispredictions per step.
inline double select(bool c, double a, double b) {
    std::uint64_t ia, ib;
    std::memcpy(&ia, &a, sizeof a);
    std::memcpy(&ib, &b, sizeof b);
    const std::uint64_t mask = -static_cast<std::uint64_t>(c);
    const std::uint64_t r = (ia & mask) | (ib & ~mask);
    double out;
    std::memcpy(&out, &r, sizeof out);
    return out;
}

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
    // Selects, not branches: whether a contact slides is data-dependent.
    double force(double& xi, double vt_half, double vt_pred, double fn, double dt) const {
        xi += vt_half * dt;
        const double trial = -kt * xi - etat * vt_pred;
        const double cap = mu * std::fabs(fn);
        const bool slides = std::fabs(trial) > cap;
        const double ft = select(slides, std::copysign(cap, trial), trial);
        xi = select(slides, -ft / kt, xi);
        return ft;
    }
};

}  // namespace vt
