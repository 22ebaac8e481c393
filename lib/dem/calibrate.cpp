#include "dem/calibrate.hpp"

#include <cmath>
#include <limits>

#include "dem/engine.hpp"

namespace vt {

namespace {

// The two-body scene of a contact type: no gravity, no drive, no friction
// (head-on: no tangential motion), a vessel wide enough to keep the other
// walls away, the scene's own time step.
Scene collision_scene(const Scene& scene, std::size_t a, long b) {
    Scene s = scene;
    s.g = 0;
    s.amplitude = 0;
    s.mu = 0;
    s.lid = std::numeric_limits<double>::quiet_NaN();
    double dmax = 0;
    for (auto& sp : s.species) {
        dmax = std::max(dmax, sp.diameter);
        sp.count = 0;
    }
    s.width = 20 * dmax;
    s.species[a].count += 1;
    if (b >= 0) s.species[static_cast<std::size_t>(b)].count += 1;
    s.max_overlap = 1;
    return s;
}

}  // namespace

std::pair<double, double> head_on_collision(const Scene& scene, std::size_t a, long b, double phase) {
    const Scene s = collision_scene(scene, a, b);
    Engine engine(s);
    const double dt = s.dt, v0 = 1;  // linear law: e and t_c do not depend on the speed
    const double y = s.width / 2;
    // Disks are ordered by species: with a <= b the first disk is of species a.
    const std::size_t lo = b >= 0 ? std::min<std::size_t>(a, static_cast<std::size_t>(b)) : a;
    const std::size_t hi = b >= 0 ? std::max<std::size_t>(a, static_cast<std::size_t>(b)) : a;
    const double ri = s.species[lo].radius(), rj = s.species[hi].radius();
    const double gap = v0 * dt * phase;  // the contact begins `phase` into the first step
    if (b >= 0) {
        const double xc = s.width / 2;
        engine.place(0, xc - ri - gap / 2, y, v0 / 2, 0);
        engine.place(1, xc + rj + gap / 2, y, -v0 / 2, 0);
    } else {
        engine.place(0, ri + gap, y, -v0, 0);
    }
    engine.prepare();
    const auto& st = engine.state();
    auto overlap = [&] { return b >= 0 ? ri + rj - (st.x[1] - st.x[0]) : ri - st.x[0]; };
    auto approach = [&] { return b >= 0 ? st.vx[1] - st.vx[0] : st.vx[0]; };
    const double v_before = approach();
    // A rebound takes one time scale; an overdamped contact has relaxed to
    // rest (e = 0) long before a hundred of them.
    const double m_eff = b >= 0 ? s.species[lo].mass * s.species[hi].mass / (s.species[lo].mass + s.species[hi].mass)
                                : s.species[a].mass;
    const ContactLaw law = b >= 0 ? s.pair_law(lo, hi) : s.wall_law(a);
    const std::int64_t max_steps = static_cast<std::int64_t>(100 * time_scale(law.k, law.eta, m_eff) / dt) + 1000;
    double t_in = std::numeric_limits<double>::quiet_NaN(), t_out = t_in;
    double prev = overlap();
    for (std::int64_t step = 0; step < max_steps; ++step) {
        engine.run(1);
        const double now = overlap();
        const double t = st.t;
        if (prev <= 0 && now > 0) t_in = t - dt * now / (now - prev);
        if (prev > 0 && now <= 0) {
            t_out = t - dt * now / (now - prev);
            engine.run(1);  // free flight from here: the velocity is final
            break;
        }
        prev = now;
    }
    const double e = std::fabs(approach() / v_before);
    return {e, t_out - t_in};
}

std::vector<ContactCalibration> calibrate_scene(const Scene& scene, int phases) {
    std::vector<ContactCalibration> out;
    const std::size_t ns = scene.species.size();
    auto measure = [&](std::size_t a, long b) {
        ContactCalibration c;
        const Species& sa = scene.species[a];
        if (b >= 0) {
            const Species& sb = scene.species[static_cast<std::size_t>(b)];
            c.name = sa.name + "-" + sb.name;
            c.m_eff = sa.mass * sb.mass / (sa.mass + sb.mass);
            const ContactLaw law = scene.pair_law(a, static_cast<std::size_t>(b));
            c.analytic = calibrate_from_k_eta(law.k, law.eta, c.m_eff);
        } else {
            c.name = sa.name + "-wall";
            c.m_eff = sa.mass;
            const ContactLaw law = scene.wall_law(a);
            c.analytic = calibrate_from_k_eta(law.k, law.eta, c.m_eff);
        }
        double se = 0, stc = 0;
        for (int p = 0; p < phases; ++p) {
            const auto [e, tc] = head_on_collision(scene, a, b, (p + 0.5) / phases);
            se += e;
            stc += tc;
            c.e_worst = std::max(c.e_worst, std::fabs(e - c.analytic.e));
            c.tc_worst = std::max(c.tc_worst, std::fabs(tc - c.analytic.tc));
            if (std::isnan(tc)) c.rebound = false;
        }
        c.e_mean = se / phases;
        c.tc_mean = stc / phases;
        if (!c.rebound) c.tc_worst = std::numeric_limits<double>::quiet_NaN();
        out.push_back(c);
    };
    for (std::size_t a = 0; a < ns; ++a)
        for (std::size_t b = a; b < ns; ++b) measure(a, static_cast<long>(b));
    for (std::size_t a = 0; a < ns; ++a) measure(a, -1);
    return out;
}

}  // namespace vt
