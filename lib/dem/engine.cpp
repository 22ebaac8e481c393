#include "dem/engine.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "clones.hpp"
#include "dem/laws.hpp"
#include "dem/pair_law.hpp"
#include "dem/records.hpp"
#include "errors.hpp"

namespace vt {

namespace detail {

// The one-species case: every parameter is a constant the compiler folds
// into the loop, no per-pair look-up (SPEC §3: only the physics the scene has).
struct OneSpecies {
    double r, d, inv_m, inv_i, limit;
    NormalLaw pair_law, wall_law;
    double radius(std::size_t) const { return r; }
    double inv_mass(std::size_t) const { return inv_m; }
    double inv_inertia(std::size_t) const { return inv_i; }
    NormalLaw pair(std::size_t, std::size_t) const { return pair_law; }
    NormalLaw wall(std::size_t) const { return wall_law; }
    double diameter(std::size_t) const { return d; }
    double pair_limit(std::size_t, std::size_t) const { return limit; }
    double reach(std::size_t, std::size_t) const { return d; }
    static constexpr bool per_pair = false;  // one reach and law for every pair
};

// Several species: per-disk arrays and a species-pair table.
struct ManySpecies {
    const double *r, *inv_m, *inv_i, *k, *eta, *kw, *etaw;
    const std::uint8_t* sp;
    std::size_t ns;
    double max_overlap;
    double radius(std::size_t i) const { return r[i]; }
    double inv_mass(std::size_t i) const { return inv_m[i]; }
    double inv_inertia(std::size_t i) const { return inv_i[i]; }
    NormalLaw pair(std::size_t i, std::size_t j) const {
        const std::size_t q = sp[i] * ns + sp[j];
        return {k[q], eta[q]};
    }
    NormalLaw wall(std::size_t i) const { return {kw[sp[i]], etaw[sp[i]]}; }
    double diameter(std::size_t i) const { return 2 * r[i]; }
    double pair_limit(std::size_t i, std::size_t j) const { return max_overlap * 2 * std::min(r[i], r[j]); }
    double reach(std::size_t i, std::size_t j) const { return r[i] + r[j]; }
    static constexpr bool per_pair = true;  // each pair's own reach and law
};

}  // namespace detail

using detail::ManySpecies;
using detail::OneSpecies;

namespace {

// Disks further than this above the bottom (no lid) have left the vessel.
constexpr double escape_height_diameters = 1000;
// The neighbour list's skins (neighbours.hpp): each disk's is a floor plus
// the distance it covers in a horizon of steps at its speed at the build,
// relative to the list's frame, capped; the floor covers disks at rest that
// are set moving. The cap sets the columns' width and how far the frame
// may part from the bottom between builds (find_near_walls). Measured in
// the paper's scene (docs/performance.md): a build every ~11 steps instead
// of ~6 with one skin of 0.25 d for all, the list as long (session 5);
// relative to the frame, a fifth shorter still (session 14).
constexpr double default_skin_floor_diameters = 0.05;
constexpr double default_skin_horizon_steps = 10;
constexpr double skin_cap_diameters = 0.5;

// The external force of each disk's cell (probe), from `table`: (fx, fy)
// of 0-based cell c at 2 (c + 1), and a zero force at 0 for a disk outside
// the grid, so that every disk adds one entry, without a branch. The cell is
// that of Grid::cell, floor(x / ell), with the quotient clamped to
// [-1, cells] first: that keeps inside and outside apart, and the
// truncation that gives floor cannot overflow. Adding the zero is exact: a
// force sum that starts at +0 is never -0. The cells are found in a sweep
// that GCC vectorises (`&`, not `&&`: no control flow), the forces added in
// a second one. Where ell is a power of two (the paper's scenes: ell = 1)
// the quotient is a multiplication by 1 / ell, which is then exact: the
// same bits, without a division per coordinate, which took a fifth of this
// function's time on Intel's cores (docs/performance.md, session 21).
// Compiled for AVX2 too.
VT_CLONES void add_cell_forces(
    std::size_t n, const double* __restrict x, const double* __restrict y, double y_bottom, const Grid& grid,
    const double* __restrict table, int* __restrict entry, double* __restrict fx, double* __restrict fy) {
    const double ell = grid.ell, h0 = grid.vessel_frame ? y_bottom : 0;
    const int nx = grid.nx, ny = grid.ny;
    const double top_x = nx, top_y = ny;
    auto cells = [&](auto over_ell) {
        for (std::size_t k = 0; k < n; ++k) {
            const double qx = std::clamp(over_ell(x[k]), -1.0, top_x);
            const double qy = std::clamp(over_ell(y[k] - h0), -1.0, top_y);
            const int tx = static_cast<int>(qx), ty = static_cast<int>(qy);
            const int i = tx - (qx < tx), j = ty - (qy < ty);  // floor
            const bool inside = (i >= 0) & (i < nx) & (j >= 0) & (j < ny);
            entry[k] = inside ? 1 + i + nx * j : 0;
        }
    };
    if (grid.inverse_exact())
        cells([inv = 1 / ell](double v) { return v * inv; });
    else
        cells([ell](double v) { return v / ell; });
    for (std::size_t k = 0; k < n; ++k) {
        fx[k] += table[2 * entry[k]];
        fy[k] += table[2 * entry[k] + 1];
    }
}

// Disk k's force and torque as accelerations, gravity last: written once for
// to_accelerations() and the integrator's sweep, which must give the same
// bits.
template <class S>
inline double acceleration_x(const S& view, std::size_t k, double fx) {
    return fx * view.inv_mass(k);
}
template <class S>
inline double acceleration_y(const S& view, std::size_t k, double fy, double g) {
    return fy * view.inv_mass(k) - g;
}
template <class S>
inline double angular_acceleration(const S& view, std::size_t k, double tq) {
    return tq * view.inv_inertia(k);
}

// Forces and torques to accelerations. Compiled for AVX2 too, like the
// integrator's sweeps below.
template <bool Friction, class S>
VT_CLONES void to_accelerations(std::size_t n, const S& sp, double g, double* __restrict fx, double* __restrict fy,
                                double* __restrict tq) {
    const S view = sp;
    for (std::size_t k = 0; k < n; ++k) {
        fx[k] = acceleration_x(view, k, fx[k]);
        fy[k] = acceleration_y(view, k, fy[k], g);
        if constexpr (Friction) tq[k] = angular_acceleration(view, k, tq[k]);
    }
}

// The integrator's sweeps over disks. Restrict parameters (which GCC
// honours, unlike restrict locals) let them vectorise without run-time alias
// checks, and each is compiled for AVX2 too, chosen at run time (clones.hpp; the
// results are those of the SSE2 build, bit for bit).
//
// Kick and drift both components, predict the end-of-step velocity v + a dt
// for the dashpots (second order, where the half-step velocity is first),
// and, in the same sweep, whether some disk moved far enough from (x0, y0),
// relative to the list's frame risen by frame_dy, to ask for a rebuild of
// the neighbour list (Neighbours::displaced).
// Kicks = 2 gives first the last step's closing half kick, which uses the
// same accelerations: one sweep where there were two, the same operations
// in the same order (Engine::run_impl). The arrays then hold that step's
// forces and torques, which the sweep turns into accelerations first, as
// to_accelerations() does (the same operations: one sweep fewer per step).
// It is their last use before the step's forces are added into the same
// arrays (compute_forces), so the sweep leaves them zero, in place of a fill
// of their own before the forces. With friction (Spin) the spins w
// likewise, by the angular accelerations, predicted into wp, in the same
// sweep.
template <int Kicks, bool Spin, class S>
VT_CLONES bool kick_drift_predict(std::size_t n, const S& sp, double g, double h, double dt, double* __restrict x,
                                  double* __restrict y, double* __restrict vx, double* __restrict vy,
                                  double* __restrict ax, double* __restrict ay, double* __restrict px,
                                  double* __restrict py, double* __restrict w, double* __restrict alpha,
                                  double* __restrict wp, const double* __restrict x0, const double* __restrict y0,
                                  const double* __restrict limit2, double frame_dy) {
    const S view = sp;
    std::uint64_t moved = 0;
    for (std::size_t k = 0; k < n; ++k) {
        const double a_x = Kicks == 2 ? acceleration_x(view, k, ax[k]) : ax[k];
        if constexpr (Kicks == 2) vx[k] += h * a_x;
        vx[k] += h * a_x;
        x[k] += dt * vx[k];
        px[k] = vx[k] + h * a_x;
        ax[k] = 0;
        const double a_y = Kicks == 2 ? acceleration_y(view, k, ay[k], g) : ay[k];
        if constexpr (Kicks == 2) vy[k] += h * a_y;
        vy[k] += h * a_y;
        y[k] += dt * vy[k];
        py[k] = vy[k] + h * a_y;
        ay[k] = 0;
        if constexpr (Spin) {
            const double a_w = Kicks == 2 ? angular_acceleration(view, k, alpha[k]) : alpha[k];
            if constexpr (Kicks == 2) w[k] += h * a_w;
            w[k] += h * a_w;
            wp[k] = w[k] + h * a_w;
            alpha[k] = 0;
        }
        moved |= Neighbours::displaced(x[k], x0[k], y[k], y0[k], frame_dy, limit2[k]);
    }
    return moved != 0;
}
// The mean of v[0 .. n-1] (0 for none), in eight partial sums that GCC
// keeps in one vector register, where one running sum would be a chain of
// dependent additions; compiled for AVX2 and AVX-512 too, as the sweeps.
VT_CLONES double mean_of(std::size_t n, const double* __restrict v) {
    double part[8] = {};
    std::size_t k = 0;
    for (; k + 8 <= n; k += 8)
        for (std::size_t l = 0; l < 8; ++l) part[l] += v[k + l];
    double sum = 0;
    for (; k < n; ++k) sum += v[k];
    for (const double p : part) sum += p;
    return n > 0 ? sum / static_cast<double>(n) : 0;
}
// Each disk's skin from its speed relative to the list's frame (rising at
// `frame`): floor + horizon |v - (0, frame)|. Cloned, as the sweeps: the
// baseline's square roots are two at a time.
VT_CLONES void speed_skins(std::size_t n, const double* __restrict vx, const double* __restrict vy, double frame,
                           double floor, double horizon, double* __restrict skin) {
    for (std::size_t k = 0; k < n; ++k)
        skin[k] = floor + horizon * std::sqrt(vx[k] * vx[k] + (vy[k] - frame) * (vy[k] - frame));
}
VT_CLONES void kick(std::size_t n, double h, double* __restrict v, const double* __restrict a) {
    for (std::size_t k = 0; k < n; ++k) v[k] += h * a[k];
}

// Whether some disk is non-finite or higher than `ceiling` above the
// bottom yb (Engine::check_state): v - v is 0 for a finite v, NaN
// otherwise, and the flags an integer OR (Neighbours::displaced), so that
// the sweep vectorises; compiled for AVX2 and AVX-512 too, as the
// integrator's sweeps.
VT_CLONES bool some_suspect(std::size_t n, const double* __restrict x, const double* __restrict y,
                            const double* __restrict vx, const double* __restrict vy, double yb, double ceiling) {
    std::uint64_t suspects = 0;
    for (std::size_t k = 0; k < n; ++k) {
        const double finite = (x[k] - x[k]) + (y[k] - y[k]) + (vx[k] - vx[k]) + (vy[k] - vy[k]);
        suspects |= std::uint64_t{!(finite == 0 && !(y[k] - yb > ceiling))};
    }
    return suspects != 0;
}

// What a disk's gaps to the walls are computed from (Engine::find_near_walls).
struct WallGaps {
    const double *x, *y, *r, *skin;
    double width, yb, lid, cap;
};
// The disks near the left, right, bottom and (Walls = 4) lid walls, into
// near[0 .. Walls-1], their counts returned; with friction the springs of
// disks far from a wall released. Every disk is written and kept by
// advancing the count, and a spring released by a select: whether a disk is
// near a wall is data-dependent, and a branch on it mispredicts. A function
// of restrict parameters, so that the counts stay in registers and nothing
// is reloaded after the springs' stores.
template <int Walls, bool Friction>
std::array<std::size_t, 4> near_walls(std::size_t n, const WallGaps& g, std::uint32_t* const* near,
                                      double* const* xis) {
    const double* __restrict x = g.x;
    const double* __restrict y = g.y;
    const double* __restrict r = g.r;
    const double* __restrict skin = g.skin;
    std::uint32_t* __restrict out[4] = {near[0], near[1], near[2], near[3]};
    double* __restrict xi[4] = {xis[0], xis[1], xis[2], xis[3]};
    const double width = g.width, yb = g.yb, lid = g.lid, cap = g.cap;
    std::size_t c0 = 0, c1 = 0, c2 = 0, c3 = 0;
    for (std::size_t k = 0; k < n; ++k) {
        const double side = skin[k], moving = skin[k] + cap;
        const bool near_wall[4] = {!(x[k] - r[k] >= side), !(width - x[k] - r[k] >= side),
                                   !(y[k] - r[k] - yb >= moving), Walls == 4 && !(yb + lid - y[k] - r[k] >= moving)};
        const auto k32 = static_cast<std::uint32_t>(k);
        out[0][c0] = k32, c0 += near_wall[0];
        out[1][c1] = k32, c1 += near_wall[1];
        out[2][c2] = k32, c2 += near_wall[2];
        if constexpr (Walls == 4) out[3][c3] = k32, c3 += near_wall[3];
        if constexpr (Friction)
            for (int w = 0; w < Walls; ++w) xi[w][k] = select(near_wall[w], xi[w][k], 0.0);
    }
    return {c0, c1, c2, c3};
}

// A frame's x y [vx vy] of every disk as f32 (Engine::frame): one loop per
// layout, each with a constant stride, which GCC vectorises; compiled for
// AVX2 and AVX-512 too, as the integrator's sweeps.
template <int Fields>
VT_CLONES void frame_fields(std::size_t n, const double* __restrict x, const double* __restrict y,
                            const double* __restrict vx, const double* __restrict vy, float* __restrict out) {
    for (std::size_t k = 0; k < n; ++k) {
        out[Fields * k] = static_cast<float>(x[k]);
        out[Fields * k + 1] = static_cast<float>(y[k]);
        if constexpr (Fields == 4) {
            out[4 * k + 2] = static_cast<float>(vx[k]);
            out[4 * k + 3] = static_cast<float>(vy[k]);
        }
    }
}

std::string describe(double v) {
    std::ostringstream s;
    s.precision(6);
    s << v;
    return s.str();
}

}  // namespace

Engine::Engine(const Scene& scene, std::vector<ForceCell> forced)
    : scene_(scene),
      n_(static_cast<std::size_t>(scene.particles())),
      forced_(std::move(forced)),
      batch_(scene.friction() || ContactRecords::available() ? new PairBatch() : nullptr),
      use_records_(ContactRecords::available()) {
    for (auto* v : {&s_.x, &s_.y, &s_.vx, &s_.vy, &s_.ax, &s_.ay, &vpx_, &vpy_}) v->assign(n_, 0);
    if (scene_.friction())
        for (auto* v : {&s_.w, &s_.alpha, &s_.xi_left, &s_.xi_right, &s_.xi_bottom, &s_.xi_lid, &wp_})
            v->assign(n_, 0);
    const std::size_t ns = scene_.species.size();
    if (ns > 255) throw InputError(scene_.source + ": at most 255 species");
    for (std::size_t a = 0; a < ns; ++a) {
        const Species& sp = scene_.species[a];
        for (long long c = 0; c < sp.count; ++c) {
            radius_.push_back(sp.radius());
            inv_mass_.push_back(1 / sp.mass);
            inv_inertia_.push_back(1 / (0.5 * sp.mass * sp.radius() * sp.radius()));  // disk: I = m r^2 / 2
            species_.push_back(static_cast<std::uint8_t>(a));
        }
        max_radius_ = std::max(max_radius_, sp.radius());
        for (std::size_t b = 0; b < ns; ++b) {
            ContactLaw law = scene_.pair_law(a, b);
            k_.push_back(law.k);
            eta_.push_back(law.eta);
        }
        ContactLaw wall = scene_.wall_law(a);
        kw_.push_back(wall.k);
        etaw_.push_back(wall.eta);
    }
    // External forces per cell (probe): f = (f/mg) m g along (ex, ey).
    const Grid& grid = scene_.grid;
    if (!forced_.empty()) {
        cell_force_.assign(2 * (static_cast<std::size_t>(grid.cells()) + 1), 0);
        cell_entry_.assign(n_, 0);
    }
    for (const ForceCell& fc : forced_) {
        if (!grid.inside(fc.i, fc.j))
            throw InputError("forced cell (" + std::to_string(fc.i) + "," + std::to_string(fc.j) +
                             ") is outside the " + std::to_string(grid.nx) + "x" + std::to_string(grid.ny) + " grid");
        const double f = fc.f_over_mg * scene_.reference_mass() * scene_.g;
        cell_force_[2 * (grid.index(fc.i, fc.j) + 1)] += f * fc.ex;
        cell_force_[2 * (grid.index(fc.i, fc.j) + 1) + 1] += f * fc.ey;
    }
    skin_floor_ = default_skin_floor_diameters * 2 * max_radius_;
    skin_horizon_ = default_skin_horizon_steps * scene_.dt;
    skin_cap_ = skin_cap_diameters * 2 * max_radius_;
    skins_.assign(n_, 0);
    initialise(scene_.seed);
}

bool Engine::use_contact_records(bool on) {
    use_records_ = on && ContactRecords::available();
    return use_records_;
}

bool Engine::use_all_pairs(bool on) {
    all_pairs_ = on;
    return nb_.use_all_pairs(on);
}

Engine::~Engine() = default;
Engine::Engine(Engine&&) noexcept = default;
Engine& Engine::operator=(Engine&&) noexcept = default;

void Engine::initialise(std::uint64_t seed) {
    Rng rng(seed);
    half_kick_owed_ = false;  // every velocity is set anew
    const double d = 2 * max_radius_, spacing = 1.1 * d;
    const std::size_t per_row = std::max<std::size_t>(1, static_cast<std::size_t>(std::floor(scene_.width / spacing)));
    if (scene_.width < d) throw InputError(scene_.source + ": the vessel is narrower than a disk");
    // Lattice sites in random order, so that species are not layered.
    std::vector<std::size_t> site(n_);
    for (std::size_t k = 0; k < n_; ++k) site[k] = k;
    for (std::size_t k = n_; k > 1; --k) std::swap(site[k - 1], site[rng.below(k)]);
    s_.t = 0;
    s_.step = 0;
    const double pitch = scene_.width / static_cast<double>(per_row);
    for (std::size_t k = 0; k < n_; ++k) {
        const std::size_t row = site[k] / per_row, col = site[k] % per_row;
        const double x = (static_cast<double>(col) + 0.5) * pitch;
        const double y = bottom() + max_radius_ + 0.05 * d + static_cast<double>(row) * spacing;
        // At rest in the vessel frame (plus a little noise): starting at rest
        // in the lab while the bottom moves at A omega would slam the whole
        // bed into it.
        place(k, x, y, rng.uniform() - 0.5, bottom_velocity() + rng.uniform() - 0.5);
    }
    if (!std::isnan(scene_.lid) && n_ > 0 && s_.y.back() + max_radius_ > bottom() + scene_.lid)
        throw InputError(scene_.source + ": the disks do not fit under the lid (vessel.lid = " +
                         describe(scene_.lid) + ")");
    // The top row of the lattice must start inside the vessel, or check_state
    // would call a disk that has not moved yet "left the vessel".
    const double rows = std::ceil(static_cast<double>(n_) / static_cast<double>(per_row));
    if (std::isnan(scene_.lid) && rows * spacing > escape_height_diameters * d)
        throw InputError(scene_.source + ": " + std::to_string(n_) + " disks in " + describe(rows) +
                         " rows of the initial lattice reach beyond " + describe(escape_height_diameters) +
                         " diameters above the bottom, where a disk counts as having left the vessel "
                         "(widen vessel.width or use fewer particles)");
    prepare();
}

void Engine::place(std::size_t k, double x, double y, double vx, double vy, double w) {
    settle();  // the other disks' velocities at the whole step
    s_.x[k] = x;
    s_.y[k] = y;
    s_.vx[k] = vx;
    s_.vy[k] = vy;
    if (scene_.friction()) s_.w[k] = w;
}

// The bottom's position and velocity at the current time, computed once per
// time: the step's forces, the frame written after it and the checks of a
// build all ask (one sincos per step instead of two or three calls).
void Engine::move_bottom() const {
    if (bottom_t_ == s_.t) return;
    const double phase = scene_.omega * s_.t;
    bottom_y_ = scene_.amplitude * std::sin(phase);
    bottom_v_ = scene_.amplitude * scene_.omega * std::cos(phase);
    bottom_t_ = s_.t;
}
double Engine::bottom() const {
    move_bottom();
    return bottom_y_;
}
double Engine::bottom_velocity() const {
    move_bottom();
    return bottom_v_;
}

void Engine::prepare() {
    settle();  // by the accelerations about to be replaced
    if (scene_.friction()) {
        std::fill(s_.xi_left.begin(), s_.xi_left.end(), 0);
        std::fill(s_.xi_right.begin(), s_.xi_right.end(), 0);
        std::fill(s_.xi_bottom.begin(), s_.xi_bottom.end(), 0);
        std::fill(s_.xi_lid.begin(), s_.xi_lid.end(), 0);
    }
    std::copy(s_.vx.begin(), s_.vx.end(), vpx_.begin());
    std::copy(s_.vy.begin(), s_.vy.end(), vpy_.begin());
    if (scene_.friction()) std::copy(s_.w.begin(), s_.w.end(), wp_.begin());
    check_state();
    start_lists();
    xi_dt_ = 0;  // the initial forces do not advance the springs
    // compute_forces() adds into the accelerations' arrays, which in the
    // step loop the integrator's sweep has zeroed.
    std::fill(s_.ax.begin(), s_.ax.end(), 0);
    std::fill(s_.ay.begin(), s_.ay.end(), 0);
    if (scene_.friction()) std::fill(s_.alpha.begin(), s_.alpha.end(), 0);
    dispatch_forces();
}

void Engine::start_lists() {
    nb_.configure(n_, 2 * max_radius_, skin_cap_, scene_.width, scene_.friction());
    nb_.use_all_pairs(all_pairs_);
    const std::size_t bad = build_lists();
    if (bad != Neighbours::all_finite) fail(bad, "non-finite position");
    find_near_walls();
    stats_.rebuilds = nb_.builds();
}

double Engine::list_skins(double* __restrict skin) const {
    // The frame rises at the disks' mean vertical velocity, and each disk's
    // skin is from its speed relative to it (the half-step velocities, in
    // the step loop): floor + horizon |v - (0, frame)|, which Neighbours
    // caps at skin_cap_ (a NaN speed gives a NaN skin, which it makes 0,
    // and a NaN frame a rebuild at every step, whose check_state() fails).
    const double frame = mean_of(n_, s_.vy.data());
    speed_skins(n_, s_.vx.data(), s_.vy.data(), frame, skin_floor_, skin_horizon_, skin);
    return frame;
}

std::size_t Engine::build_lists() {
    frame_vy_ = list_skins(skins_.data());
    frame_bottom_ = bottom();
    return nb_.build(s_.x.data(), s_.y.data(), skins_.data());
}

void Engine::set_skin(double floor_diameters, double horizon_steps) {
    if (!(floor_diameters > 0 && floor_diameters < 100))
        throw InputError("neighbour-list skin floor must be in (0, 100) diameters");
    if (!(horizon_steps >= 0 && horizon_steps < 1e6))
        throw InputError("neighbour-list skin horizon must be in [0, 1e6) steps");
    skin_floor_ = floor_diameters * 2 * max_radius_;
    skin_horizon_ = horizon_steps * scene_.dt;
    skin_cap_ = std::max(skin_cap_diameters * 2 * max_radius_, skin_floor_);
    start_lists();
}

void Engine::find_near_walls() {
    // A disk moves at most its skin between builds relative to the list's
    // frame (the list's criterion), which does not move sideways, so its gap
    // to a side wall changes by at most its skin. Its gap to the bottom and
    // lid changes by at most its skin plus how far the frame has parted from
    // the bottom, which the step loop keeps below the cap (run_impl).
    steps_since_build_ = 0;
    const double yb = bottom(), lid = scene_.lid, cap = skin_cap_;
    const double* skin = nb_.skin();
    std::uint32_t* near[4];
    for (int w = 0; w < 4; ++w) {
        near_wall_[w].resize(n_);
        near[w] = near_wall_[w].data();
    }
    double* xis[4] = {s_.xi_left.data(), s_.xi_right.data(), s_.xi_bottom.data(), s_.xi_lid.data()};
    const WallGaps g{s_.x.data(), s_.y.data(), radius_.data(), skin, scene_.width, yb, lid, cap};
    // Without a lid its list stays empty and its gaps are not computed.
    std::array<std::size_t, 4> count{};
    const bool friction = scene_.friction();
    if (std::isnan(lid)) count = friction ? near_walls<3, true>(n_, g, near, xis) : near_walls<3, false>(n_, g, near, xis);
    else count = friction ? near_walls<4, true>(n_, g, near, xis) : near_walls<4, false>(n_, g, near, xis);
    for (int w = 0; w < 4; ++w) near_wall_[w].resize(count[w]);
}

void Engine::fail(std::size_t k, const std::string& what) const {
    std::ostringstream m;
    m << "step " << s_.step << " (t = " << describe(s_.t) << "): particle " << k + 1 << " (species "
      << scene_.species[species_[k]].name << ", x = " << describe(s_.x[k]) << ", y - y_bottom = "
      << describe(s_.y[k] - bottom()) << "): " << what;
    throw RuntimeFailure(m.str());
}

void Engine::report_overlap(std::size_t i, std::size_t j, double delta) const {
    const double d = 2 * std::min(radius_[i], j < n_ ? radius_[j] : radius_[i]);
    std::ostringstream m;
    m << "overlap of " << describe(delta / d) << " diameters";
    if (j < n_) m << " with particle " << j + 1;
    else m << " with the " << (j == n_ ? "left wall" : j == n_ + 1 ? "right wall" : j == n_ + 2 ? "bottom" : "lid");
    m << ", at or beyond run." << (j < n_ ? "max_overlap = " : "max_wall_overlap = ")
      << describe(j < n_ ? scene_.max_overlap : scene_.max_wall_overlap)
      << " (the contact is too soft for this impact, or the step too large)";
    fail(i, m.str());
}

void Engine::check_state() const {
    const double yb = bottom();
    const double escape = escape_height_diameters * 2 * max_radius_;
    // The common case, every disk finite and in the vessel, in one sweep that
    // GCC vectorises (v - v is 0 for a finite v, NaN otherwise; an OR of
    // flags, Neighbours::displaced); the disks are looked at one by one only
    // when some disk fails.
    const double ceiling = std::isnan(scene_.lid) ? escape : INFINITY;
    if (!some_suspect(n_, s_.x.data(), s_.y.data(), s_.vx.data(), s_.vy.data(), yb, ceiling)) return;
    for (std::size_t k = 0; k < n_; ++k) {
        const double h = s_.y[k] - yb;
        if (!std::isfinite(s_.x[k]) || !std::isfinite(s_.y[k]) || !std::isfinite(s_.vx[k]) || !std::isfinite(s_.vy[k]))
            fail(k, "non-finite position or velocity (NaN): the integration blew up");
        // Walls, bottom and lid are one-sided: how deep a disk went is the
        // overlap check's business (run.max_wall_overlap). Open above, a
        // disk flying this high has left.
        if (std::isnan(scene_.lid) && h > escape)
            fail(k, "left the vessel: more than " + describe(escape) +
                        " above the bottom (shaking too violent for an open vessel?)");
    }
}

OneSpecies Engine::one_view() const {
    const Species& sp = scene_.species.front();
    const double r = sp.radius();
    return {r, 2 * r, 1 / sp.mass, inv_inertia_.empty() ? 0 : inv_inertia_.front(), scene_.max_overlap * 2 * r,
            NormalLaw{k_[0], eta_[0]}, NormalLaw{kw_[0], etaw_[0]}};
}

ManySpecies Engine::species_view() const {
    return {radius_.data(), inv_mass_.data(), inv_inertia_.data(), k_.data(), eta_.data(), kw_.data(),
            etaw_.data(), species_.data(), scene_.species.size(), scene_.max_overlap};
}

// Calls f(species_view, friction, forcing) with the variant of this scene as
// types, so that each variant is its own instantiation of the step loop.
template <class F>
void Engine::with_variant(F&& f) {
    auto physics = [&](auto species) {
        const bool forcing = !forced_.empty();
        if (scene_.friction()) {
            if (forcing) f(species, std::true_type{}, std::true_type{});
            else f(species, std::true_type{}, std::false_type{});
        } else {
            if (forcing) f(species, std::false_type{}, std::true_type{});
            else f(species, std::false_type{}, std::false_type{});
        }
    };
    if (scene_.multi_species) physics(species_view());
    else physics(one_view());
}

void Engine::dispatch_forces() {
    with_variant([this](auto species, auto friction, auto forcing) {
        compute_forces<decltype(species), decltype(friction)::value, decltype(forcing)::value>(species, true);
    });
}

void Engine::run(std::int64_t steps, Velocities leave) {
    with_variant([this, steps](auto species, auto friction, auto forcing) {
        run_impl<decltype(species), decltype(friction)::value, decltype(forcing)::value>(species, steps);
    });
    if (leave == Velocities::whole) settle();
}

void Engine::settle() {
    if (!half_kick_owed_) return;
    // The last step's forces and torques, left for the next step's sweep,
    // to accelerations (run_impl).
    with_variant([this](auto species, auto friction, auto) {
        to_accelerations<decltype(friction)::value>(n_, species, scene_.g, s_.ax.data(), s_.ay.data(),
                                                    s_.alpha.data());
    });
    const double h = scene_.dt / 2;
    kick(n_, h, s_.vx.data(), s_.ax.data());
    kick(n_, h, s_.vy.data(), s_.ay.data());
    if (scene_.friction()) kick(n_, h, s_.w.data(), s_.alpha.data());
    half_kick_owed_ = false;
}

void Engine::require_whole(const char* what) const {
    if (half_kick_owed_)
        throw std::logic_error(std::string("Engine::") + what + ": the velocities are owed a half kick (settle() first)");
}

template <class S, bool Friction, bool Forcing>
void Engine::run_impl(const S& sp, std::int64_t steps) {
    const std::size_t n = n_;
    const double dt = scene_.dt, h = dt / 2, g = scene_.g;
    double *x = s_.x.data(), *y = s_.y.data(), *vx = s_.vx.data(), *vy = s_.vy.data();
    double *ax = s_.ax.data(), *ay = s_.ay.data(), *px = vpx_.data(), *py = vpy_.data();
    double *w = s_.w.data(), *alpha = s_.alpha.data(), *wp = wp_.data();  // empty without friction
    xi_dt_ = dt;
    // Each step closes with a half kick by the new accelerations; it is
    // merged into the next step's opening kick (kick_drift_predict<2>),
    // which also turns the step's forces, left in the accelerations'
    // arrays, into accelerations. The last step's is owed (run() pays it,
    // or the next run()'s first step).
    // One owed from before is paid by the first step: a run that fails
    // midway owes nothing, its state that of the failed step, as before
    // kicks were owed.
    const bool owed = half_kick_owed_;
    half_kick_owed_ = false;
    for (std::int64_t step = 0; step < steps; ++step) {
        const bool first = step == 0 && !owed;
        // The list's frame rises at frame_vy_ from the last build: its rise
        // after this step's drift.
        const double frame_dy = frame_vy_ * (static_cast<double>(steps_since_build_ + 1) * dt);
        const bool moved =
            first ? kick_drift_predict<1, Friction>(n, sp, g, h, dt, x, y, vx, vy, ax, ay, px, py, w, alpha, wp,
                                                    nb_.x0(), nb_.y0(), nb_.trigger2(), frame_dy)
                  : kick_drift_predict<2, Friction>(n, sp, g, h, dt, x, y, vx, vy, ax, ay, px, py, w, alpha, wp,
                                                    nb_.x0(), nb_.y0(), nb_.trigger2(), frame_dy);
        ++s_.step;
        s_.t = static_cast<double>(s_.step) * dt;
        ++steps_since_build_;
        // Rebuilt too before the frame has parted from the bottom (and lid)
        // by the cap, the wall candidates' margin (find_near_walls); a NaN
        // rebuilds.
        if (moved || !(std::fabs(frame_dy - (bottom() - frame_bottom_)) < skin_cap_)) {
            const std::size_t bad = build_lists();
            if (bad != Neighbours::all_finite) fail(bad, "non-finite position (NaN): the integration blew up");
            check_state();
            find_near_walls();
        }
        compute_forces<S, Friction, Forcing>(sp, false);
    }
    half_kick_owed_ = steps > 0 || owed;
    stats_.rebuilds = nb_.builds();
}

// Disk-disk contacts. First the listed pairs that touch, compacted without
// a branch (which pairs touch is data-dependent, a third of the list at the
// paper's density, and a branch on it mispredicts). Then, contact by contact
// and in list order, so that every disk's sum runs over its partners in the
// same order whatever the path: gather what the law needs, apply the law
// (pair_contact), add the forces to the disks.
//
// With friction the law runs over batches of the contacts, in vector
// registers (pair_contacts), between a gathering and an adding pass. That
// pays where the law is long and the CPU has AVX2 (docs/performance.md,
// session 4); the frictionless law is too short to pay for the extra passes
// (the same time, more instructions), so it runs inline, contact by contact.
// Where the CPU has AVX-512 the touch test and the gathering read a record
// per disk (dem/records.hpp, sessions 10 and 11): with one species they
// fill the batches together (frictionless in one pass, with friction the
// test and then the contacts' inputs), the law then batched without
// friction too; with several species the gathering only.
template <class S, bool Friction>
void Engine::pair_forces(const S& sp, double* __restrict fx, double* __restrict fy, double* __restrict tq,
                         double& worst, std::int64_t& contacts) {
    constexpr bool batched = Friction;
    const std::uint32_t* __restrict first = nb_.first();
    const std::uint32_t* __restrict second = nb_.second();
    double* __restrict xi = Friction ? nb_.xi() : nullptr;
    const std::size_t pairs = nb_.pairs();
    if (touching_.size() < pairs + 8) {  // 8 of room: records_.touch() stores blocks
        touching_.resize(pairs + 8);
        if constexpr (!batched) {
            contact_d2_.resize(pairs);
            contact_dist_.resize(pairs);
            contact_inv_.resize(pairs);
        }
    }
    std::uint32_t* __restrict touching = touching_.data();
    const double* __restrict x = s_.x.data();
    const double* __restrict y = s_.y.data();

    // Locals, which the compiler keeps in registers: through the reference
    // and the view it reloaded them at every pair and contact, since the
    // stores might alias them.
    const S view = sp;

    const double* __restrict vx = s_.vx.data();  // half-step velocities
    const double* __restrict vy = s_.vy.data();
    const double* __restrict px = vpx_.data();   // predicted velocities
    const double* __restrict py = vpy_.data();
    const double* __restrict w = Friction ? s_.w.data() : nullptr;
    const double* __restrict wp = Friction ? wp_.data() : nullptr;
    const CoulombLaw ratios{scene_.kt_over_k, scene_.etat_over_eta, scene_.mu};  // scaled per law
    const double xi_dt = xi_dt_;
    double largest = worst;
    // Contact p of the list, between disks i and j (with friction, p gives
    // its spring).
    auto add = [&](std::uint32_t p, std::uint32_t i, std::uint32_t j, const PairOut& o) {
        if (o.delta >= view.pair_limit(i, j)) report_overlap(i, j, o.delta);  // >=: coinciding centres have no normal
        if constexpr (Friction) {
            xi[p] = o.xi;
            tq[i] -= o.ft * view.radius(i);
            tq[j] -= o.ft * view.radius(j);
        }
        fx[j] += o.fx;
        fy[j] += o.fy;
        fx[i] -= o.fx;
        fy[i] -= o.fy;
        largest = o.delta > largest ? o.delta : largest;
    };

    // The batched law over contacts q0 .. q0 + c - 1, whose inputs and
    // disks are in the batch, and their forces added. The disks from the
    // batch, not through touching and the list: two loads fewer, which
    // waited on each other (docs/performance.md, session 11).
    PairIn common{};  // the reach and law of every pair, unless each has its own
    if constexpr (!S::per_pair) common.reach = view.reach(0, 0), common.law = view.pair(0, 0);
    auto law_and_add = [&](std::size_t q0, std::size_t c) {
        PairBatch& b = *batch_;
        pair_contacts<Friction, S::per_pair>(c, b, common, ratios, xi_dt);
        for (std::size_t q = 0; q < c; ++q) add(Friction ? touching[q0 + q] : 0, b.i[q], b.j[q], b.out<Friction>(q));
    };
    // Per-disk records where the CPU has AVX-512 (dem/records.hpp), for
    // what reads them: the touch test and gathering below, or with friction
    // the gathering.
    const bool by_records = use_records_ && (Friction || !S::per_pair);
    if (by_records) records_.build(n_, {x, y, px, py, wp, vx, vy, w, radius_.data()}, Friction);

    // One reach for every pair: the touch test and the gathering through
    // the records (ContactRecords::touch), then the law over each batch,
    // with and without friction.
    if constexpr (!S::per_pair) {
        if (by_records) {
            std::size_t q0 = 0;
            for (std::size_t k = 0; k < pairs;) {
                const std::size_t c =
                    records_.touch(k, pairs, first, second, common.reach, Friction, xi, touching + q0, *batch_);
                law_and_add(q0, c);
                q0 += c;
            }
            worst = largest;
            contacts = static_cast<std::int64_t>(q0);
            return;
        }
    }

    // `!(d2 >= reach^2)` so that a NaN distance counts as touching and
    // reaches the checks, as a NaN position must.
    double* __restrict d2s = batched ? nullptr : contact_d2_.data();
    std::size_t m = 0;
    for (std::size_t p = 0; p < pairs; ++p) {
        const std::uint32_t i = first[p], j = second[p];
        const double dx = x[j] - x[i], dy = y[j] - y[i], d2 = dx * dx + dy * dy;
        const double reach = view.reach(i, j);
        const bool touches = !(d2 >= reach * reach);
        touching[m] = static_cast<std::uint32_t>(p);
        if constexpr (!batched) d2s[m] = d2;
        m += touches;
        if constexpr (Friction) xi[p] = select(touches, xi[p], 0.0);  // a contact that ended releases its spring
    }

    auto gather = [&](std::size_t q) {
        const std::uint32_t p = touching[q], i = first[p], j = second[p];
        PairIn c{};
        c.dx = x[j] - x[i];
        c.dy = y[j] - y[i];
        c.dvxp = px[j] - px[i];
        c.dvyp = py[j] - py[i];
        if constexpr (Friction) {
            const double ri = view.radius(i), rj = view.radius(j);
            c.spinp = wp[i] * ri + wp[j] * rj;
            c.dvxh = vx[j] - vx[i];
            c.dvyh = vy[j] - vy[i];
            c.spinh = w[i] * ri + w[j] * rj;
            c.xi = xi[p];
        }
        c.reach = view.reach(i, j);
        c.law = view.pair(i, j);
        return c;
    };
    if constexpr (batched) {
        // Through the records, else one quantity at a time: the same bits.
        PairBatch& b = *batch_;
        for (std::size_t q0 = 0; q0 < m; q0 += PairBatch::capacity) {
            const std::size_t c = std::min(PairBatch::capacity, m - q0);
            if (by_records) {
                records_.gather(c, touching + q0, first, second, xi, b);
                if constexpr (S::per_pair)
                    for (std::size_t q = 0; q < c; ++q) {
                        const std::uint32_t i = b.i[q], j = b.j[q];
                        const NormalLaw law = view.pair(i, j);
                        b.reach[q] = view.reach(i, j), b.k[q] = law.k, b.eta[q] = law.eta;
                    }
            } else {
                for (std::size_t q = 0; q < c; ++q) {
                    const std::uint32_t p = touching[q0 + q];
                    b.i[q] = first[p], b.j[q] = second[p];
                    b.put<Friction, S::per_pair>(q, gather(q0 + q));
                }
            }
            law_and_add(q0, c);
        }
    } else {
        // The square roots and divisions of all contacts first, 4 per
        // instruction with AVX2, from the squared separations the touch
        // test computed: 3 % more instructions, 1.6 % less time
        // (docs/performance.md, session 5).
        separations(m, d2s, contact_dist_.data(), contact_inv_.data());
        const double* __restrict dist = contact_dist_.data();
        const double* __restrict inv = contact_inv_.data();
        for (std::size_t q = 0; q < m; ++q) {
            const std::uint32_t p = touching[q];
            add(p, first[p], second[p], pair_contact<Friction>(gather(q), Separation{dist[q], inv[q]}, ratios, xi_dt));
        }
    }
    worst = largest;
    contacts = static_cast<std::int64_t>(m);
}

template <class S, bool Friction, bool Forcing>
void Engine::compute_forces(const S& sp, bool accelerations) {
    const std::size_t n = n_;
    const double* __restrict x = s_.x.data();
    const double* __restrict y = s_.y.data();
    const double* __restrict vx = s_.vx.data();  // half-step velocities
    const double* __restrict vy = s_.vy.data();
    const double* __restrict px = vpx_.data();   // predicted velocities
    const double* __restrict py = vpy_.data();
    double* __restrict fx = s_.ax.data();
    double* __restrict fy = s_.ay.data();
    double* __restrict tq = Friction ? s_.alpha.data() : nullptr;
    const double* __restrict w = Friction ? s_.w.data() : nullptr;
    const double* __restrict wp = Friction ? wp_.data() : nullptr;
    const double xi_dt = xi_dt_;
    const CoulombLaw coulomb_pair{scene_.kt_over_k, scene_.etat_over_eta, scene_.mu};  // ratios; scaled per law
    double worst = stats_.max_overlap;

    // fx, fy and tq are zero: the integrator's sweep (or prepare()) left them so.
    std::int64_t pair_contacts = 0;
    pair_forces<S, Friction>(sp, fx, fy, tq, worst, pair_contacts);

    // Disk-wall contacts, over the disks near each wall at the last list
    // build: the disk is "i", the wall "j" with its own velocity. One-sided
    // walls: the overlap grows without bound past the wall, so a deep impact
    // is pushed back however far it went. `id` names the wall in an overlap
    // message (n + 0..3: left, right, bottom, lid).
    const double yb = bottom(), vb = bottom_velocity();
    const double side_v = scene_.side_walls_move ? vb : 0;
    const double width = scene_.width, lid = scene_.lid, wall_limit = scene_.max_wall_overlap;
    const S view = sp;  // a local, as in pair_forces
    std::int64_t wall_contacts = 0;
    auto wall = [&](std::uint32_t k, double delta, double nx, double ny, double wvy, double* __restrict xis,
                    std::size_t id) {
        if (!(delta > 0)) {
            if constexpr (Friction) xis[k] = 0;  // not touching: the spring is released
            return;
        }
        if (delta >= wall_limit * view.diameter(k)) report_overlap(k, id, delta);
        ++wall_contacts;
        const double r = view.radius(k);
        const NormalLaw law = view.wall(k);
        double cfx, cfy, ft;
        if constexpr (Friction) {
            const CoulombLaw cl{coulomb_pair.kt * law.k, coulomb_pair.etat * law.eta, coulomb_pair.mu};
            contact<true>(delta, nx, ny, -px[k], wvy - py[k], wp[k] * r, -vx[k], wvy - vy[k], w[k] * r, law, cl,
                          xi_dt, &xis[k], cfx, cfy, ft);
            tq[k] -= ft * r;
        } else {
            contact<false>(delta, nx, ny, -px[k], wvy - py[k], 0, 0, 0, 0, law, coulomb_pair, 0, nullptr, cfx, cfy,
                           ft);
        }
        fx[k] -= cfx;
        fy[k] -= cfy;
        worst = delta > worst ? delta : worst;
    };
    for (std::uint32_t k : near_wall_[0]) wall(k, view.radius(k) - x[k], -1, 0, side_v, s_.xi_left.data(), n);
    for (std::uint32_t k : near_wall_[1])
        wall(k, x[k] + view.radius(k) - width, 1, 0, side_v, s_.xi_right.data(), n + 1);
    for (std::uint32_t k : near_wall_[2])
        wall(k, view.radius(k) - (y[k] - yb), 0, -1, vb, s_.xi_bottom.data(), n + 2);
    for (std::uint32_t k : near_wall_[3])
        wall(k, y[k] + view.radius(k) - (yb + lid), 0, 1, vb, s_.xi_lid.data(), n + 3);

    if constexpr (Forcing) add_cell_forces(n, x, y, yb, scene_.grid, cell_force_.data(), cell_entry_.data(), fx, fy);
    if (accelerations) to_accelerations<Friction>(n, sp, scene_.g, fx, fy, tq);
    // All at once, after the last check that may throw: the counts of a
    // failed evaluation are left out together.
    stats_.max_overlap = worst;
    ++stats_.evaluations;
    stats_.pair_contacts += pair_contacts;
    stats_.wall_contacts += wall_contacts;
}

void Engine::frame(float* out, bool velocities) const {
    if (velocities) {
        require_whole("frame() with velocities");
        frame_fields<4>(n_, s_.x.data(), s_.y.data(), s_.vx.data(), s_.vy.data(), out);
    } else {
        frame_fields<2>(n_, s_.x.data(), s_.y.data(), nullptr, nullptr, out);
    }
}

double Engine::energy() const {
    require_whole("energy()");
    double e = 0;
    for (std::size_t k = 0; k < n_; ++k) {
        const double m = 1 / inv_mass_[k];
        e += 0.5 * m * (s_.vx[k] * s_.vx[k] + s_.vy[k] * s_.vy[k]) + m * scene_.g * s_.y[k];
        if (scene_.friction()) e += 0.5 * s_.w[k] * s_.w[k] / inv_inertia_[k];
    }
    const double kt = scene_.kt_over_k;
    for (std::size_t p = 0; p < nb_.pairs(); ++p) {
        const std::uint32_t i = nb_.first()[p], j = nb_.second()[p];
        const double reach = radius_[i] + radius_[j];
        const double dist = std::hypot(s_.x[j] - s_.x[i], s_.y[j] - s_.y[i]);
        const double kij = k_[species_[i] * scene_.species.size() + species_[j]];
        if (dist < reach) e += 0.5 * kij * (reach - dist) * (reach - dist);
        if (scene_.friction()) e += 0.5 * kt * kij * nb_.xi()[p] * nb_.xi()[p];
    }
    const double yb = bottom();
    for (std::size_t k = 0; k < n_; ++k) {
        const double r = radius_[k], kw = kw_[species_[k]];
        const double deltas[4] = {r - s_.x[k], s_.x[k] + r - scene_.width, r - (s_.y[k] - yb),
                                  std::isnan(scene_.lid) ? -1 : s_.y[k] + r - (yb + scene_.lid)};
        for (double d : deltas)
            if (d > 0) e += 0.5 * kw * d * d;
        if (scene_.friction())
            for (double xi : {s_.xi_left[k], s_.xi_right[k], s_.xi_bottom[k], s_.xi_lid[k]})
                e += 0.5 * kt * kw * xi * xi;
    }
    return e;
}

}  // namespace vt
