// Several fixed-step runs at once, across SIMD lanes (docs/model.md §5, the paper's RK4): the
// right-hand sides and the RK4 stages of four runs are computed as vectors; each run keeps its own
// discrete state, switching rules and observer. The results are bit-for-bit those of simulate():
// the lanes do the same floating-point operations in the same order (tests/unit/test_batch.cpp).
#pragma once

#include <span>
#include <vector>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/run/inputs.hpp"
#include "wavebuoy/run/simulate.hpp"

namespace wavebuoy {

// Can this configuration run in a batch? rk4, one deep-water regular wave, drag on the buoy's
// velocity, the threshold relay. Anything else runs through simulate() one at a time.
bool batchable(const Config& config);

// The summaries of simulate(config) for every configuration (which must be valid), the batchable
// ones four at a time. Throws NumericalError like simulate().
std::vector<Summary> simulate_summaries(std::span<const Config> configs);
// Same, with the seas taken from (and loaded into) a study's cache.
std::vector<Summary> simulate_summaries(std::span<const Config> configs, SeaCache& seas);

}  // namespace wavebuoy
