// The DEM's state to a checkpoint and back (docs/formats/checkpoint.md).
//
// Saved: State (positions, velocities, accelerations; with friction spins,
// angular accelerations and the wall springs), the step count and t,
// RunStats, the disks near each wall, the steps since the last list
// build (find_near_walls) and the list's frame, and the neighbour list (its
// pairs in their order, their tangential springs, the reference positions
// of the last build, the sort order of the disks and the build count). Not
// saved, because the next step recomputes it before reading it: the
// predicted velocities and spins, the per-force spring increment and the
// build scratch. Not saved, because the constructor rebuilds it from the
// scene, which the caller has checked is the same: every per-disk and
// per-species constant and the forcing per cell. The random generator is
// used only by initialise(), never by the step loop, so it has no state to
// save.
#include <algorithm>
#include <cmath>

#include "checkpoint.hpp"
#include "dem/engine.hpp"
#include "dem/neighbours.hpp"
#include "errors.hpp"

namespace vt {

namespace {

// The State arrays by name, for save and restore alike.
template <class S, class F>
void for_each_array(S& s, bool friction, F&& f) {
    f("x", s.x);
    f("y", s.y);
    f("vx", s.vx);
    f("vy", s.vy);
    f("ax", s.ax);
    f("ay", s.ay);
    if (!friction) return;
    f("w", s.w);
    f("alpha", s.alpha);
    f("xi_left", s.xi_left);
    f("xi_right", s.xi_right);
    f("xi_bottom", s.xi_bottom);
    f("xi_lid", s.xi_lid);
}

// The disks near each wall (Engine::near_wall_), in its order.
constexpr const char* near_wall_names[4] = {"near_left", "near_right", "near_bottom", "near_lid"};

}  // namespace

void Engine::save(CheckpointWriter& w) const {
    require_whole("save()");  // the format holds whole-step velocities
    w.add_int("step", s_.step);
    w.add_double("t", s_.t);
    w.add_double("max_overlap", stats_.max_overlap);
    w.add_int("rebuilds", stats_.rebuilds);
    for_each_array(s_, scene_.friction(), [&](const char* name, const std::vector<double>& v) { w.array(name, v); });
    w.add_int("steps_since_build", steps_since_build_);
    w.add_double("frame_vy", frame_vy_);
    w.add_double("frame_bottom", frame_bottom_);
    for (int k = 0; k < 4; ++k) w.array(near_wall_names[k], near_wall_[k]);
    nb_.save(w);
}

void Engine::restore(const CheckpointReader& r) {
    for_each_array(s_, scene_.friction(), [&](const char* name, std::vector<double>& v) { r.array(name, v, n_); });
    s_.step = r.get_int("step");
    s_.t = r.get_double("t");
    if (s_.step < 0) throw InputError(r.path() + ": negative step count");
    stats_.max_overlap = r.get_double("max_overlap");
    stats_.rebuilds = r.get_int("rebuilds");
    steps_since_build_ = r.get_int("steps_since_build");
    frame_vy_ = r.get_double("frame_vy");
    frame_bottom_ = r.get_double("frame_bottom");
    if (!std::isfinite(frame_vy_) || !std::isfinite(frame_bottom_))
        throw InputError(r.path() + ": the neighbour list's frame (frame_vy, frame_bottom) is not finite");
    for (int k = 0; k < 4; ++k) {
        r.array(near_wall_names[k], near_wall_[k]);
        // Ascending disk indices, as find_near_walls() writes them.
        for (std::size_t q = 0; q < near_wall_[k].size(); ++q)
            if (near_wall_[k][q] >= n_ || (q > 0 && near_wall_[k][q] <= near_wall_[k][q - 1]))
                throw InputError(r.path() + ": " + near_wall_names[k] + " is not an ascending list of disks");
    }
    nb_.restore(r);
    half_kick_owed_ = false;
    check_state();
}

void Neighbours::save(CheckpointWriter& w) const {
    w.add_int("nb.builds", builds_);
    w.array("nb.first", first_);
    w.array("nb.second", second_);
    if (history_) w.array("nb.xi", xi_);
    w.array("nb.x0", x0_);
    w.array("nb.y0", y0_);
    w.array("nb.skin", skin_);
    w.array("nb.order", order_);
}

void Neighbours::restore(const CheckpointReader& r) {
    builds_ = r.get_int("nb.builds");
    built_ = true;
    r.array("nb.first", first_);
    r.array("nb.second", second_, first_.size());
    if (history_) r.array("nb.xi", xi_, first_.size());
    r.array("nb.x0", x0_, n_);
    r.array("nb.y0", y0_, n_);
    r.array("nb.skin", skin_, n_);
    r.array("nb.order", order_, n_);
    for (std::size_t k = 0; k < n_; ++k) {
        // A skin beyond the columns' width would lose pairs (configure).
        if (!(skin_[k] >= 0 && skin_[k] <= max_skin_))
            throw InputError(r.path() + ": skin of disk " + std::to_string(k + 1) + " out of range");
        trigger2_[k] = skin_[k] * skin_[k];
    }
    // Indices out of range would be read out of bounds by the step loop.
    for (std::size_t p = 0; p < first_.size(); ++p)
        if (!(first_[p] < second_[p] && second_[p] < n_))
            throw InputError(r.path() + ": neighbour pair " + std::to_string(p) + " out of range");
    std::vector<char> seen(n_, 0);
    for (std::uint32_t k : order_) {
        if (k >= n_ || seen[k]) throw InputError(r.path() + ": the disk order is not a permutation");
        seen[k] = 1;
    }
}

}  // namespace vt
