// What simulate() and the batch of fixed-step runs (batch.cpp) share: the checks, the averaging
// window and the end of the summary (docs/model.md §5, §6, §9).
#pragma once

#include <cstddef>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/model/buoy_system.hpp"
#include "wavebuoy/run/simulate.hpp"

namespace wavebuoy::detail {

// The state layout for the shared window summary.
struct BuoyIdx {
  static constexpr std::size_t e_abs = sx::e_abs, q_cw2 = sx::q_cw2, q_w2 = sx::q_w2, q_w = sx::q_w,
                               q_tension = sx::q_tension, q_load = sx::q_load;
};

// Throws ConfigError for the bench-only relay policies.
void check_buoy_policy(const Config& config);

// docs/model.md §6: the run's duration and averaging window [start, end].
struct RunWindow {
  double duration = 0.0, start = 0.0, end = 0.0;
};
RunWindow run_window(const Config& config);

// simulate() with the physical parameters already derived from the configuration.
Result simulate_params(const Config& config, BuoyParams params, const RunOptions& options);

// The outputs simulate() adds to the window summary: Reynolds number, equilibrium, bounds; then
// check_summary_finite() with the state x at the end of the run (t = sim.duration).
void finish_summary(const Config& config, const BuoySystem& sys, const BuoyState& x,
                    double peak_speed, Summary& s);

}  // namespace wavebuoy::detail
