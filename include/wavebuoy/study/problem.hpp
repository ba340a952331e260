// The design problem that sweeps, grids, NLopt, pagmo and MPI runs all evaluate: design variables
// are numeric config keys, the objective and constraints are named outputs of a run (pagmo's
// user-defined-problem shape: bounds() and fitness(x)).
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/errors.hpp"
#include "wavebuoy/run/inputs.hpp"
#include "wavebuoy/run/simulate.hpp"

namespace wavebuoy {

// What one evaluation of a design gives: the summary of its run, plus outputs that the evaluator
// adds (an annual-energy evaluator adds "annual_energy_kwh", say).
struct Figures {
  Summary summary;
  bool has_summary = true;
  std::vector<std::pair<std::string, double>> extra;
  // The value of a named output (extra first, then the summary). Throws ConfigError if unknown.
  [[nodiscard]] double value(std::string_view name) const;
};
// Config -> figures. The default runs simulate().
using DesignEvaluator = std::function<Figures(const Config&)>;
DesignEvaluator simulate_evaluator();

// "a:b:c" -> {"a", "b", "c"} (views into text).
std::vector<std::string_view> split_spec(std::string_view text, char sep);
// A finite number in a command-line spec; ConfigError at `where` (naming `key` and the form
// `expected`) otherwise.
double parse_spec_number(std::string_view text, const SourceLocation& where, const std::string& key,
                         const char* expected);

// A design variable: "pto.inertia=0.05:0.5" (bounds) or "pto.inertia=0.05:0.5:0.01" (bounds and
// the step of a grid search).
struct DesignParameter {
  std::string key;
  double lower = 0.0, upper = 0.0;
  double step = 0.0;  // 0: none given
  std::string spec;
  std::string origin;  // where it was given, for messages: "--param pto.inertia=0.05:0.5"
};
DesignParameter parse_parameter(std::string_view spec, std::string_view label = "param");

// What to optimize: "mean_power" (maximised), "max:OUTPUT" or "min:OUTPUT".
struct Objective {
  std::string output = "mean_electrical_power_w";
  bool maximize = true;
  std::vector<std::string> extra_names;  // outputs a custom evaluator provides (for checking)
};
Objective parse_objective(std::string_view spec, const std::vector<std::string>& extra = {},
                          std::string_view label = "objective");

// An inequality on an output: "peak_tension<=3000" or "mean_rpm>=60".
struct Constraint {
  std::string output;
  bool at_most = true;
  double bound = 0.0;
  std::string spec;
  // g <= 0 when satisfied (pagmo's convention), scaled by max(1, |bound|).
  [[nodiscard]] double g(double value) const;
};
Constraint parse_constraint(std::string_view spec, const std::vector<std::string>& extra = {},
                            std::string_view label = "constraint");

// One evaluated design.
struct Evaluation {
  std::vector<double> x;
  Figures figures;
  double objective = 0.0;  // the output's value (not negated)
  std::vector<double> g;   // one per constraint, <= 0 when satisfied
  bool feasible = true;
  double violation = 0.0;  // sum of max(0, g)
  // An invalid design: its configuration is refused (a ConfigError: a buoy too heavy to float,
  // say) or its run refuses it. It is infeasible (every g = 1, objective NaN), worse than every
  // valid design, and counted by the optimizers; `invalid` is the message, naming the case.
  bool valid = true;
  std::string invalid;
};
// The number of invalid designs among `history`, and the first one's message ("" if none).
std::size_t count_invalid(const std::vector<Evaluation>& history, std::string* first = nullptr);

class SimulationProblem {
 public:
  // Bounds default to none (a sweep gives its grid instead).
  SimulationProblem(Config base, std::vector<std::string> keys, std::vector<double> lower = {},
                    std::vector<double> upper = {});
  SimulationProblem(Config base, const std::vector<DesignParameter>& parameters,
                    Objective objective = {}, std::vector<Constraint> constraints = {},
                    DesignEvaluator evaluator = {});

  [[nodiscard]] std::pair<std::vector<double>, std::vector<double>> bounds() const;
  // pagmo's convention: {f} to minimise (the objective, negated if maximised), then the
  // constraints g_i (<= 0 feasible).
  [[nodiscard]] std::vector<double> fitness(const std::vector<double>& x) const;
  [[nodiscard]] std::size_t nobj() const { return 1; }
  [[nodiscard]] std::size_t nic() const { return constraints_.size(); }

  [[nodiscard]] Config configure(const std::vector<double>& x) const;
  [[nodiscard]] Summary evaluate(const std::vector<double>& x) const;  // the run's summary
  [[nodiscard]] Evaluation evaluate_design(const std::vector<double>& x) const;
  // Several designs: with the default evaluator, fixed-step runs go four at a time through the
  // SIMD batch (batch.hpp), with the same results as evaluate_design one by one.
  [[nodiscard]] std::vector<Evaluation> evaluate_designs(
      const std::vector<std::vector<double>>& xs) const;
  // The objective and constraints of given figures (for designs evaluated elsewhere).
  [[nodiscard]] Evaluation score(std::vector<double> x, Figures figures) const;

  // The case's key values, "pto.inertia=0.1 pto.gear_ratio=2" (for messages).
  [[nodiscard]] std::string describe(const std::vector<double>& x) const;

  [[nodiscard]] const std::vector<std::string>& keys() const { return keys_; }
  [[nodiscard]] const Config& base() const { return base_; }
  [[nodiscard]] const Objective& objective() const { return objective_; }
  [[nodiscard]] const std::vector<Constraint>& constraints() const { return constraints_; }
  [[nodiscard]] const std::vector<DesignParameter>& parameters() const { return parameters_; }

 private:
  [[nodiscard]] Evaluation evaluate_one(const std::vector<double>& x) const;
  // The evaluation of a design whose configuration or run was refused with `e`.
  [[nodiscard]] Evaluation invalid_design(const std::vector<double>& x, const ConfigError& e) const;
  // A NumericalError of case x, its message prefixed with "case <key values>: ".
  [[nodiscard]] NumericalError case_error(const std::vector<double>& x,
                                          const NumericalError& e) const;
  Config base_;
  std::vector<std::string> keys_;
  std::vector<double> lower_, upper_;
  std::vector<DesignParameter> parameters_;
  Objective objective_;
  std::vector<Constraint> constraints_;
  DesignEvaluator evaluator_;
  bool simulates_ = true;  // the evaluator is simulate()
  // The seas of the problem's designs, loaded once and shared by every copy of the problem.
  std::shared_ptr<SeaCache> seas_;
};

// How the caller names the specs in error messages (the program: "--param", "--constraint").
struct SpecLabels {
  std::string_view parameter = "param", constraint = "constraint";
};
// The problem of the command line and the Python package: parameter specs, an objective, and
// constraint specs (parsed with the functions above).
// `evaluator` (default: simulate) may add outputs, named in `extra`.
SimulationProblem make_design_problem(const Config& base, const std::vector<std::string>& params,
                                      const Objective& objective,
                                      const std::vector<std::string>& constraints,
                                      DesignEvaluator evaluator = {},
                                      const std::vector<std::string>& extra = {},
                                      const SpecLabels& labels = {});

}  // namespace wavebuoy
