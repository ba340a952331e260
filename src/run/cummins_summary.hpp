// docs/model.md §14: what a Cummins run adds to the window summary (private header), shared by
// simulate() (simulate_cummins.cpp) and the batch of fixed-step Cummins runs (batch_cummins.cpp).
#pragma once

#include <algorithm>
#include <cmath>

#include "wavebuoy/model/buoy_system.hpp"
#include "wavebuoy/run/simulate.hpp"

namespace wavebuoy::detail {

// docs/model.md §17.1: a linear PTO's outputs from its integrals (sxl), in place of the chain's
// that fill_window_summary read from the same slots: P+, P-, the electrical power eta P+ - P-/eta,
// the time held and off; absorbed = the PTO's work.
template <class State>
void fill_linear_pto_summary(Summary& s, const CumminsParams& cp, const State& a, const State& b,
                             double span) {
  const double plus = b[sxl::p_plus] - a[sxl::p_plus];
  const double minus = b[sxl::p_minus] - a[sxl::p_minus];
  const double eta = cp.pto_efficiency;
  s.control = true;
  s.mean_pto_absorbed_power_w = plus / span;
  s.mean_pto_returned_power_w = minus / span;
  s.latched_fraction = (b[sxl::t_hold] - a[sxl::t_hold]) / span;
  s.declutched_fraction = (b[sxl::t_off] - a[sxl::t_off]) / span;
  s.absorbed_energy_j = s.pto_energy_j;
  s.mean_absorbed_power_w = s.absorbed_energy_j / span;
  s.electrical_energy_j = eta * plus - minus / eta;
  s.mean_electrical_power_w = s.electrical_energy_j / span;
  s.mean_generator_input_w = s.mean_pto_power_w;
  s.generator_efficiency = eta;
  s.mean_rpm = 0.0;
  s.loaded_fraction = 0.0;
  EnergyBalance& e = s.energy;
  e.absorbed_j = 0.0;
  e.generator_j = e.friction_j = e.start_torque_j = e.electrical_j = e.copper_loss_j = 0.0;
}

// The radiated and PTO energies and the buoy's energy balance over the window [start, end], from
// the states a, b at its ends. `spring_law`: a linear PTO ran its spring-damper law throughout.
template <class System>
void fill_cummins_summary(Summary& s, const System& sys, const CumminsParams& cp,
                          const typename System::State& a, const typename System::State& b,
                          double start, double end, bool spring_law = true) {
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
    // docs/model.md §17.1: e_pto is the PTO's work int F_pto z' dt; under its law alone (no
    // policy switching it) the spring's part is the change of 1/2 k (z - z_eq)^2.
    if (spring_law) {
      const double za = a[sx::z] - sys.equilibrium_z(), zb = b[sx::z] - sys.equilibrium_z();
      e.pto_spring_delta_j = 0.5 * cp.pto_stiffness * (zb * zb - za * za);
    }
    e.pto_damper_j = s.pto_energy_j - e.pto_spring_delta_j;
    fill_linear_pto_summary(s, cp, a, b, span);
  }
  const double out = e.buoy_kinetic_delta_j + e.radiated_j + e.pto_damper_j + e.pto_spring_delta_j +
                     e.flywheel_delta_j + e.generator_j + e.friction_j + e.start_torque_j +
                     e.merge_loss_j;
  const double scale = std::max(std::abs(e.hydro_work_j), std::abs(out));
  e.residual = scale > 0.0 ? (e.hydro_work_j - out) / scale : 0.0;
}

}  // namespace wavebuoy::detail
