#pragma once
// One disk's window of the neighbour list's sweep (Neighbours::add_pairs):
// the candidates b = b0, b0 + 1, ... of a column, sorted by height and
// ended by a sentinel (y = +inf), up to the first at or above `top`, each
// kept when closer to the disk than the pair's reach (the sum of their half
// reaches). Two forms that keep the same candidates in the same order, the
// same arithmetic deciding: one candidate at a time, and eight at a time in
// AVX-512 registers where the CPU has them. The window holds 0 to ~10
// candidates and its length is a coin toss, so one at a time the loop's
// exit mispredicts at almost every disk; eight at a time the first block
// nearly always ends it (docs/performance.md, session 9).
#include <cstddef>
#include <cstdint>

namespace vt {

// A range of columns in sweep order: positions, half reaches and disk
// indices, each column ended by its sentinel. Readable 8 entries past the
// last sentinel (the wide window loads whole blocks).
struct SweepColumns {
    const double *xs, *ys, *hs;
    const std::uint32_t* ids;
};

// Writes the kept pairs (i, ids[b]) at first[m], second[m] on and returns
// the new count. The arrays need room for every candidate of the window
// plus 8 (the wide window stores whole blocks).
using SweepWindow = std::size_t (*)(const SweepColumns& c, std::size_t b0, double x, double y, double h,
                                    double top, std::uint32_t i, std::uint32_t* first, std::uint32_t* second,
                                    std::size_t m);

// One candidate at a time. Every candidate is written and kept by advancing
// m: whether one is in reach is a coin toss the branch predictor loses.
inline std::size_t sweep_window(const SweepColumns& c, std::size_t b, double x, double y, double h, double top,
                                std::uint32_t i, std::uint32_t* __restrict first, std::uint32_t* __restrict second,
                                std::size_t m) {
    const double* __restrict xs = c.xs;
    const double* __restrict ys = c.ys;
    const double* __restrict hs = c.hs;
    const std::uint32_t* __restrict ids = c.ids;
    for (; ys[b] < top; ++b) {
        const double dx = xs[b] - x, dy = ys[b] - y, reach = h + hs[b];
        first[m] = i;
        second[m] = ids[b];
        m += dx * dx + dy * dy < reach * reach;
    }
    return m;
}

// Eight candidates at a time, AVX-512 (F and VL); nullptr where the CPU or
// the compiler has no AVX-512.
SweepWindow wide_sweep_window();

}  // namespace vt
