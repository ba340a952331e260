// One run of the buoy model (MODEL.md §5) and its outputs (MODEL.md §6, §9).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/model/buoy_system.hpp"

namespace wavebuoy {

// MODEL.md §9: physical bounds for a regular wave (deep-water formulas unless depth > 0, where
// the group velocity of finite depth is used).
struct PhysicalBounds {
  double energy_flux_w_per_m = 0.0;    // J
  double wavelength_m = 0.0;           // lambda
  double capture_width_bound_w = 0.0;  // J lambda / (2 pi)
  double budal_bound_w = 0.0;          // pi rho g H V / (4 T)
};
PhysicalBounds regular_wave_bounds(const Config& config);

// MODEL.md §6: the energy balance over the averaging window.
struct EnergyBalance {
  double absorbed_j = 0.0;        // int (T - T0) z' dt (+ impulsive work of merges)
  double flywheel_delta_j = 0.0;  // change of 1/2 I omega^2
  double generator_j = 0.0;       // int c C_gen omega^2 dt
  double friction_j = 0.0;        // int beta omega^2 dt
  double start_torque_j = 0.0;    // int T_start omega dt
  double merge_loss_j = 0.0;      // kinetic energy lost in plastic merges
  double residual = 0.0;          // (absorbed - sum of the others) / |absorbed|
};

struct Summary {
  std::string scheme;
  double window_start_s = 0.0, window_end_s = 0.0;
  double mean_electrical_power_w = 0.0;
  double electrical_energy_j = 0.0;
  double mean_generator_input_w = 0.0;
  double absorbed_energy_j = 0.0;
  double mean_absorbed_power_w = 0.0;
  double peak_tension_n = 0.0;
  double mean_tension_n = 0.0;
  double mean_rpm = 0.0;
  double peak_rpm = 0.0;
  double coupled_fraction = 0.0;
  double stuck_fraction = 0.0;
  double loaded_fraction = 0.0;  // time-average of c (c* while sliding)
  double sliding_fraction = 0.0;
  double peak_reynolds = 0.0;  // rho |z'| 2R / mu
  double z_equilibrium_m = 0.0;
  EnergyBalance energy;
  PhysicalBounds bounds;
  double absorbed_to_budal = 0.0;  // mean absorbed power / Budal bound
  std::size_t steps = 0, rhs_evaluations = 0;
  std::array<std::uint64_t, event_kind_count> events{};
};

// Time series of MODEL.md §6 on the output grid.
struct TimeSeries {
  std::vector<double> t, eta, z, zdot, omega, rpm, tension, power, load;
  std::vector<Mode> mode;
  [[nodiscard]] std::size_t size() const { return t.size(); }
  void reserve(std::size_t n);
  void push(const Sample& s);
};

struct RunOptions {
  bool record_timeseries = false;
};

struct Result {
  Summary summary;
  TimeSeries series;
};

// Runs the configuration (which must be valid: use ConfigBuilder). Throws NumericalError.
Result simulate(const Config& config, const RunOptions& options = {});

// The keys every run's JSON summary has (means, peaks, fractions, energy balance, events, steps,
// `config`, `version`); summary_to_json and bench_summary_to_json add their own.
nlohmann::json run_summary_json(const Summary& summary, const Config& config);
// The `--json` summary: one object with the MODEL.md §6 outputs, bounds, `config`, `version`.
nlohmann::json summary_to_json(const Summary& summary, const Config& config);
// A short readable report.
std::string summary_to_text(const Summary& summary, const Config& config);

}  // namespace wavebuoy
