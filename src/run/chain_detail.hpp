// docs/model.md §16: what the runs with a compliant chain (simulate_chain.cpp, bench.cpp) add to
// the window summary of run_window.hpp: the chain's constants and its terms of the energy balance.
#pragma once

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/errors.hpp"
#include "wavebuoy/model/chain_system.hpp"
#include "wavebuoy/run/summary.hpp"

namespace wavebuoy::detail {

// docs/model.md §16: RK4 is stable only for sim.dt times the chain's fastest rate below 2.8 (its
// stability limit on the real and the imaginary axis); refused above 2.5 with the dt it needs.
// `inv_mass` is 1/m + 1/(I G^2) on the buoy, 1/(I G^2) on the bench.
inline void check_chain_rk4(const Config& config, double inv_mass) {
  if (config.sim.scheme != Scheme::rk4) return;
  const double k = config.pto.chain_stiffness, c = config.pto.chain_damping;
  // (The free relaxation's rate k_c / c_c only when it is integrated, ChainParams.)
  const ChainParams chain{k, c};
  const double rate = std::max(std::sqrt(k * inv_mass), chain.relaxes_at_once() ? 0.0 : k / c);
  if (config.sim.dt * rate > 2.5) {
    throw ConfigError(SourceLocation{"sim.dt"}, "sim.dt",
                      fmt::format("sim.dt = {:g} s is too long for RK4 with the compliant chain "
                                  "(pto.chain_stiffness = {:g} N/m, pto.chain_damping = {:g} N "
                                  "s/m: its fastest rate is {:.4g} 1/s, docs/model.md §16): use "
                                  "sim.dt <= {:.3g} s or the adaptive scheme",
                                  config.sim.dt, k, c, rate, 2.5 / rate));
  }
}

// The chain's stored energy 1/2 k_c delta^2 changes by `elastic_delta_j` over the window and its
// damper dissipates `damping_j`: both enter the balance of §6, whose residual is formed again.
inline void add_chain_to_summary(Summary& s, const ChainParams& chain, double G,
                                 double elastic_delta_j, double damping_j) {
  s.chain = true;
  s.chain_stiffness_n_per_m = chain.stiffness;
  s.chain_damping_n_s_per_m = chain.damping;
  s.chain_shaft_stiffness_n_m_per_rad = chain.stiffness / (G * G);
  s.chain_shaft_damping_n_m_s_per_rad = chain.damping / (G * G);
  EnergyBalance& e = s.energy;
  e.chain_elastic_delta_j = elastic_delta_j;
  e.chain_damping_j = damping_j;
  const double generator =
      s.generator == GeneratorModel::circuit ? e.electrical_j + e.copper_loss_j : e.generator_j;
  const double out = e.flywheel_delta_j + generator + e.friction_j + e.start_torque_j +
                     e.merge_loss_j + e.chain_elastic_delta_j + e.chain_damping_j;
  const double scale = std::max(std::abs(e.absorbed_j), std::abs(out));
  e.residual = scale > 0.0 ? (e.absorbed_j - out) / scale : 0.0;
}

}  // namespace wavebuoy::detail
