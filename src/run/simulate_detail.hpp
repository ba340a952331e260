// What simulate() and the batch of fixed-step runs (batch.cpp) share: the checks, the averaging
// window and the end of the summary (docs/model.md §5, §6, §9).
#pragma once

#include <cstddef>

#include <fmt/format.h>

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
// docs/model.md §14: simulate_params with the Cummins options already derived (cummins_params;
// tests pass their own): the system with room for the radiation order. Throws ConfigError above
// 16 states.
Result simulate_cummins_params(const Config& config, BuoyParams params, const CumminsParams& cp,
                               const RunOptions& options);
// docs/model.md §16: simulate_params with a compliant chain (pto.chain_stiffness > 0;
// simulate_chain.cpp). Throws ConfigError for the Cummins dynamics, which it does not combine with.
Result simulate_chain_params(const Config& config, BuoyParams params, const RunOptions& options);
// docs/model.md §17.5: simulate_params for the chain drive's policies latch, declutch, table and
// mppt (simulate_chain_control.cpp), on the paper's system or a Cummins system with a chain.
// Throws ConfigError with the compliant chain (naming control.policy and pto.chain_stiffness).
Result simulate_chain_control_params(const Config& config, BuoyParams params,
                                     const RunOptions& options);

// The outputs simulate() adds to the window summary: Reynolds number, equilibrium, bounds; then
// check_summary_finite() with the state x at the end of the run (t = sim.duration).
template <class System>
void finish_summary(const Config& config, const System& sys, const typename System::State& x,
                    double peak_speed, Summary& s) {
  s.peak_reynolds = config.water.density * peak_speed * buoy_width(config) / config.water.viscosity;
  s.z_equilibrium_m = sys.equilibrium_z();
  s.bounds = regular_wave_bounds(config);
  s.absorbed_to_budal =
      s.bounds.budal_bound_w > 0.0 ? s.mean_absorbed_power_w / s.bounds.budal_bound_w : 0.0;
  check_summary_finite(s, config.sim.duration, [&] {
    return fmt::format("z = {:.6g} m, z' = {:.6g} m/s, omega = {:.6g} rad/s, mode = {}", x[sx::z],
                       x[sx::v], sys.probe(config.sim.duration, x).omega, mode_name(sys.mode()));
  });
}

}  // namespace wavebuoy::detail
