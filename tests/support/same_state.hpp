#pragma once
// Two engines' states compared bit for bit (-0 and 0 apart), for the tests
// of what must not change a trajectory (a checkpoint and its restore, a kick
// owed between runs), and the scenes that take every variant of the step
// loop. Header-only, as every helper in tests/support.
#include <catch2/catch.hpp>

#include <cstring>
#include <utility>
#include <vector>

#include "dem/engine.hpp"
#include "support/dem_scene.hpp"

namespace vt_test {

inline bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

// Every array of the state that the next step reads, the clock, and the
// step loop's counters.
inline void check_same_state(const vt::Engine& a, const vt::Engine& b) {
    using Array = std::vector<double> vt::State::*;
    const std::pair<const char*, Array> arrays[] = {
        {"x", &vt::State::x},         {"y", &vt::State::y},
        {"vx", &vt::State::vx},       {"vy", &vt::State::vy},
        {"ax", &vt::State::ax},       {"ay", &vt::State::ay},
        {"w", &vt::State::w},         {"alpha", &vt::State::alpha},
        {"xi_left", &vt::State::xi_left}, {"xi_right", &vt::State::xi_right},
        {"xi_bottom", &vt::State::xi_bottom}, {"xi_lid", &vt::State::xi_lid},
    };
    const vt::State &sa = a.state(), &sb = b.state();
    CHECK(sa.step == sb.step);
    CHECK(sa.t == sb.t);
    for (const auto& [name, array] : arrays) {
        INFO(name);
        CHECK(same_bits(sa.*array, sb.*array));
    }
    CHECK(a.stats().rebuilds == b.stats().rebuilds);
    CHECK(a.stats().max_overlap == b.stats().max_overlap);
}

// A scene and its forced cells for each variant of the step loop: without
// and with friction, one species and two, with external forces.
struct LoopVariant {
    const char* name;
    vt::Scene scene;
    std::vector<vt::ForceCell> forced;
};
inline std::vector<LoopVariant> step_loop_variants() {
    return {
        {"frictionless", paper_scene("uniform", {"friction.mu=0"}), {}},
        {"friction", paper_scene("uniform"), {}},
        {"two species", paper_scene("segregated"), {}},
        {"forced", paper_scene("uniform"), {{5, 5, 0, 1, 0.5}, {8, 3, 1, 0, 0.4}}},
    };
}

}  // namespace vt_test
