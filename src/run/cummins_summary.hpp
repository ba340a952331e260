// docs/model.md §14: what a Cummins run adds to the window summary (private header), shared by
// simulate() (simulate_cummins.cpp) and the batch of fixed-step Cummins runs (batch_cummins.cpp).
#pragma once

#include <algorithm>
#include <cmath>

#include "wavebuoy/model/buoy_system.hpp"
#include "wavebuoy/run/simulate.hpp"

namespace wavebuoy::detail {

// The radiated and PTO energies and the buoy's energy balance over the window [start, end], from
// the states a, b at its ends.
template <class System>
void fill_cummins_summary(Summary& s, const System& sys, const CumminsParams& cp,
                          const typename System::State& a, const typename System::State& b,
                          double start, double end) {
  const double span = end - start;
  s.cummins = true;
  s.radiated_energy_j = b[sxc::e_rad] - a[sxc::e_rad];
  s.mean_radiated_power_w = s.radiated_energy_j / span;
  s.pto_energy_j = b[sxc::e_pto] - a[sxc::e_pto];
  s.mean_pto_power_w = s.pto_energy_j / span;
  EnergyBalance& e = s.energy;
  e.hydro_work_j = b[sxc::e_net] - a[sxc::e_net];
  e.buoy_kinetic_delta_j = 0.5 * sys.buoy_mass() * (b[sx::v] * b[sx::v] - a[sx::v] * a[sx::v]);
  e.radiated_j = s.radiated_energy_j;
  e.pto_damper_j = s.pto_energy_j;
  if (cp.pto == PtoKind::linear) {
    const double za = a[sx::z] - sys.equilibrium_z(), zb = b[sx::z] - sys.equilibrium_z();
    e.pto_spring_delta_j = 0.5 * cp.pto_stiffness * (zb * zb - za * za);
  }
  const double out = e.buoy_kinetic_delta_j + e.radiated_j + e.pto_damper_j + e.pto_spring_delta_j +
                     e.flywheel_delta_j + e.generator_j + e.friction_j + e.start_torque_j +
                     e.merge_loss_j;
  const double scale = std::max(std::abs(e.hydro_work_j), std::abs(out));
  e.residual = scale > 0.0 ? (e.hydro_work_j - out) / scale : 0.0;
}

}  // namespace wavebuoy::detail
