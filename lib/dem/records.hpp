#pragma once
// The gathering of the batched contact law with friction (Engine::
// pair_forces) through a record per disk: its position, predicted and
// half-step velocities and spins times radius, eight doubles in one cache
// line, so that a contact's eight inputs are two vector loads and one
// subtraction instead of sixteen loads and eight subtractions, and eight
// contacts go into the batch's arrays by one transposition. AVX-512 (F),
// where the CPU has it; elsewhere the engine gathers one quantity at a time.
// The same bits either way: each input is the same IEEE subtraction or sum
// (docs/performance.md, session 10).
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
    // without it, build() and gather() must not be called.
    static bool available();

    // The records of disks 0 .. n-1. Call before gather(), after the
    // inputs last changed.
    void build(std::size_t n, const DiskInputs& d);
    // Contacts q = 0 .. c-1, the pairs (first[p], second[p]) for p =
    // touching[q], into the batch: dx dy dvxp dvyp spinp dvxh dvyh spinh as
    // PairIn defines them (j - i, and for the spins w_i r_i + w_j r_j), and
    // the spring xi[p]. Writes whole blocks of eight (c <= capacity).
    void gather(std::size_t c, const std::uint32_t* touching, const std::uint32_t* first,
                const std::uint32_t* second, const double* xi, PairBatch& b) const;

private:
    static constexpr std::size_t fields = 8;  // doubles per record: one 64-byte cache line
    std::vector<double> storage_;             // the records, and room to align them to 64 bytes
    double* records_ = nullptr;
};

}  // namespace vt
