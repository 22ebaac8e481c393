#pragma once
// Verlet neighbour list for disks in a vessel of fixed width, with a skin of
// its own for each disk: every pair (i, j) closer than cutoff + s_i + s_j at
// the last build. The build sorts disks into columns of width >= cutoff +
// 2 max_skin and by height within a column (an insertion sort on the
// previous order, nearly sorted, so O(N)), sweeps each column against itself
// and its right neighbour (one disk's window at a time, sweep.hpp: eight
// candidates at a time where the CPU has AVX-512), then orders the pairs by
// (first, second) with a counting sort: O(N) per build, no allocation once
// the buffers have grown to the bed's size. Up to max_all_pairs disks, where
// the CPU has AVX-512, it tests every pair instead (all_pairs.hpp), which
// costs less there; both keep the same pairs, by the same arithmetic.
//
// The list is rebuilt when some disk k has moved more than its skin s_k
// since the last build. A pair left out was at least cutoff + s_i + s_j
// apart and each has moved at most its skin, so it is still beyond the
// cutoff. The skins are the caller's (Engine: a floor plus how far each disk
// goes in a few steps at its speed relative to the frame below): a fast
// disk gets a wide one and a disk at rest a narrow one, so the list is
// rebuilt when the fast disks have travelled their skins, not when the
// fastest has travelled everyone's, with about as many pairs listed as one
// skin for all. (With one skin, the fastest disk set the rate, every ~6
// steps in the paper's scene, and measuring displacements from the bed's
// mean motion saved under 5 % of the builds: the fastest disk moves fast
// relative to the bed too. With a skin per disk the frame pays through the
// skins: a fifth fewer pairs listed.)
//
// The list is in canonical order: which pairs it holds beyond those in
// contact depends on when it was built and on the skins, but pairs out of
// contact add no force, so the force sums, and the trajectory, do not
// depend on the skins or on when the list was rebuilt.
//
// Displacements are measured in a frame of the caller's: each disk's from
// its position at the build plus a vertical offset common to all disks
// (frame_dy, the frame's rise since the build). The guarantee holds for any
// offset, chosen afresh at every check: a pair's separation changes by the
// difference of its two displacements, in which the common offset cancels.
// The engine's frame rises at the bed's mean vertical velocity at the build
// (Engine::list_skins): the bed rides the shaken bottom at up to 25 d per
// time unit, and in the lab frame that common motion set every disk's skin
// (docs/performance.md, session 14).
//
// With friction each pair carries its tangential displacement xi, handed
// over to the same pair in the rebuilt list (springs.hpp).
#include <cstdint>
#include <vector>

#include "dem/all_pairs.hpp"
#include "dem/springs.hpp"
#include "dem/sweep.hpp"

namespace vt {

class CheckpointWriter;
class CheckpointReader;

class Neighbours {
public:
    // n disks; cutoff = the largest contact distance (2 r_max); max_skin: the
    // largest skin a build will be given (it sets the columns' width);
    // width of the vessel; history: keep xi across rebuilds.
    void configure(std::size_t n, double cutoff, double max_skin, double width, bool history);

    static constexpr std::size_t all_finite = static_cast<std::size_t>(-1);
    // Rebuilds, with the skins `skin` (one per disk, clamped to [0, max_skin]), when
    // some disk has moved beyond its skin, relative to the frame risen by
    // frame_dy since the last build (a non-finite position always asks
    // for a build). Returns the index of a disk with a non-finite position,
    // or all_finite. The integrator measures the displacements itself, in
    // its drift (Engine::run), and calls build().
    std::size_t update(const double* x, const double* y, const double* skin, double frame_dy = 0);
    // 1 if a disk now at (x, y), at (x0, y0) at the last build, has moved
    // far enough relative to the frame risen by frame_dy since to ask for a
    // rebuild, its trigger2() being limit2, else 0: an integer of the
    // doubles' width, whose OR over the disks GCC vectorises freely (a sum
    // of doubles it must add lane by lane, in order: a chain of dependent
    // additions in the integrator's sweep, docs/performance.md, session
    // 11). `!(d2 <= limit2)`: a NaN position counts too and forces
    // the build that reports it (a running max would drop the NaN). The one
    // test of update() and of the integrator's sweep (Engine::run).
    static std::uint64_t displaced(double x, double x0, double y, double y0, double frame_dy, double limit2) {
        const double dx = x - x0, dy = (y - y0) - frame_dy;
        return !(dx * dx + dy * dy <= limit2);
    }
    const double* x0() const { return x0_.data(); }  // positions at the last build
    const double* y0() const { return y0_.data(); }
    const double* skin() const { return skin_.data(); }          // each disk's skin at the last build
    const double* trigger2() const { return trigger2_.data(); }  // and its square
    // Builds the list; same return value as update().
    std::size_t build(const double* x, const double* y, const double* skin);
    // Builds over the list's life, those before a configure() included.
    std::int64_t builds() const { return builds_; }

    std::size_t pairs() const { return first_.size(); }
    const std::uint32_t* first() const { return first_.data(); }
    const std::uint32_t* second() const { return second_.data(); }
    double* xi() { return xi_.data(); }
    const double* xi() const { return xi_.data(); }

    // Whether the sweep runs eight candidates at a time (sweep.hpp): where
    // the CPU has AVX-512, unless turned off (tests: both give the same
    // list). Returns whether it does. configure() turns it on where it can.
    bool use_wide_sweep(bool on) {
        wide_window_ = on ? wide_sweep_window() : nullptr;
        return wide_window_ != nullptr;
    }
    // Likewise whether the build tests every pair (all_pairs.hpp): where
    // the CPU has AVX-512 and the bed has at most max_all_pairs disks.
    static constexpr std::size_t max_all_pairs = 200;
    bool use_all_pairs(bool on);
    // Likewise whether a rebuild carries the springs by runs, sixteen at a
    // time (springs.hpp), or by the merge walk.
    bool use_wide_carry(bool on) {
        wide_carry_ = on ? wide_spring_carry() : nullptr;
        return wide_carry_ != nullptr;
    }

    // The list, its springs, the reference positions, the skins and the sort order, to
    // a checkpoint and back (lib/dem/checkpoint.cpp); restore() after the
    // same configure().
    void save(CheckpointWriter& w) const;
    void restore(const CheckpointReader& r);

private:
    void by_columns(const double* x, const double* y, double widest);  // the pairs of build(), by the columns
    void sort_into_columns(const double* x, const double* y);
    template <class Window>
    void add_pairs(std::size_t a0, std::size_t a1, std::size_t b0, std::size_t b1, bool same, double widest,
                   Window window);
    void sort_pairs();
    void carry_history();

    std::size_t n_ = 0;
    double cutoff_ = 0, max_skin_ = 0, width_ = 0;
    int columns_ = 1;
    bool history_ = false;
    SweepWindow wide_window_ = nullptr;  // the wide sweep, or nullptr: one candidate at a time
    SpringCarry wide_carry_ = nullptr;   // the springs carried by runs, or nullptr: the merge walk
    AllPairs all_pairs_ = nullptr;       // the build by every pair, or nullptr: by the columns
    std::int64_t builds_ = 0;
    bool built_ = false;  // since the last configure(): update() builds first if not
    std::vector<std::uint32_t> first_, second_;
    std::vector<double> xi_;
    std::vector<double> x0_, y0_;                // positions at the last build
    std::vector<double> skin_, trigger2_;        // each disk's skin at the last build, and its square
    std::vector<std::uint32_t> order_;           // disks sorted by (column, y)
    std::vector<double> xs_, ys_, hs_;           // their positions and half reaches (cutoff/2 + skin) in
    std::vector<std::uint32_t> ids_;             // that order, and their indices, each column ended by a sentinel,
                                                 // and 8 entries of padding for the wide window and
                                                 // the start of the window (add_pairs); by every pair,
                                                 // the positions and half reaches in index order
    std::vector<int> column_of_;                 // column of each disk at this build
    std::vector<std::size_t> column_start_;      // ranges of order_ per column
    // Scratch of a build: the sweep's pairs (swept_ of them) before sorting
    // (or those of the build by every pair, in order),
    // the counting sorts' counts and intermediate order, and (history) the
    // previous list.
    std::vector<std::uint32_t> swept_first_, swept_second_, counts_, sorted_first_, sorted_second_;
    std::size_t swept_ = 0;
    std::vector<std::uint32_t> old_first_, old_second_, carry_scratch_;
    std::vector<double> old_xi_;
};

}  // namespace vt
