// The batch of fixed-step Cummins runs (private header; batch_cummins.cpp, docs/model.md §14.7):
// what batch.cpp routes to it.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/model/buoy_system.hpp"
#include "wavebuoy/run/simulate.hpp"

namespace wavebuoy::detail {

// The Cummins options of a configuration the batch takes (docs/model.md §14.7), given that the
// rest is the paper's batch case (rk4, threshold, paper generator, rigid chain, regular deep-water
// wave, drag on the buoy velocity): Froude-Krylov excitation, nonlinear hydrostatics, the chain
// PTO; any radiation and initial state.
bool cummins_batchable(const Config& c);

// Runs the cases configs[order[k]] (cummins_active and cummins_batchable, params[order[k]] with
// the fast path) on SIMD lanes and writes their summaries to out[order[k]], bit for bit those of
// simulate(). Cases whose radiation order exceeds 16 go to simulate_params (its ConfigError).
void run_cummins_batch(std::span<const Config> configs, std::vector<std::size_t> order,
                       std::vector<std::optional<BuoyParams>>& params, std::vector<Summary>& out);

}  // namespace wavebuoy::detail
