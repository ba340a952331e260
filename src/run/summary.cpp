// MODEL.md §6/§9 outputs as JSON and as a readable report.
#include <fmt/format.h>

#include "run_window.hpp"
#include "wavebuoy/run/simulate.hpp"
#include "wavebuoy/version.hpp"

namespace wavebuoy {

namespace detail {

void append_run_figures(fmt::memory_buffer& o, const Summary& s) {
  auto out = std::back_inserter(o);
  fmt::format_to(out, "  mean electrical power      {:10.2f} W     (eq. 10; {:.0f} J)\n",
                 s.mean_electrical_power_w, s.electrical_energy_j);
  fmt::format_to(out, "  mean generator input       {:10.2f} W\n", s.mean_generator_input_w);
  fmt::format_to(out, "  absorbed by drivetrain     {:10.1f} J     (mean {:.2f} W)\n",
                 s.absorbed_energy_j, s.mean_absorbed_power_w);
  fmt::format_to(out, "  cable tension              {:10.1f} N peak, {:.1f} N mean\n",
                 s.peak_tension_n, s.mean_tension_n);
  fmt::format_to(out, "  shaft speed                {:10.1f} RPM mean, {:.1f} RPM peak\n",
                 s.mean_rpm, s.peak_rpm);
}

void append_run_events(fmt::memory_buffer& o, const Summary& s) {
  auto out = std::back_inserter(o);
  fmt::format_to(out, "\n  events:");
  for (std::size_t i = 0; i < event_kind_count; ++i) {
    if (s.events[i] > 0) {
      fmt::format_to(out, " {} {}", event_name(static_cast<EventKind>(i)), s.events[i]);
    }
  }
  fmt::format_to(out, "\n  steps {}, right-hand-side evaluations {}\n", s.steps, s.rhs_evaluations);
}

}  // namespace detail

nlohmann::json run_summary_json(const Summary& s, const Config& config) {
  nlohmann::json j;
  j["version"] = version_string;
  j["scheme"] = s.scheme;
  j["window_s"] = {s.window_start_s, s.window_end_s};
  j["mean_electrical_power_w"] = s.mean_electrical_power_w;
  j["electrical_energy_j"] = s.electrical_energy_j;
  j["mean_generator_input_w"] = s.mean_generator_input_w;
  j["absorbed_energy_j"] = s.absorbed_energy_j;
  j["mean_absorbed_power_w"] = s.mean_absorbed_power_w;
  j["peak_tension_n"] = s.peak_tension_n;
  j["mean_tension_n"] = s.mean_tension_n;
  j["mean_rpm"] = s.mean_rpm;
  j["peak_rpm"] = s.peak_rpm;
  j["coupled_fraction"] = s.coupled_fraction;
  j["loaded_fraction"] = s.loaded_fraction;
  j["energy_balance_residual"] = s.energy.residual;
  j["energy_balance"] = {{"absorbed_j", s.energy.absorbed_j},
                         {"flywheel_delta_j", s.energy.flywheel_delta_j},
                         {"generator_j", s.energy.generator_j},
                         {"friction_j", s.energy.friction_j},
                         {"start_torque_j", s.energy.start_torque_j},
                         {"merge_loss_j", s.energy.merge_loss_j},
                         {"residual", s.energy.residual}};
  j["steps"] = s.steps;
  j["rhs_evaluations"] = s.rhs_evaluations;
  nlohmann::json ev = nlohmann::json::object();
  for (std::size_t i = 0; i < event_kind_count; ++i) {
    ev[event_name(static_cast<EventKind>(i))] = s.events[i];
  }
  j["events"] = ev;
  j["config"] = config_to_json(config);
  return j;
}

nlohmann::json summary_to_json(const Summary& s, const Config& config) {
  nlohmann::json j = run_summary_json(s, config);
  j["stuck_fraction"] = s.stuck_fraction;
  j["sliding_fraction"] = s.sliding_fraction;
  j["peak_reynolds"] = s.peak_reynolds;
  j["z_equilibrium_m"] = s.z_equilibrium_m;
  j["energy_flux_w_per_m"] = s.bounds.energy_flux_w_per_m;
  j["wavelength_m"] = s.bounds.wavelength_m;
  j["capture_width_bound_w"] = s.bounds.capture_width_bound_w;
  j["budal_bound_w"] = s.bounds.budal_bound_w;
  j["absorbed_to_budal"] = s.absorbed_to_budal;
  return j;
}

std::string summary_to_text(const Summary& s, const Config& c) {
  fmt::memory_buffer o;
  auto out = std::back_inserter(o);
  const char* scheme = s.scheme == "rk4" ? "fixed-step RK4 (the paper's scheme)"
                                         : "adaptive Dormand-Prince 5(4), switching as events";
  fmt::format_to(out, "wavebuoy {} | {} | window {:g}-{:g} s", version_string, scheme,
                 s.window_start_s, s.window_end_s);
  if (c.sim.scheme == Scheme::rk4) fmt::format_to(out, " | dt {:g} s", c.sim.dt);
  fmt::format_to(out,
                 "\nwave A = {:g} m, F = {:g} Hz | buoy R = {:g} m, m = {:g} kg | "
                 "I = {:g} kg m^2, GR = {:g}, L = {:g} RPM\n\n",
                 c.wave.amplitude, c.wave.frequency, c.buoy.radius, c.buoy.mass, c.pto.inertia,
                 c.pto.gear_ratio, c.control.threshold_rpm);
  detail::append_run_figures(o, s);
  fmt::format_to(out, "  time coupled / stuck       {:9.1f} % / {:.1f} %\n",
                 100.0 * s.coupled_fraction, 100.0 * s.stuck_fraction);
  fmt::format_to(out, "  time loaded / sliding      {:9.1f} % / {:.1f} %\n",
                 100.0 * s.loaded_fraction, 100.0 * s.sliding_fraction);
  fmt::format_to(out, "  energy-balance residual    {:10.2e}   (MODEL.md §6)\n", s.energy.residual);
  fmt::format_to(out, "  static equilibrium         {:10.4f} m above still water\n",
                 s.z_equilibrium_m);
  fmt::format_to(out,
                 "\n  bounds (MODEL.md §9): energy flux {:.2f} kW/m, capture-width limit "
                 "{:.2f} kW, Budal {:.2f} kW\n",
                 s.bounds.energy_flux_w_per_m / 1e3, s.bounds.capture_width_bound_w / 1e3,
                 s.bounds.budal_bound_w / 1e3);
  fmt::format_to(out, "  absorbed power / Budal     {:10.1f} %\n", 100.0 * s.absorbed_to_budal);
  detail::append_run_events(o, s);
  return fmt::to_string(o);
}

}  // namespace wavebuoy
