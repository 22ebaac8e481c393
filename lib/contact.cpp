#include "contact.hpp"

#include <limits>

namespace vt {

Calibration calibrate_from_k_eta(double k, double eta, double m_eff) {
    Calibration c;
    c.k = k;
    c.eta = eta;
    const double w2 = k / m_eff, gamma = eta / (2 * m_eff);
    if (gamma * gamma >= w2) {
        c.overdamped = true;
        c.e = 0;
        c.tc = std::numeric_limits<double>::quiet_NaN();
    } else {
        c.tc = M_PI / std::sqrt(w2 - gamma * gamma);
        c.e = std::exp(-gamma * c.tc);
    }
    c.tau = time_scale(k, eta, m_eff);
    return c;
}

Calibration calibrate_from_e_tc(double e, double tc, double m_eff) {
    // ln e = -gamma t_c and omega_d = pi / t_c.
    const double gamma = -std::log(e) / tc, wd = M_PI / tc;
    return calibrate_from_k_eta(m_eff * (wd * wd + gamma * gamma), 2 * m_eff * gamma, m_eff);
}

double time_scale(double k, double eta, double m_eff) {
    const double w2 = k / m_eff, gamma = eta / (2 * m_eff);
    if (2 * gamma * gamma <= w2) return M_PI / std::sqrt(w2 - gamma * gamma);
    return M_PI / gamma;
}

}  // namespace vt
