// docs/model.md §6/§9 outputs as JSON and as a readable report.
#include "wavebuoy/run/summary.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "run_window.hpp"
#include "wavebuoy/config/config.hpp"
#include "wavebuoy/errors.hpp"
#include "wavebuoy/run/inputs.hpp"
#include "wavebuoy/version.hpp"

namespace wavebuoy {

namespace detail {

void append_run_figures(fmt::memory_buffer& o, const Summary& s) {
  auto out = std::back_inserter(o);
  fmt::format_to(out, "  mean electrical power      {:10.2f} W     ({}; {:.0f} J)\n",
                 s.mean_electrical_power_w,
                 s.generator == GeneratorModel::circuit ? "circuit, §15" : "eq. 10",
                 s.electrical_energy_j);
  fmt::format_to(out, "  mean generator input       {:10.2f} W\n", s.mean_generator_input_w);
  if (s.generator == GeneratorModel::circuit) {
    fmt::format_to(out,
                   "  generator efficiency       {:10.1f} %     (circuit, docs/model.md §15: "
                   "R_L/(R_w + R_L); copper loss {:.0f} J)\n",
                   100.0 * s.generator_efficiency, s.energy.copper_loss_j);
  } else {
    fmt::format_to(
        out, "  generator efficiency       {:10.1f} %     (eq. 10: (60/2 pi)^2/(K_P C_gen))\n",
        100.0 * s.generator_efficiency);
  }
  fmt::format_to(out, "  absorbed by drivetrain     {:10.1f} J     (mean {:.2f} W)\n",
                 s.absorbed_energy_j, s.mean_absorbed_power_w);
  fmt::format_to(out, "  cable tension              {:10.1f} N peak, {:.1f} N mean\n",
                 s.peak_tension_n, s.mean_tension_n);
  fmt::format_to(out, "  shaft speed                {:10.1f} RPM mean, {:.1f} RPM peak\n",
                 s.mean_rpm, s.peak_rpm);
}

void append_chain_line(fmt::memory_buffer& o, const Summary& s) {
  fmt::format_to(std::back_inserter(o),
                 "  compliant chain (§16)      k_c {:.6g} N/m, c_c {:.6g} N s/m (shaft side "
                 "{:.4g} N m/rad, {:.4g} N m s/rad); stored {:.4g} J, damped {:.4g} J\n",
                 s.chain_stiffness_n_per_m, s.chain_damping_n_s_per_m,
                 s.chain_shaft_stiffness_n_m_per_rad, s.chain_shaft_damping_n_m_s_per_rad,
                 s.energy.chain_elastic_delta_j, s.energy.chain_damping_j);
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

namespace {

using Json = SummaryOutput::Json;

template <class F>
constexpr SummaryOutput field(const char* name, const char* unit, F get, Json json = Json::run,
                              bool column = true) {
  return {name, unit, get, json, false, column};
}

}  // namespace

const std::vector<SummaryOutput>& summary_fields() {
  // clang-format off
  static const std::vector<SummaryOutput> fields = {
      field("mean_electrical_power_w", "W", [](const Summary& s) { return s.mean_electrical_power_w; }),
      field("electrical_energy_j", "J", [](const Summary& s) { return s.electrical_energy_j; }),
      field("mean_generator_input_w", "W", [](const Summary& s) { return s.mean_generator_input_w; }),
      field("absorbed_energy_j", "J", [](const Summary& s) { return s.absorbed_energy_j; }),
      field("mean_absorbed_power_w", "W", [](const Summary& s) { return s.mean_absorbed_power_w; }),
      field("peak_tension_n", "N", [](const Summary& s) { return s.peak_tension_n; }),
      field("mean_tension_n", "N", [](const Summary& s) { return s.mean_tension_n; }),
      field("mean_rpm", "RPM", [](const Summary& s) { return s.mean_rpm; }),
      field("peak_rpm", "RPM", [](const Summary& s) { return s.peak_rpm; }),
      field("coupled_fraction", "-", [](const Summary& s) { return s.coupled_fraction; }),
      field("stuck_fraction", "-", [](const Summary& s) { return s.stuck_fraction; }, Json::buoy),
      field("loaded_fraction", "-", [](const Summary& s) { return s.loaded_fraction; }),
      field("sliding_fraction", "-", [](const Summary& s) { return s.sliding_fraction; }, Json::buoy),
      field("energy_balance_residual", "-", [](const Summary& s) { return s.energy.residual; }),
      field("absorbed_to_budal", "-", [](const Summary& s) { return s.absorbed_to_budal; }, Json::buoy),
      field("z_equilibrium_m", "m", [](const Summary& s) { return s.z_equilibrium_m; }, Json::buoy),
      field("budal_bound_w", "W", [](const Summary& s) { return s.bounds.budal_bound_w; }, Json::buoy),
      field("capture_width_bound_w", "W", [](const Summary& s) { return s.bounds.capture_width_bound_w; }, Json::buoy),
      field("peak_reynolds", "-", [](const Summary& s) { return s.peak_reynolds; }, Json::buoy),
      {"steps", "-", [](const Summary& s) { return static_cast<double>(s.steps); }, Json::run, true},
      {"rhs_evaluations", "-", [](const Summary& s) { return static_cast<double>(s.rhs_evaluations); }, Json::run, true},
      field("energy_flux_w_per_m", "W/m", [](const Summary& s) { return s.bounds.energy_flux_w_per_m; }, Json::buoy, false),
      field("wavelength_m", "m", [](const Summary& s) { return s.bounds.wavelength_m; }, Json::buoy, false),
      field("generator_efficiency", "-", [](const Summary& s) { return s.generator_efficiency; }, Json::run, false),
      field("radiated_energy_j", "J", [](const Summary& s) { return s.radiated_energy_j; }, Json::cummins, false),
      field("mean_radiated_power_w", "W", [](const Summary& s) { return s.mean_radiated_power_w; }, Json::cummins, false),
      field("pto_energy_j", "J", [](const Summary& s) { return s.pto_energy_j; }, Json::cummins, false),
      field("mean_pto_power_w", "W", [](const Summary& s) { return s.mean_pto_power_w; }, Json::cummins, false),
      // docs/model.md §17: sweep columns (at the end, so that the others keep their places).
      field("mean_pto_absorbed_power_w", "W", [](const Summary& s) { return s.mean_pto_absorbed_power_w; }, Json::control),
      field("mean_pto_returned_power_w", "W", [](const Summary& s) { return s.mean_pto_returned_power_w; }, Json::control),
      field("peak_pto_force_n", "N", [](const Summary& s) { return s.peak_pto_force_n; }, Json::control),
      field("peak_pto_force_rate_n_per_s", "N/s", [](const Summary& s) { return s.peak_pto_force_rate_n_per_s; }, Json::control),
      field("peak_excursion_m", "m", [](const Summary& s) { return s.peak_excursion_m; }, Json::control),
      field("peak_speed_m_per_s", "m/s", [](const Summary& s) { return s.peak_speed_m_per_s; }, Json::control),
      field("latched_fraction", "-", [](const Summary& s) { return s.latched_fraction; }, Json::control),
      field("declutched_fraction", "-", [](const Summary& s) { return s.declutched_fraction; }, Json::control),
      field("constraint_violation", "-", [](const Summary& s) { return s.constraint_violation; }, Json::control),
  };
  // clang-format on
  return fields;
}

const std::vector<SummaryOutput>& summary_outputs() {
  static const std::vector<SummaryOutput> columns = [] {
    std::vector<SummaryOutput> c;
    for (const auto& f : summary_fields()) {
      if (f.column) c.push_back(f);
    }
    return c;
  }();
  return columns;
}

const SummaryOutput* find_summary_output(std::string_view name) {
  if (name == "mean_power" || name == "power") name = "mean_electrical_power_w";
  for (const auto& o : summary_outputs()) {
    if (name == o.name) return &o;
  }
  // The name without its unit suffix: "peak_tension" for "peak_tension_n".
  for (const auto& o : summary_outputs()) {
    const std::string_view full = o.name;
    const std::size_t u = full.rfind('_');
    if (u != std::string_view::npos && full.size() - u <= 2 && full.substr(0, u) == name) {
      return &o;
    }
  }
  return nullptr;
}

bool summary_is_finite(const Summary& s) {
  for (const auto& f : summary_fields()) {
    if (!std::isfinite(f.get(s))) return false;
  }
  return true;
}

void throw_non_finite_summary(const Summary& s, double t, std::string_view state) {
  std::string bad;
  for (const auto& f : summary_fields()) {
    const double v = f.get(s);
    if (!std::isfinite(v)) bad += fmt::format("{}{} = {}", bad.empty() ? "" : ", ", f.name, v);
  }
  throw NumericalError(t, fmt::format("non-finite result at the end of the run (t = {:.6g} s): "
                                      "{}; state: {}",
                                      t, bad, state));
}

namespace {

void put_fields(nlohmann::json& j, const Summary& s, Json scope) {
  for (const auto& f : summary_fields()) {
    if (f.json != scope) continue;
    if (f.integer) {
      j[f.name] = static_cast<std::uint64_t>(f.get(s));
    } else {
      j[f.name] = f.get(s);
    }
  }
}

}  // namespace

nlohmann::json run_summary_json(const Summary& s, const Config& config) {
  nlohmann::json j;
  j["version"] = version_string;
  j["scheme"] = s.scheme;
  j["window_s"] = {s.window_start_s, s.window_end_s};
  put_fields(j, s, Json::run);
  j["energy_balance"] = {{"absorbed_j", s.energy.absorbed_j},
                         {"flywheel_delta_j", s.energy.flywheel_delta_j},
                         {"generator_j", s.energy.generator_j},
                         {"friction_j", s.energy.friction_j},
                         {"start_torque_j", s.energy.start_torque_j},
                         {"merge_loss_j", s.energy.merge_loss_j},
                         {"residual", s.energy.residual}};
  if (s.generator == GeneratorModel::circuit) {  // docs/model.md §15
    j["energy_balance"]["electrical_j"] = s.energy.electrical_j;
    j["energy_balance"]["copper_loss_j"] = s.energy.copper_loss_j;
  }
  if (s.chain) {  // docs/model.md §16
    j["energy_balance"]["chain_elastic_delta_j"] = s.energy.chain_elastic_delta_j;
    j["energy_balance"]["chain_damping_j"] = s.energy.chain_damping_j;
    j["chain"] = {{"stiffness_n_per_m", s.chain_stiffness_n_per_m},
                  {"damping_n_s_per_m", s.chain_damping_n_s_per_m},
                  {"shaft_stiffness_n_m_per_rad", s.chain_shaft_stiffness_n_m_per_rad},
                  {"shaft_damping_n_m_s_per_rad", s.chain_shaft_damping_n_m_s_per_rad}};
  }
  if (s.cummins) {  // docs/model.md §14
    j["energy_balance"]["hydro_work_j"] = s.energy.hydro_work_j;
    j["energy_balance"]["buoy_kinetic_delta_j"] = s.energy.buoy_kinetic_delta_j;
    j["energy_balance"]["radiated_j"] = s.energy.radiated_j;
    j["energy_balance"]["pto_damper_j"] = s.energy.pto_damper_j;
    j["energy_balance"]["pto_spring_delta_j"] = s.energy.pto_spring_delta_j;
  }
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
  put_fields(j, s, Json::buoy);
  if (s.cummins) put_fields(j, s, Json::cummins);
  if (s.control) {  // docs/model.md §17
    put_fields(j, s, Json::control);
    const ControlDetails& d = s.control_details;
    j["control"] = {{"policy", d.policy},
                    {"reversals", d.reversals},
                    {"ticks", d.ticks},
                    {"mpc_solves", d.mpc_solves},
                    {"mpc_failures", d.mpc_failures},
                    {"mpc_solve_mean_s", d.mpc_solve_mean_s},
                    {"mpc_solve_max_s", d.mpc_solve_max_s},
                    {"violation_force_n", d.violation_force_n},
                    {"violation_force_rate_n_per_s", d.violation_force_rate_n_per_s},
                    {"violation_position_m", d.violation_position_m},
                    {"violation_velocity_m_per_s", d.violation_velocity_m_per_s},
                    {"latch_failures", d.latch_failures},
                    {"unheld_fraction", d.unheld_fraction},
                    {"final_threshold_rpm", d.final_threshold_rpm},
                    {"mean_threshold_rpm", d.mean_threshold_rpm}};
  }
  // docs/model.md §14.5: the radiation fit the run used (order, R^2, errors, met).
  if (s.cummins && config.hydro.radiation != Radiation::none)
    j["radiation_fit"] = radiation_fit_json(config);
  // docs/model.md §18: the hull (not for the paper's sphere, whose output is as before).
  if (config.buoy.shape != hull::Shape::sphere ||
      config.hydro.fk_pressure != hull::FkPressure::axis) {
    const auto h = buoy_hull(config);
    const double s_eq = -s.z_equilibrium_m;
    j["hull"] = {{"shape", hull::shape_name(config.buoy.shape)},
                 {"fk_pressure", hull::fk_pressure_name(config.hydro.fk_pressure)},
                 {"volume_m3", h->total_volume()},
                 {"height_m", h->height()},
                 {"max_radius_m", h->max_radius()},
                 {"mass_kg", buoy_mass(config)},
                 {"displaced_volume_m3", h->submerged_volume(s_eq)},
                 {"waterplane_m2", h->waterplane_area(s_eq)},
                 {"equilibrium_draft_m", h->draft(s.z_equilibrium_m)},
                 {"buoyancy_centre_m", h->buoyancy_centre(s_eq) + s.z_equilibrium_m}};
  }
  return j;
}

std::string buoy_body_text(const Config& c) {
  switch (c.buoy.shape) {
    case hull::Shape::sphere:
      break;
    case hull::Shape::cylinder:
      return fmt::format("cylinder R = {:g} m, H = {:g} m", c.buoy.radius, c.buoy.height);
    case hull::Shape::profile: {
      const auto h = buoy_hull(c);
      return fmt::format("profile ({} points, max r = {:g} m, height {:g} m)",
                         h->points().points.size(), h->max_radius(), h->height());
    }
  }
  return fmt::format("R = {:g} m", c.buoy.radius);
}

std::string summary_to_text(const Summary& s, const Config& c) {
  fmt::memory_buffer o;
  auto out = std::back_inserter(o);
  const char* scheme = s.scheme == "rk4" ? "fixed-step RK4 (the paper's scheme)"
                                         : "adaptive Dormand-Prince 5(4), switching as events";
  fmt::format_to(out, "wavebuoy {} | {} | window {:g}-{:g} s", version_string, scheme,
                 s.window_start_s, s.window_end_s);
  if (c.sim.scheme == Scheme::rk4) fmt::format_to(out, " | dt {:g} s", c.sim.dt);
  // docs/model.md §18: the hull's own dimensions (the sphere's line is as before).
  const std::string body = "buoy " + buoy_body_text(c);
  fmt::format_to(out,
                 "\nwave A = {:g} m, F = {:g} Hz | {}, m = {:g} kg | "
                 "I = {:g} kg m^2, GR = {:g}, L = {:g} RPM\n\n",
                 c.wave.amplitude, c.wave.frequency, body, buoy_mass(c), c.pto.inertia,
                 c.pto.gear_ratio, c.control.threshold_rpm);
  detail::append_run_figures(o, s);
  fmt::format_to(out, "  time coupled / stuck       {:9.1f} % / {:.1f} %\n",
                 100.0 * s.coupled_fraction, 100.0 * s.stuck_fraction);
  fmt::format_to(out, "  time loaded / sliding      {:9.1f} % / {:.1f} %\n",
                 100.0 * s.loaded_fraction, 100.0 * s.sliding_fraction);
  fmt::format_to(out, "  energy-balance residual    {:10.2e}   (docs/model.md §6)\n",
                 s.energy.residual);
  if (s.chain) detail::append_chain_line(o, s);
  fmt::format_to(out, "  static equilibrium         {:10.4f} m above still water\n",
                 s.z_equilibrium_m);
  if (c.buoy.shape != hull::Shape::sphere) {  // docs/model.md §18
    const auto h = buoy_hull(c);
    const double s_eq = -s.z_equilibrium_m;
    fmt::format_to(out,
                   "  hull (docs/model.md §18)   {:10.4f} m draft | volume {:.6g} m^3, displaced "
                   "{:.6g} m^3, waterplane {:.6g} m^2 | FK pressure: {}\n",
                   h->draft(s.z_equilibrium_m), h->total_volume(), h->submerged_volume(s_eq),
                   h->waterplane_area(s_eq), hull::fk_pressure_name(c.hydro.fk_pressure));
  }
  fmt::format_to(out,
                 "\n  bounds (docs/model.md §9): energy flux {:.2f} kW/m, capture-width limit "
                 "{:.2f} kW, Budal {:.2f} kW\n",
                 s.bounds.energy_flux_w_per_m / 1e3, s.bounds.capture_width_bound_w / 1e3,
                 s.bounds.budal_bound_w / 1e3);
  fmt::format_to(out, "  absorbed power / Budal     {:10.1f} %\n", 100.0 * s.absorbed_to_budal);
  if (s.cummins) {  // docs/model.md §14
    fmt::format_to(out,
                   "\n  Cummins (docs/model.md §14): radiated {:.6g} J (mean {:.6g} W), linear PTO "
                   "{:.6g} J (mean {:.6g} W)\n",
                   s.radiated_energy_j, s.mean_radiated_power_w, s.pto_energy_j,
                   s.mean_pto_power_w);
  }
  if (s.control) {  // docs/model.md §17
    const ControlDetails& d = s.control_details;
    if (c.pto.type == PtoKind::linear) {
      fmt::format_to(out,
                     "\n  control (docs/model.md §17): {} | PTO absorbed {:.6g} W, returned {:.6g} "
                     "W | peaks: force {:.6g} N, rate {:.6g} N/s, |z - z_eq| {:.4g} m, |z'| {:.4g} "
                     "m/s\n",
                     d.policy, s.mean_pto_absorbed_power_w, s.mean_pto_returned_power_w,
                     s.peak_pto_force_n, s.peak_pto_force_rate_n_per_s, s.peak_excursion_m,
                     s.peak_speed_m_per_s);
    } else {  // the chain drive (§17.5): the chain only pulls; its force is the tension
      fmt::format_to(out,
                     "\n  control (docs/model.md §17.5): {} | peaks: |z - z_eq| {:.4g} m, |z'| "
                     "{:.4g} m/s\n",
                     d.policy, s.peak_excursion_m, s.peak_speed_m_per_s);
    }
    if (s.latched_fraction > 0.0 || s.declutched_fraction > 0.0 || d.latch_failures > 0) {
      fmt::format_to(out,
                     "  time latched / declutched  {:9.1f} % / {:.1f} % ({} reversals, {} "
                     "latches not held)\n",
                     100.0 * s.latched_fraction, 100.0 * s.declutched_fraction, d.reversals,
                     d.latch_failures);
    }
    if (d.mpc_solves > 0) {
      fmt::format_to(out,
                     "  MPC: {} solves ({} not optimal), {:.3g} ms mean, {:.3g} ms max; largest "
                     "bound excess {:.3g} (relative)\n",
                     d.mpc_solves, d.mpc_failures, 1e3 * d.mpc_solve_mean_s,
                     1e3 * d.mpc_solve_max_s, s.constraint_violation);
    }
  }
  detail::append_run_events(o, s);
  return fmt::to_string(o);
}

}  // namespace wavebuoy
