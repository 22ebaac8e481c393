#pragma once
// The one rule for "these tables come from the same experiment", used by
// every tool that combines or compares counts, flow, temps and teff tables
// (einstein, extrap, correct). Docs: docs/formats/flow.md#combining-files.
#include <string>

#include "header.hpp"

namespace vt {

// Refuses (InputError naming both files, the key and both values) two
// headers that differ in an experiment key: `grid`, `mass`, `gravity`,
// `sample_dt`, the `species` lines, `species_filter`, and every `scene.*`
// key except `scene.run.seed` and `scene.run.duration` (replicas differ in
// those). All lines of a repeated key are compared, in order; a key present
// in one header only is a difference too. Every other key (frames, blocks,
// force_cell, provenance, ...) may differ.
void require_same_experiment(const Header& a, const std::string& a_name, const Header& b,
                             const std::string& b_name);

}  // namespace vt
