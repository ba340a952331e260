// Calibration of the prototype's unknown parameters against motion-platform measurements
// (docs/model.md §7), and prediction of held-out experiments. The optimizer sees a problem with
// bounds() and fitness(x), as pagmo's user-defined problems do.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "wavebuoy/config/config.hpp"

namespace wavebuoy {

// One bench experiment: platform amplitude and frequency, flywheel inertia, and what was measured.
struct Experiment {
  std::string name;
  double amplitude_m = 0.0;
  double frequency_hz = 0.0;
  double inertia_kgm2 = 0.0;
  std::optional<double> mean_power_w;
  std::optional<double> mean_rpm;
  int line = 0;  // in the file it was read from
};

// CSV with a header line naming name, amplitude_m, frequency_hz, inertia_kgm2, mean_power_w,
// mean_rpm (any order; '#' lines are comments; an empty cell = not measured; a UTF-8 BOM is
// skipped). Throws ConfigError with file:line:column for bad content, and "LABEL PATH: ..." for a
// directory or an unreadable file (read_text_input; `label` names the option).
std::vector<Experiment> read_experiments(const std::string& path, const std::string& label = "");
std::vector<Experiment> parse_experiments(std::string_view csv, const std::string& origin);
// The paper's measurements (data/prototype_measurements.csv, compiled in).
std::vector<Experiment> paper_experiments();
const char* paper_experiments_csv();

// A fitted parameter: a real config key, or "transmission" = G = n GR / r (fitted through
// pto.gear_ratio with n and r kept). Bounds are in the key's units.
struct FitParameter {
  std::string key;
  double lower = 0.0;
  double upper = 0.0;
};
// "transmission,generator.power_constant=5:50,pto.friction": defaults bounds where not given.
// `label` names the list in error messages (the program passes "--fit").
std::vector<FitParameter> parse_fit_list(std::string_view list, std::string_view label = "fit");
void apply_parameter(Config& config, const std::string& key, double value);
double read_parameter(const Config& config, const std::string& key);

// The prototype's set-up on top of the defaults, as --set assignments: double chain loop n = 4,
// motion rectifier, load on the up-stroke only (the relay used RPM and platform position), and a
// light drivetrain (start torque 0.05 N m, friction 0.01 N m s: the paper reports that the
// electrical load torque is much greater than the mechanical friction; its Table 1 values are the
// simulation's, not the prototype's).
const std::vector<std::string>& prototype_overrides();
Config prototype_config();

// What the model predicts for one experiment: mean power and RPM over the steady state (cycles
// 10 to 20 of the platform motion).
struct Prediction {
  double mean_power_w = 0.0;
  double mean_rpm = 0.0;
  double peak_tension_n = 0.0;
};
Prediction predict(const Config& base, const Experiment& experiment);
// The configuration of an experiment's run (platform, inertia, duration and window set).
Config experiment_config(const Config& base, const Experiment& experiment);

// Least-squares problem: relative residuals (predicted - measured) / measured of every measured
// quantity of every experiment, over the parameters mapped to [0, 1] (log scale for positive
// bounds).
class CalibrationProblem {
 public:
  CalibrationProblem(Config base, std::vector<Experiment> experiments,
                     std::vector<FitParameter> parameters);
  [[nodiscard]] std::pair<std::vector<double>, std::vector<double>> bounds() const;
  [[nodiscard]] std::vector<double> fitness(const std::vector<double>& x) const;  // {cost}
  [[nodiscard]] std::vector<double> residuals(const std::vector<double>& x) const;
  [[nodiscard]] Config configure(const std::vector<double>& x) const;
  [[nodiscard]] std::vector<double> to_unit(const std::vector<double>& values) const;
  [[nodiscard]] std::vector<double> from_unit(const std::vector<double>& x) const;
  [[nodiscard]] std::size_t residual_count() const;
  [[nodiscard]] const std::vector<FitParameter>& parameters() const { return parameters_; }
  [[nodiscard]] const std::vector<Experiment>& experiments() const { return experiments_; }

 private:
  Config base_;
  std::vector<Experiment> experiments_;
  std::vector<FitParameter> parameters_;
};

struct CalibrationResult {
  std::vector<FitParameter> parameters;
  std::vector<double> values;           // fitted, in the keys' units
  std::vector<Prediction> predictions;  // per experiment, at the fit
  std::vector<double> residuals;        // relative, in the order of CalibrationProblem
  double cost = 0.0;                    // sum of squared relative residuals
  std::size_t evaluations = 0;
  std::vector<double> singular_values;  // of the residual Jacobian in unit coordinates
  bool identifiable = true;
  std::string identifiability_note;  // why not, when not
  Config config;                     // the calibrated configuration
};

// The optimizer's budget: deterministic starts (the centre, then Halton points; at most 5) and
// the evaluations per start.
struct CalibrationBudget {
  int starts = 5;
  int evaluations_per_start = 300;
};

// NLopt BOBYQA from several deterministic starts within the bounds, then the Jacobian's singular
// values for identifiability (fewer residuals than parameters, or a condition number above 1e6).
CalibrationResult calibrate(const Config& base, const std::vector<Experiment>& experiments,
                            const std::vector<FitParameter>& parameters,
                            const CalibrationBudget& budget = {});

// `validate`: calibrate G (= n GR / r) and K_P on the first experiment, predict every experiment
// with the fit. Throws ConfigError for fewer than 2 experiments.
struct Validation {
  std::vector<Experiment> experiments;
  std::vector<FitParameter> parameters;
  CalibrationResult fit;
  std::vector<Prediction> predictions;  // one per experiment
  nlohmann::json json;  // `validate --json`: calibrated_on, calibration, experiments, ratios
};
Validation validate_prototype(const Config& base, std::vector<Experiment> experiments);

nlohmann::json calibration_to_json(const CalibrationResult& result,
                                   const std::vector<Experiment>& experiments);

// ---------------------------------------------------------------------------------------------
// `validate --splits` (docs/model.md §15): every split of the experiments into fitted and held-out
// ones (fit on one, predict the others; fit on all but one, predict it), for every generator
// model and bench downstroke mode, with the held-out errors and the plausibility of each fit.

// A model of the prototype: the generator law and the downstroke (rectifier "both": the platform
// drives the shaft on the down-stroke too; "single": the down-stroke free-wheels, the chain pulled
// back by the spool spring only), and the parameters fitted.
struct PrototypeModel {
  std::string name;  // "paper/both", "circuit/single", ...
  GeneratorModel generator = GeneratorModel::paper;
  Rectifier downstroke = Rectifier::both;
  bool chain = false;  // docs/model.md §16: a compliant chain (chain_shaft_stiffness fitted)
  std::vector<FitParameter> parameters;
};
// paper: transmission and generator.power_constant (today's validate); circuit: transmission,
// circuit_efficiency and circuit_corner_rpm, with the low-speed torque constant k_e^2/(R_w + R_L)
// held at the base's generator.back_torque (so the circuit contains the paper's law as
// corner -> infinity). Each with both downstroke modes, with the rigid chain and with the compliant
// chain of docs/model.md §16 (the pseudo-parameter chain_shaft_stiffness, k_c / G^2 in 0.5-500
// N m/rad, at a damping ratio of 0.1 against the shaft's inertia).
std::vector<PrototypeModel> prototype_models();
// The base configuration of a model: the generator law and rectifier set (a paper base becomes a
// circuit with C_gen = k_e^2/(R_w + R_L), the eq. 10 efficiency as R_L/(R_w + R_L) (at most 1)
// and a corner of 400 RPM).
Config model_config(const Config& base, const PrototypeModel& model);

struct SplitResult {
  std::string model;
  std::vector<std::size_t> fitted, held_out;  // indices into the experiments
  CalibrationResult fit;
  std::vector<Prediction> predictions;  // every experiment
  // Derived from the fit: G [rad/m], the generator efficiency, the circuit's corner [RPM] (inf for
  // paper), its winding resistance [ohm] (paper: 0).
  double G = 0.0, efficiency = 0.0, corner_rpm = 0.0, winding_resistance = 0.0;
  double chain_shaft_stiffness = 0.0;  // docs/model.md §16: k_c / G^2 [N m/rad] (0 = rigid)
  std::vector<std::string> flags;      // implausible fits and non-identifiability
};
struct SplitTable {
  std::vector<Experiment> experiments;
  std::vector<PrototypeModel> models;
  std::vector<SplitResult> splits;  // model-major, 2 n splits per model for n experiments
  nlohmann::json json;
};
// Throws ConfigError for fewer than 2 experiments.
SplitTable validate_splits(const Config& base, std::vector<Experiment> experiments,
                           const CalibrationBudget& budget = {});

}  // namespace wavebuoy
