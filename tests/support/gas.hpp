#pragma once
// The elastic gas of test_conservation.cpp and bench-discretisation: 50
// disks on a lattice 9 wide and 2 apart from (1.5, 1.5) (6 rows, no two
// touching, inside their scene's 20 x 20 box), each at unit speed in a
// random direction; then the engine is prepared. Its energy is then exactly
// 50 m v^2 / 2: no contact at the start.
// Header-only: the unit-test binary globs tests/unit/*.cpp only, and the
// benchmarks get tests/ on their include path for this.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "dem/engine.hpp"
#include "rng.hpp"

namespace vt_test {

inline constexpr std::size_t gas_disks = 50;

// The scene must have particles.count = gas_disks; seed seeds the
// directions (vt::Rng).
inline void place_gas(vt::Engine& engine, std::uint64_t seed) {
    vt::Rng rng(seed);
    for (std::size_t k = 0; k < gas_disks; ++k) {
        const double angle = 2 * M_PI * rng.uniform();
        engine.place(k, 1.5 + 2.0 * static_cast<double>(k % 9), 1.5 + 2.0 * static_cast<double>(k / 9),
                     std::cos(angle), std::sin(angle));
    }
    engine.prepare();
}

}  // namespace vt_test
