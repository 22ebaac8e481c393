#pragma once
// A small, portable random generator (xoshiro256**, seeded by splitmix64) so
// that the same seed gives the same numbers on every platform and library:
// std:: distributions are implementation-defined.
#include <cmath>
#include <cstdint>

namespace vt {

class Rng {
public:
    explicit Rng(std::uint64_t seed) {
        for (auto& w : s_) {
            seed += 0x9e3779b97f4a7c15ull;
            std::uint64_t z = seed;
            z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
            z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
            w = z ^ (z >> 31);
        }
    }
    std::uint64_t next() {
        const std::uint64_t result = rotl(s_[1] * 5, 7) * 9, t = s_[1] << 17;
        s_[2] ^= s_[0];
        s_[3] ^= s_[1];
        s_[1] ^= s_[2];
        s_[0] ^= s_[3];
        s_[2] ^= t;
        s_[3] = rotl(s_[3], 45);
        return result;
    }
    // Uniform in [0, 1).
    double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
    // Uniform integer in [0, n).
    std::uint64_t below(std::uint64_t n) { return static_cast<std::uint64_t>(uniform() * static_cast<double>(n)); }
    // Standard normal (Box-Muller; one value per call keeps the state simple).
    double normal() {
        double u = uniform(), v = uniform();
        return std::sqrt(-2 * std::log1p(-u)) * std::cos(2 * M_PI * v);
    }

    const std::uint64_t* state() const { return s_; }
    void set_state(const std::uint64_t* s) {
        for (int k = 0; k < 4; ++k) s_[k] = s[k];
    }

private:
    static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
    std::uint64_t s_[4];
};

}  // namespace vt
