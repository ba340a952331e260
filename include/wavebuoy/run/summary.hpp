// The summary of a run (docs/model.md §6, §9) and its one field list: every scalar output is named
// once, in summary_outputs(), which the JSON writers, the sweep's columns, the optimizers'
// objectives and constraints and the Python package all read.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "wavebuoy/model/types.hpp"

namespace wavebuoy {

struct Config;

// docs/model.md §9: physical bounds for a regular wave (deep-water formulas unless depth > 0, where
// the group velocity of finite depth is used).
struct PhysicalBounds {
  double energy_flux_w_per_m = 0.0;    // J
  double wavelength_m = 0.0;           // lambda
  double capture_width_bound_w = 0.0;  // J lambda / (2 pi)
  double budal_bound_w = 0.0;          // pi rho g H V / (4 T)
};

// docs/model.md §6: the energy balance over the averaging window.
struct EnergyBalance {
  double absorbed_j = 0.0;        // int (T - T0) z' dt (+ impulsive work of merges)
  double flywheel_delta_j = 0.0;  // change of 1/2 I omega^2
  double generator_j = 0.0;       // int c C_gen omega^2 dt
  double friction_j = 0.0;        // int beta omega^2 dt
  double start_torque_j = 0.0;    // int T_start omega dt
  double merge_loss_j = 0.0;      // kinetic energy lost in plastic merges
  double residual = 0.0;          // (absorbed - sum of the others) / |absorbed|
  // docs/model.md §15, circuit generator: generator_j split into the electrical output int I^2 R_L
  // dt and the copper loss int I^2 R_w dt, which enter the balance (JSON: circuit runs only).
  double electrical_j = 0.0;
  double copper_loss_j = 0.0;
  // docs/model.md §14, runs of the Cummins dynamics only (Summary::cummins): the balance of the
  // buoy's motion, whose residual is then the reported one: hydro_work = buoy_kinetic_delta +
  // radiated + pto_damper + pto_spring_delta + flywheel_delta + generator + friction +
  // start_torque + merge_loss.
  double hydro_work_j = 0.0;          // int F z' dt: the memoryless forces (F of §3, mg, T0)
  double buoy_kinetic_delta_j = 0.0;  // change of 1/2 (m + A_inf) z'^2
  double radiated_j = 0.0;            // int F_mem z' dt
  double pto_damper_j = 0.0;          // int c z'^2 dt (linear PTO)
  double pto_spring_delta_j = 0.0;    // change of 1/2 k (z - z_eq)^2 (linear PTO)
  // docs/model.md §16, compliant chain only (Summary::chain): they enter the balance.
  double chain_elastic_delta_j = 0.0;  // change of 1/2 k_c delta^2
  double chain_damping_j = 0.0;        // int c_c delta'^2 dt
};

// docs/model.md §17: what a controlled run reports besides the columns of Summary (JSON: the
// "control" object, only for a run with Summary::control).
struct ControlDetails {
  std::string policy;           // control.policy as run ("passive" for a linear PTO's default)
  std::uint64_t reversals = 0;  // sign changes of z' that started a latch or a declutch
  std::uint64_t ticks = 0;      // discrete-time controller updates
  std::uint64_t mpc_solves = 0, mpc_failures = 0;  // MPC: QP solves, and those not optimal
  double mpc_solve_mean_s = 0.0, mpc_solve_max_s = 0.0;
  // MPC: the largest excess over each bound in the window (0: held).
  double violation_force_n = 0.0, violation_force_rate_n_per_s = 0.0;
  double violation_position_m = 0.0, violation_velocity_m_per_s = 0.0;
  // docs/model.md §17.5, the chain drive: latches the brake could not hold (the chain went slack
  // and the buoy fell free), the time it was not held, the mppt's last threshold.
  std::uint64_t latch_failures = 0;
  double unheld_fraction = 0.0;
  double final_threshold_rpm = 0.0;
  // mppt: the time average of the threshold over the window (the threshold for the others).
  double mean_threshold_rpm = 0.0;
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
  // Electrical output over the generator's shaft input implied by eq. 10: (60/2 pi)^2/(K_P C_gen)
  // (docs/model.md §6; validation refuses a configuration where it exceeds 1).
  double generator_efficiency = 0.0;
  // docs/model.md §14: the outputs of the Cummins dynamics (radiation, a linear PTO, the hydro
  // variants); written to JSON only when `cummins` (a run with any of them).
  bool cummins = false;
  double radiated_energy_j = 0.0;  // int F_mem z' dt over the window
  double mean_radiated_power_w = 0.0;
  double pto_energy_j = 0.0;  // int c z'^2 dt (linear PTO; 0 for the chain)
  double mean_pto_power_w = 0.0;
  std::size_t steps = 0, rhs_evaluations = 0;
  std::array<std::uint64_t, event_kind_count> events{};
  // docs/model.md §15: the generator law (circuit: generator_efficiency = R_L / (R_w + R_L)).
  GeneratorModel generator = GeneratorModel::paper;
  // docs/model.md §16: a compliant chain (written to JSON only then): its constants on the chain
  // side and on the generator shaft (k_c / G^2, c_c / G^2), and the peak stretch in the window.
  bool chain = false;
  double chain_stiffness_n_per_m = 0.0, chain_damping_n_s_per_m = 0.0;
  double chain_shaft_stiffness_n_m_per_rad = 0.0, chain_shaft_damping_n_m_s_per_rad = 0.0;
  // docs/model.md §17: a run of the linear PTO or of one of §17's policies (its fields written to
  // JSON only then). The linear PTO's power splits into P+ (absorbed) and P- (sent back into the
  // sea, >= 0); its mean_electrical_power_w is eta P+ - P-/eta (control.efficiency).
  bool control = false;
  double mean_pto_absorbed_power_w = 0.0, mean_pto_returned_power_w = 0.0;
  double peak_pto_force_n = 0.0;             // |F_pto| (linear PTO)
  double peak_pto_force_rate_n_per_s = 0.0;  // |dF_pto/dt| (linear PTO)
  double peak_excursion_m = 0.0;             // |z - z_eq|
  double peak_speed_m_per_s = 0.0;           // |z'|
  double latched_fraction = 0.0;             // time held by a latch
  double declutched_fraction = 0.0;          // time declutched
  double constraint_violation = 0.0;         // MPC: the largest excess over a bound, relative to it
  ControlDetails control_details;
};

// A scalar output of a run's summary.
struct SummaryOutput {
  const char* name;  // e.g. "peak_tension_n"
  const char* unit;  // e.g. "N"
  double (*get)(const Summary&);
  // Where it appears besides the sweep columns: every run's JSON (simulate and bench), or the
  // buoy's only (simulate --json: the wave bounds, equilibrium, stuck and sliding time).
  // cummins: the buoy's, only for a run of the Cummins dynamics (Summary::cummins; docs/model.md
  // §14), so that the paper's runs keep their bytes.
  // control: only for a controlled run (Summary::control; docs/model.md §17).
  enum class Json : std::uint8_t { run, buoy, cummins, control } json = Json::run;
  bool integer = false;  // written to JSON as a whole number (steps, counts)
  bool column = true;    // a column of a sweep's CSV (and an objective or constraint)
};
// Every scalar output: the sweep columns in their order, then the JSON-only ones.
const std::vector<SummaryOutput>& summary_fields();
// The sweep columns (the `column` fields of summary_fields(), in order).
const std::vector<SummaryOutput>& summary_outputs();
// Looks an output up by its name or a short alias ("mean_power", "peak_tension", "power"):
// nullptr if there is none.
const SummaryOutput* find_summary_output(std::string_view name);

// docs/model.md §6: every output of summary_fields() is a finite number. Throws NumericalError
// naming the outputs that are not, the time `t` and the state (`state()`, the caller's description
// of it, only formed on failure) otherwise. Every run (simulate, the batch, run_bench) ends with
// this check.
[[noreturn]] void throw_non_finite_summary(const Summary& summary, double t,
                                           std::string_view state);
[[nodiscard]] bool summary_is_finite(const Summary& summary);
template <class StateText>
void check_summary_finite(const Summary& summary, double t, StateText&& state) {
  if (!summary_is_finite(summary)) throw_non_finite_summary(summary, t, state());
}

// The keys every run's JSON summary has (means, peaks, fractions, energy balance, events, steps,
// `config`, `version`); summary_to_json and bench_summary_to_json add their own.
nlohmann::json run_summary_json(const Summary& summary, const Config& config);
// The `--json` summary: one object with the docs/model.md §6 outputs, bounds, `config`, `version`.
nlohmann::json summary_to_json(const Summary& summary, const Config& config);
// A short readable report.
std::string summary_to_text(const Summary& summary, const Config& config);
// docs/model.md §18: the buoy's body in words for the text headers (summary, matrix, AEP):
// "R = 0.5 m" for the sphere, "cylinder R = 0.5 m, H = 1 m", "profile (5 points, max r = 0.6 m,
// height 1 m)".
std::string buoy_body_text(const Config& config);

}  // namespace wavebuoy
