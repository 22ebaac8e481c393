#pragma once
// The touch test and the gathering of the batched contact law (Engine::
// pair_forces) through a record per disk: its position, predicted and
// half-step velocities and spins times radius, eight doubles in one cache
// line (frictionless, the first four), so that a pair's inputs are two
// vector loads and one subtraction instead of up to sixteen loads and eight
// subtractions, and eight pairs or contacts at a time are tested or go
// into the batch's arrays by one transposition. AVX-512 (F and VL), where the CPU has it; elsewhere
// the engine tests and gathers one pair and one quantity at a time. The
// same bits either way: each input is the same IEEE subtraction or sum (a
// NaN input gives a NaN, whose sign may differ: it ends the run either
// way) (docs/performance.md, sessions 10 and 11).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace vt {

struct PairBatch;  // dem/pair_law.hpp

// What a disk's record holds, one array per quantity (SoA): position,
// predicted velocity, predicted spin, half-step velocity, half-step spin,
// radius.
struct DiskInputs {
    const double *x, *y, *px, *py, *wp, *vx, *vy, *w, *r;
};

class ContactRecords {
public:
    // Whether the CPU (and the compiler) have what the records need;
    // without it, build(), gather() and touch() must not be called.
    static bool available();

    // The records of disks 0 .. n-1: all eight fields with friction, only
    // x, y, px, py without (the others need not be given). Call before
    // gather() or touch(), after the inputs last changed.
    void build(std::size_t n, const DiskInputs& d, bool friction);
    // Contacts q = 0 .. c-1, the pairs (first[p], second[p]) for p =
    // touching[q], into the batch: their disks i and j, dx dy dvxp dvyp
    // spinp dvxh dvyh spinh as PairIn defines them (j - i, and for the
    // spins w_i r_i + w_j r_j), and the spring xi[p]. Writes whole blocks
    // of eight (c <= capacity).
    void gather(std::size_t c, const std::uint32_t* touching, const std::uint32_t* first,
                const std::uint32_t* second, const double* xi, PairBatch& b) const;

    // The touch test and the gathering, for pairs of one reach (without
    // friction in one pass; with friction the test, then the contacts):
    // the listed pairs (first[k], second[k]) from k = `at` on, eight at a
    // time, until the batch is full or the list ends (`at` is left past the
    // pairs tested). Those that touch, !(d2 >= reach^2) with d2 = dx dx +
    // dy dy (a NaN distance counts, as in the engine's touch test), become
    // the batch's contacts in list order: their disks and inputs as
    // gather() writes them (without friction, dx dy dvxp dvyp only), and
    // with friction touching[c] = k and the spring xi[k], the springs of
    // pairs apart being released (set to 0); without, touching and xi are
    // not used. Returns the number of contacts. touching needs 8 entries of
    // room past the last contact.
    std::size_t touch(std::size_t& at, std::size_t pairs, const std::uint32_t* first, const std::uint32_t* second,
                      double reach, bool friction, double* xi, std::uint32_t* touching, PairBatch& b) const;

private:
    static constexpr std::size_t fields = 8;  // doubles per record: one 64-byte cache line
    std::vector<double> storage_;             // the records, and room to align them to 64 bytes
    double* records_ = nullptr;
};

}  // namespace vt
