#pragma once
// The 2D soft-sphere DEM of a vibrated bed (SPEC section 3): one engine for
// dem and probe. The physics variants (friction or not, one species or
// several, external forcing or not) are template parameters of the one step
// loop, chosen once per run() call, so the inner loop carries no branch or
// look-up for physics the scene does not have.
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dem/neighbours.hpp"
#include "dem/records.hpp"
#include "rng.hpp"
#include "scene.hpp"
#include "trajectory.hpp"

namespace vt {

class CheckpointWriter;
class CheckpointReader;

// Positions, velocities and accelerations, one array per component (SoA).
struct State {
    std::vector<double> x, y, vx, vy, ax, ay;
    std::vector<double> w, alpha;  // spin and angular acceleration (friction only)
    // Tangential displacement of each disk against the left, right, bottom
    // and lid walls (friction only).
    std::vector<double> xi_left, xi_right, xi_bottom, xi_lid;
    std::int64_t step = 0;
    double t = 0;
};

struct RunStats {
    double max_overlap = 0;       // largest overlap seen (length), disk-disk or disk-wall
    std::int64_t rebuilds = 0;    // neighbour-list builds since the engine was made (set_skin() included)
    // Force evaluations (one a step, and one at each prepare()) since the
    // engine was made, and the disk-disk and disk-wall contacts summed over
    // them: what a step's work is made of (dem's summary, the bench's
    // scaling figure). Not checkpointed: a resumed run counts its own.
    std::int64_t evaluations = 0, pair_contacts = 0, wall_contacts = 0;
};

namespace detail {
struct OneSpecies;   // the parameter views of engine.cpp, one per variant
struct ManySpecies;
}  // namespace detail
struct PairBatch;  // dem/pair_law.hpp

class Engine {
public:
    // `forced`: cells with an external force (probe); empty for dem.
    explicit Engine(const Scene& scene, std::vector<ForceCell> forced = {});
    ~Engine();  // in engine.cpp, where PairBatch is complete
    Engine(Engine&&) noexcept;
    Engine& operator=(Engine&&) noexcept;

    // Disks on a lattice above the bottom in random order, small random
    // velocities, t = 0 (SPEC §3). Called by the constructor with the
    // scene's seed.
    void initialise(std::uint64_t seed);
    // Places disk k explicitly (tests, calibration); call prepare() after.
    void place(std::size_t k, double x, double y, double vx, double vy, double w = 0);
    // Computes the forces of the current state (after place()).
    void prepare();

    // The neighbour list's skins (neighbours.hpp): each disk's is
    // floor_diameters (of the largest disk; default 0.05) plus the distance
    // it covers at its speed relative to the list's frame in horizon_steps
    // steps (default 10), at most 0.5 diameters or the floor. The
    // trajectory does not depend on them; for tests and benchmarks. Call
    // before the first run(): it drops the tangential springs of pairs (not
    // of walls).
    void set_skin(double floor_diameters, double horizon_steps);
    // The skins a list build now would give disks 0 .. n-1, before the
    // list caps them at skin_cap() (a length), and that cap (bench-kernels:
    // lists built as the engine builds them). Returns the vertical velocity
    // of the frame they are relative to (neighbours.hpp): the disks' mean.
    double list_skins(double* skin) const;
    double skin_cap() const { return skin_cap_; }

    // How run() leaves the velocities and spins. `whole`: at the last
    // step. `owed`: half a kick short, the last step's closing half kick
    // (by its new accelerations) left to the next run(), which merges it
    // into its first step's opening kick as it does between any two steps
    // (the same operations in the same order: the same bits), or to
    // settle(). For a caller that reads only positions until then: dem's
    // frames without velocities, which are one sweep fewer per frame
    // (docs/performance.md, session 12). While a kick is owed, the
    // accelerations' arrays hold the last step's forces and torques, which
    // the next step's sweep or settle() turn into accelerations (session
    // 15), and state(), energy(), save() and frame() with velocities throw
    // std::logic_error; place() and prepare() settle first.
    enum class Velocities { whole, owed };
    // Advances `steps` steps. Throws RuntimeFailure naming the step and the
    // particle on NaN, an overlap beyond scene.max_overlap, or a disk
    // leaving the vessel.
    void run(std::int64_t steps, Velocities leave = Velocities::whole);
    // Pays an owed half kick (run()); nothing if none is owed.
    void settle();
    bool kick_owed() const { return half_kick_owed_; }

    double bottom() const;            // y_b(t)
    double bottom_velocity() const;   // dy_b/dt
    // Lab-frame x y [vx vy] of every disk as f32, for a trajectory frame.
    void frame(float* out, bool velocities) const;
    // Kinetic (translational + rotational) plus elastic energy of the
    // springs, normal and tangential, walls included (tests with eta = 0).
    double energy() const;
    // Checks every disk is finite and inside the vessel; throws otherwise.
    void check_state() const;

    // Everything the next step depends on (State, RunStats, the neighbour
    // list), to a checkpoint and back, so that a restored engine continues
    // bit for bit (lib/dem/checkpoint.cpp, docs/formats/checkpoint.md; state
    // added to the engine must be added there). restore() expects an engine
    // built from the same scene and forces.
    void save(CheckpointWriter& w) const;
    void restore(const CheckpointReader& r);

    // Whether the touch test and the contact law's inputs go through
    // per-disk records (dem/records.hpp): where the CPU has AVX-512, unless
    // turned off (tests: both give the same bits). Returns whether they do.
    bool use_contact_records(bool on);
    // Likewise whether the neighbour list tests every pair of a small bed
    // (Neighbours::use_all_pairs), or sorts it into columns.
    bool use_all_pairs(bool on);

    const State& state() const {
        require_whole("state()");
        return s_;
    }
    std::int64_t step() const { return s_.step; }  // whether or not a kick is owed
    double time() const { return s_.t; }
    const Scene& scene() const { return scene_; }
    const RunStats& stats() const { return stats_; }
    std::size_t listed_pairs() const { return nb_.pairs(); }  // the neighbour list's length (bench-skins)
    std::size_t size() const { return n_; }
    const std::vector<double>& radius() const { return radius_; }
    std::size_t species_of(std::size_t k) const { return species_[k]; }

private:
    detail::OneSpecies one_view() const;
    detail::ManySpecies species_view() const;
    template <class F>
    void with_variant(F&& f);
    template <class S, bool Friction, bool Forcing>
    void run_impl(const S& sp, std::int64_t steps);
    // The forces and torques of the current state, into the accelerations'
    // arrays (which must be zero); with `accelerations`, divided by the
    // masses and moments of inertia, gravity added. Without, as run_impl()
    // leaves them for the next step's sweep or for settle().
    template <class S, bool Friction, bool Forcing>
    void compute_forces(const S& sp, bool accelerations);
    template <class S, bool Friction>
    void pair_forces(const S& sp, double* fx, double* fy, double* tq, double& worst, std::int64_t& contacts);
    void dispatch_forces();
    void find_near_walls();
    // Configures and builds the neighbour list and the wall candidates
    // afresh for the current state and skin.
    void start_lists();
    // Builds the neighbour list with skins from the disks' speeds; returns
    // what Neighbours::build does.
    std::size_t build_lists();
    void move_bottom() const;
    // Throws std::logic_error naming `what` while a half kick is owed.
    void require_whole(const char* what) const;
    [[noreturn]] void fail(std::size_t k, const std::string& what) const;
    [[noreturn]] void report_overlap(std::size_t i, std::size_t j, double delta) const;

    Scene scene_;
    std::size_t n_;
    State s_;
    RunStats stats_;
    Neighbours nb_;
    // Per disk: radius, inverse mass, inverse moment of inertia, species.
    std::vector<double> radius_, inv_mass_, inv_inertia_;
    std::vector<std::uint8_t> species_;
    // Per species pair (row-major) and per species against walls.
    std::vector<double> k_, eta_, kw_, etaw_;
    double max_radius_ = 0;
    // External force per cell of the scene grid, as (fx, fy) pairs, cell c
    // (0-based) at 2 (c + 1), a zero force at 0, and each disk's entry
    // (scratch of add_cell_forces).
    std::vector<ForceCell> forced_;
    std::vector<double> cell_force_;
    std::vector<int> cell_entry_;
    // Scratch: predicted velocities and spins for the dashpots.
    std::vector<double> vpx_, vpy_, wp_;
    // Scratch of pair_forces: the listed pairs that touch, and (friction)
    // the batch their law runs over.
    std::vector<std::uint32_t> touching_;
    // Frictionless: the touching pairs' squared separations, their lengths
    // and inverses (pair_law.hpp, separations()).
    std::vector<double> contact_d2_, contact_dist_, contact_inv_;
    std::unique_ptr<PairBatch> batch_;
    ContactRecords records_;
    bool use_records_ = false;
    bool all_pairs_ = true;  // use_all_pairs(), again at every configure of the list
    double xi_dt_ = 0;  // how far the tangential springs advance per force evaluation
    bool half_kick_owed_ = false;  // run(steps, Velocities::owed)
    // The bottom's position and velocity at time bottom_t_ (move_bottom()).
    mutable double bottom_t_ = NAN, bottom_y_ = 0, bottom_v_ = 0;
    // Disks near the left, right, bottom and lid walls at the last list
    // build, the steps since, and the list's frame (neighbours.hpp): its
    // vertical velocity and the bottom's height at the build.
    std::vector<std::uint32_t> near_wall_[4];
    std::int64_t steps_since_build_ = 0;
    double frame_vy_ = 0, frame_bottom_ = 0;
    // The skins' floor and cap (lengths) and horizon (time), and scratch
    // for the skins of a build.
    double skin_floor_ = 0, skin_cap_ = 0, skin_horizon_ = 0;
    std::vector<double> skins_;
};

}  // namespace vt
