// Design optimization over the SimulationProblem (problem.hpp): the paper's brute-force grid, a
// global derivative-free NLopt method followed by a local polish, and a Pareto front of two
// outputs (pagmo's NSGA-II).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "wavebuoy/study/problem.hpp"

namespace wavebuoy {

// The largest simulation budget of the NLopt route (each evaluation keeps its figures in the
// history: about 1 KiB each, so 1 GiB at the limit).
inline constexpr std::size_t kMaxOptimizeEvaluations = 1000000;

struct OptimizeOptions {
  std::string method = "nlopt";       // "grid" (every parameter needs a step) or "nlopt"
  std::string global = "direct-l";    // NLopt global stage: "direct-l", "crs2" or "none"
  std::string local = "auto";         // "bobyqa", "neldermead", "cobyla", "none"; auto: bobyqa, or
                                      // cobyla when there are constraints
  std::size_t max_evaluations = 500;  // simulations (nlopt); the grid runs all its points
  double global_share = 0.8;          // of max_evaluations spent in the global stage, in [0, 1]
                                      // (ConfigError otherwise; NaN included)
  std::uint64_t seed = 1;             // crs2's random start (deterministic)
  unsigned threads = 0;               // grid: 0 = all cores
  // nlopt: designs evaluated first (part of the budget); the local stage starts from the best
  // design found, so the result is never worse than these (a warm start from a known optimum).
  std::vector<std::vector<double>> initial;
  // Called with (done, total) from the calling thread; returning false stops a grid early.
  std::function<bool(std::size_t, std::size_t)> progress;
};

struct OptimizeStage {
  std::string name;  // e.g. "DIRECT-L", "BOBYQA", "grid"
  std::size_t evaluations = 0;
  double best_objective = 0.0;
};

struct OptimizeResult {
  std::string method;
  Evaluation best;              // best feasible design (or, if none is, the least violating one)
  bool feasible = false;        // whether any evaluated design satisfied every constraint
  std::size_t evaluations = 0;  // simulations (designs evaluated; repeats are not counted)
  double wall_s = 0.0;
  unsigned threads = 1;
  std::vector<OptimizeStage> stages;
  std::vector<Evaluation> history;  // every evaluated design, in evaluation order
  // Designs whose configuration or run was refused (Evaluation::valid false): infeasible,
  // counted here, the first one's message kept. ConfigError if every design is invalid.
  std::size_t invalid = 0;
  std::string first_invalid;
};

// Throws ConfigError for bad options (a grid parameter without a step, an unknown method).
OptimizeResult optimize(const SimulationProblem& problem, const OptimizeOptions& options);

// `optimize --json`: {method, best (dotted key -> value), objective, feasible, constraints,
// summary (the `simulate --json` summary of the best design), evaluations, wall_s, stages}.
nlohmann::json optimize_to_json(const OptimizeResult& result, const SimulationProblem& problem);
std::string optimize_to_text(const OptimizeResult& result, const SimulationProblem& problem);
// Every evaluated design as CSV: the parameters, objective, feasible, then the summary columns.
std::string history_to_csv(const OptimizeResult& result, const SimulationProblem& problem);

// ---- Pareto front of two outputs (pagmo NSGA-II) ----
struct ParetoOptions {
  std::vector<Objective> objectives;  // two; default: max mean power, min peak tension
  std::size_t population = 48;        // a multiple of 4, >= 8 (NSGA-II)
  std::size_t generations = 40;
  std::uint64_t seed = 1;
  unsigned threads = 0;  // batch fitness evaluation; the front is the same for any count
};

struct ParetoResult {
  std::vector<Objective> objectives;
  std::vector<Evaluation> front;  // the non-dominated designs, by the first objective's value
  std::vector<double> second;     // the second objective's value of each front design
  std::size_t evaluations = 0;
  std::size_t invalid = 0;  // distinct invalid designs met (kept off the front)
  std::string first_invalid;
  double wall_s = 0.0;
  unsigned threads = 1;
};

// The objectives come from `options` (the problem's own objective must be computable, e.g. the
// first of them); the problem's constraints keep infeasible designs off the front (NSGA-II sees
// them pushed behind every feasible design).
ParetoResult pareto_front(const SimulationProblem& problem, const ParetoOptions& options);
nlohmann::json pareto_to_json(const ParetoResult& result, const SimulationProblem& problem);
std::string pareto_to_csv(const ParetoResult& result, const SimulationProblem& problem);

}  // namespace wavebuoy
