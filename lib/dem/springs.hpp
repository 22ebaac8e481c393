#pragma once
// The tangential springs handed from the old neighbour list to the rebuilt
// one (Neighbours::carry_history): each old pair's spring goes to the same
// pair in the new list, if it is there; the new list's other springs are
// +0. Two forms that give the same springs:
// - a merge walk of the two lists, both in canonical (first, second) order,
//   advanced without a data-dependent branch;
// - where the CPU has AVX-512, only the old springs that are not +0 (the
//   pairs that touched at the last step: a spring is released to +0 when
//   its pair parts), each looked up among the second disks of its first
//   disk's run of the new list, sixteen at a time. About half the old
//   pairs touch, and a run holds a few pairs, so that is a compare per
//   spring where the walk took a step per pair of either list
//   (docs/performance.md, session 14).
// Carrying a +0 spring or not gives the same +0; a -0 one is carried.
#include <cstddef>
#include <cstdint>

namespace vt {

// The new list: its pairs (first, second), m of them, and where each disk's
// run of pairs (k, *) ends, run_end[k] (run k starts at run_end[k - 1], at
// 0 for k = 0); the old list's `old` pairs and springs. xi: the new list's
// springs, +0 on entry.
struct SpringLists {
    const std::uint32_t *first, *second, *run_end;
    std::size_t m;
    const std::uint32_t *old_first, *old_second;
    const double* old_xi;
    std::size_t old;
};

// The merge walk.
void carry_springs_walk(const SpringLists& l, double* xi);

// The lookup by runs, AVX-512 (F and VL); nullptr where the CPU or the
// compiler has no AVX-512. `scratch`: room for l.old + 8 indices.
using SpringCarry = void (*)(const SpringLists& l, std::uint32_t* scratch, double* xi);
SpringCarry wide_spring_carry();

}  // namespace vt
