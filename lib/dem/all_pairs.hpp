#pragma once
// The neighbour list of a small bed by testing every pair (Neighbours::build
// up to max_all_pairs disks): for i = 0, 1, ... the disks j > i eight at a
// time in AVX-512 registers, each pair kept when closer than its reach (the
// sum of the two half reaches), with the comparison of the sweep
// (sweep.hpp): (x_j - x_i)^2 + (y_j - y_i)^2 < (h_i + h_j)^2, which gives
// the same doubles whichever disk is taken first. The pairs come out in
// canonical (first, second) order, so there is nothing to sort, and no
// columns: n^2 / 16 blocks of arithmetic against the columns' sort, window
// sweep and counting sorts, which cost more up to a few hundred disks
// (docs/performance.md, session 23).
#include <cstddef>
#include <cstdint>

namespace vt {

// Writes the kept pairs at first[m], second[m] on, from m = 0, and where
// each disk's run of pairs (i, *) ends at run_end[i]; returns the pairs'
// count. first and second need room for all_pairs_room(n) entries (whole
// blocks are stored). x, y, h: n each and 8 entries of padding, read as
// whole blocks; h must be NaN in the padding, which then keeps no lane.
using AllPairs = std::size_t (*)(const double* x, const double* y, const double* h, std::size_t n,
                                 std::uint32_t* first, std::uint32_t* second, std::uint32_t* run_end);

inline std::size_t all_pairs_room(std::size_t n) { return n * (n - 1) / 2 + 8; }

// AVX-512 (F and VL); nullptr where the CPU or the compiler has no AVX-512,
// where the columns build every bed (one pair at a time, the 100-disk
// bed's 4950 pairs would be seven times the 669 tests of the blocks here).
AllPairs wide_all_pairs();

}  // namespace vt
