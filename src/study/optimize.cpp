// Design optimization: grid, NLopt global + local polish, pagmo NSGA-II Pareto fronts.
#include "wavebuoy/study/optimize.hpp"

#include <fmt/format.h>
#include <nlopt.hpp>
#include <pagmo/algorithms/nsga2.hpp>
#include <pagmo/batch_evaluators/thread_bfe.hpp>
#include <pagmo/bfe.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/utils/multi_objective.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <map>
#include <memory>
#include <mutex>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/study/engine.hpp"
#include "wavebuoy/study/sweep.hpp"

namespace wavebuoy {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Is a better than b? Feasible beats infeasible; among feasible the objective decides, among
// infeasible the smaller violation; an invalid design (its configuration refused) is worse than
// every valid one. Ties keep the earlier design (strict comparison).
bool better(const Evaluation& a, const Evaluation& b, bool maximize) {
  if (a.valid != b.valid) return a.valid;
  if (a.feasible != b.feasible) return a.feasible;
  if (!a.feasible) return a.violation < b.violation;
  return maximize ? a.objective > b.objective : a.objective < b.objective;
}

OptimizeResult run_grid(const SimulationProblem& problem, const OptimizeOptions& opt) {
  Grid grid;
  for (const auto& p : problem.parameters()) {
    if (!(p.step > 0.0)) {
      throw ConfigError(SourceLocation{p.origin.empty() ? p.spec : p.origin}, p.key,
                        "the grid method needs a step: KEY=LO:HI:STEP");
    }
    grid.axes.push_back(Axis::range(p.key, p.lower, p.upper, p.step, p.spec));
  }
  const std::size_t n = grid.size();
  if (n > kMaxOptimizeEvaluations) {
    throw ConfigError(SourceLocation{problem.parameters().front().origin}, "",
                      fmt::format("the grid has {} points, above the limit of {} evaluations "
                                  "(each keeps its figures in the history)",
                                  n, kMaxOptimizeEvaluations));
  }
  // (A point whose configuration is refused is an invalid design: infeasible, counted.)
  OptimizeResult r;
  r.method = "grid";
  r.threads = effective_threads(opt.threads, n);
  EngineHooks hooks;
  if (opt.progress) {
    std::size_t done = 0;
    hooks.on_chunk = [&, done](std::size_t, std::size_t count) mutable {
      done += count;
      return opt.progress(done, n);
    };
  }
  if (!evaluate_parallel(
          problem, n, [&](std::size_t i) { return grid.point(i); }, opt.threads, r.history,
          hooks)) {
    throw Interrupted("the grid search was interrupted");
  }
  r.evaluations = n;
  r.best = r.history.front();
  for (const auto& e : r.history) {
    if (better(e, r.best, problem.objective().maximize)) r.best = e;
  }
  r.stages.push_back({"grid", n, r.best.objective});
  return r;
}

// The NLopt route: one cache of evaluated designs shared by the stages, so a design asked twice
// is simulated once and the budget counts simulations.
class NloptRun {
 public:
  NloptRun(const SimulationProblem& problem, std::size_t budget)
      : problem_(problem), budget_(budget) {}

  const Evaluation& at(const std::vector<double>& x) {
    const auto it = cache_.find(x);
    if (it != cache_.end()) return history_[it->second];
    history_.push_back(problem_.evaluate_design(x));
    cache_.emplace(x, history_.size() - 1);
    const Evaluation& e = history_.back();
    if (best_ < 0 || better(e, history_[static_cast<std::size_t>(best_)], maximize())) {
      best_ = static_cast<long>(history_.size() - 1);
    }
    return e;
  }
  // The minimised value: the objective (negated when maximised), plus a penalty that makes any
  // infeasible design worse than the first design's |objective| scale.
  // An invalid design has no objective: it gets a finite value behind every valid design seen
  // so far (the worst penalised value plus the scale), so that the methods move away from it.
  double penalized(const std::vector<double>& x) {
    const Evaluation& e = at(x);
    if (!e.valid) return worst_ + std::max(scale_, 10.0);
    const double f = maximize() ? -e.objective : e.objective;
    if (scale_ <= 0.0) scale_ = 10.0 * std::max(1.0, std::abs(e.objective));
    const double p = f + scale_ * e.violation;
    if (!seen_valid_ || p > worst_) worst_ = p;
    seen_valid_ = true;
    return p;
  }
  [[nodiscard]] bool maximize() const { return problem_.objective().maximize; }
  [[nodiscard]] std::size_t used() const { return history_.size(); }
  [[nodiscard]] std::size_t budget() const { return budget_; }
  [[nodiscard]] const Evaluation& best() const { return history_[static_cast<std::size_t>(best_)]; }
  std::vector<Evaluation>& history() { return history_; }
  [[nodiscard]] const SimulationProblem& problem() const { return problem_; }

 private:
  const SimulationProblem& problem_;
  std::size_t budget_;
  std::map<std::vector<double>, std::size_t> cache_;
  std::vector<Evaluation> history_;
  long best_ = -1;
  double scale_ = 0.0;
  double worst_ = 0.0;  // the largest penalised value of a valid design
  bool seen_valid_ = false;
};

struct StageData {
  NloptRun* run;
  std::size_t limit;  // stop when run->used() reaches it
  nlopt::opt* opt;
  std::size_t constraint = 0;
  // An exception of an evaluation (a numerical failure of a case, Interrupted): NLopt's C++
  // wrapper would turn it into "nlopt failure", so it is kept here and rethrown after the stage.
  std::exception_ptr failure;
};

// Runs f; an exception stops the stage and is kept (the value returned then is not used).
template <class F>
double guarded(StageData* d, F f) {
  if (d->failure) return HUGE_VAL;
  try {
    if (stop_requested()) throw Interrupted("the optimization was interrupted");
    return f();
  } catch (...) {
    d->failure = std::current_exception();
    d->opt->force_stop();
    return HUGE_VAL;
  }
}

double objective_cb(const std::vector<double>& x, std::vector<double>& grad, void* data) {
  auto* d = static_cast<StageData*>(data);
  (void)grad;  // derivative-free algorithms only
  if (d->run->used() >= d->limit) d->opt->force_stop();
  return guarded(d, [&] { return d->run->penalized(x); });
}

struct ConstraintData {
  StageData* stage;
  std::size_t index;
};

double constraint_cb(const std::vector<double>& x, std::vector<double>& grad, void* data) {
  auto* c = static_cast<ConstraintData*>(data);
  (void)grad;
  return guarded(c->stage, [&] { return c->stage->run->at(x).g[c->index]; });
}

void run_stage(NloptRun& run, nlopt::algorithm algorithm, const std::string& name,
               std::size_t limit, std::vector<double>& x, bool constrained,
               std::vector<OptimizeStage>& stages, std::uint64_t seed) {
  const auto [lo, hi] = run.problem().bounds();
  const std::size_t before = run.used();
  if (limit <= before) return;
  nlopt::opt opt(algorithm, static_cast<unsigned>(x.size()));
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  StageData data{&run, limit, &opt};
  opt.set_min_objective(objective_cb, &data);
  std::vector<ConstraintData> cdata;
  if (constrained) {
    cdata.reserve(run.problem().nic());
    for (std::size_t i = 0; i < run.problem().nic(); ++i) cdata.push_back({&data, i});
    for (auto& c : cdata) opt.add_inequality_constraint(constraint_cb, &c, 1e-9);
  }
  opt.set_maxeval(static_cast<int>(limit - before));
  if (algorithm == nlopt::LN_BOBYQA || algorithm == nlopt::LN_NELDERMEAD ||
      algorithm == nlopt::LN_COBYLA) {
    std::vector<double> step(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) step[i] = 0.05 * (hi[i] - lo[i]);
    opt.set_initial_step(step);
    opt.set_xtol_rel(1e-6);
  }
  if (algorithm == nlopt::GN_CRS2_LM) nlopt::srand(seed);
  double f = 0.0;
  try {
    opt.optimize(x, f);
  } catch (const nlopt::forced_stop&) {
    // The simulation budget is spent: keep the best design found.
  } catch (const nlopt::roundoff_limited&) {
    // Converged as far as floating point allows.
  }
  if (data.failure) std::rethrow_exception(data.failure);
  stages.push_back({name, run.used() - before, run.best().objective});
}

OptimizeResult run_nlopt(const SimulationProblem& problem, const OptimizeOptions& opt) {
  const auto [lo, hi] = problem.bounds();
  if (opt.max_evaluations < 2) {
    throw ConfigError(SourceLocation{"optimize"}, "",
                      "at least 2 evaluations are needed (max_evaluations)");
  }
  if (opt.max_evaluations > kMaxOptimizeEvaluations) {
    throw ConfigError(SourceLocation{"optimize"}, "",
                      fmt::format("max_evaluations {} is above the limit of {} simulations",
                                  opt.max_evaluations, kMaxOptimizeEvaluations));
  }
  // The share is a fraction: NaN, infinities and values outside [0, 1] would give the global
  // stage a budget that is not a number of simulations (the stage then never stops).
  if (!(opt.global_share >= 0.0 && opt.global_share <= 1.0)) {
    throw ConfigError(SourceLocation{"optimize"}, "",
                      fmt::format("global_share {} is not a fraction in [0, 1]", opt.global_share));
  }
  const bool constrained = problem.nic() > 0;
  nlopt::algorithm global{};
  std::string global_name;
  if (opt.global == "direct-l") {
    global = nlopt::GN_DIRECT_L;
    global_name = "DIRECT-L";
  } else if (opt.global == "crs2") {
    global = nlopt::GN_CRS2_LM;
    global_name = "CRS2-LM";
  } else if (opt.global != "none") {
    throw ConfigError(SourceLocation{"optimize"}, "",
                      fmt::format("unknown global method '{}' (direct-l, crs2, none)", opt.global));
  }
  std::string local = opt.local == "auto" ? (constrained ? "cobyla" : "bobyqa") : opt.local;
  nlopt::algorithm local_alg{};
  std::string local_name;
  if (local == "bobyqa") {
    local_alg = nlopt::LN_BOBYQA;
    local_name = "BOBYQA";
  } else if (local == "neldermead") {
    local_alg = nlopt::LN_NELDERMEAD;
    local_name = "Nelder-Mead";
  } else if (local == "cobyla") {
    local_alg = nlopt::LN_COBYLA;
    local_name = "COBYLA";
  } else if (local != "none") {
    throw ConfigError(
        SourceLocation{"optimize"}, "",
        fmt::format("unknown local method '{}' (bobyqa, neldermead, cobyla, none)", opt.local));
  }
  if (opt.global == "none" && local == "none") {
    throw ConfigError(SourceLocation{"optimize"}, "", "both stages (global, local) are 'none'");
  }

  NloptRun run(problem, opt.max_evaluations);
  OptimizeResult r;
  r.method = "nlopt";
  std::vector<double> x(lo.size());
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 0.5 * (lo[i] + hi[i]);
  const std::size_t global_limit =
      local == "none"        ? opt.max_evaluations
      : opt.global == "none" ? 0
                             : static_cast<std::size_t>(std::lround(
                                   opt.global_share * static_cast<double>(opt.max_evaluations)));
  for (const auto& x0 : opt.initial) {
    if (x0.size() != lo.size()) {
      throw ConfigError(SourceLocation{"optimize"}, "", "a start design has the wrong size");
    }
    (void)run.at(x0);
  }
  if (!opt.initial.empty()) r.stages.push_back({"start", run.used(), run.best().objective});
  if (opt.global != "none") {
    // DIRECT and CRS take no constraints: they see the penalised objective.
    run_stage(run, global, global_name, global_limit, x, false, r.stages, opt.seed);
    // A share too small for one evaluation leaves the global stage empty: the local stage then
    // starts from the centre of the box (or the best start design).
  }
  if (run.used() > 0) x = run.best().x;
  if (local != "none") {
    // COBYLA takes the constraints as such; BOBYQA and Nelder-Mead see the penalised objective.
    run_stage(run, local_alg, local_name, opt.max_evaluations, x, local == "cobyla" && constrained,
              r.stages, opt.seed);
  }
  r.best = run.best();
  r.evaluations = run.used();
  r.history = std::move(run.history());
  return r;
}

std::string number(double v) {
  return fmt::format("{}", v);
}

nlohmann::json design_json(const Evaluation& e, const SimulationProblem& problem) {
  nlohmann::json best = nlohmann::json::object();
  for (std::size_t i = 0; i < problem.keys().size(); ++i) best[problem.keys()[i]] = e.x[i];
  return best;
}

nlohmann::json figures_json(const Evaluation& e, const SimulationProblem& problem) {
  nlohmann::json j = e.figures.has_summary
                         ? summary_to_json(e.figures.summary, problem.configure(e.x))
                         : nlohmann::json::object();
  for (const auto& [k, v] : e.figures.extra) j[k] = v;
  return j;
}

// ---- pagmo ----

// pagmo's user-defined problem: two objectives to minimise, from the shared SimulationProblem.
struct ParetoUdp {
  std::shared_ptr<const SimulationProblem> problem;
  std::vector<Objective> objectives;
  // Every evaluation, kept so that the front's figures need no second simulation.
  std::shared_ptr<std::mutex> mu;
  std::shared_ptr<std::map<std::vector<double>, Evaluation>> seen;
  std::shared_ptr<std::atomic<std::size_t>> runs;  // simulations, repeats included

  [[nodiscard]] pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    return record(x, problem->evaluate_design(x));
  }
  // The fitness of an evaluated design, which is kept (and counted as one simulation).
  pagmo::vector_double record(const pagmo::vector_double& x, Evaluation e) const {
    runs->fetch_add(1);
    pagmo::vector_double f;
    // Infeasible designs are pushed behind every feasible one (NSGA-II has no constraints).
    for (const auto& o : objectives) {
      // An invalid design has no outputs: behind every valid one (finite, for NSGA-II).
      if (!e.valid) {
        f.push_back(1e12);
        continue;
      }
      const double v = e.figures.value(o.output);
      f.push_back((o.maximize ? -v : v) + 1e6 * e.violation);
    }
    {
      const std::lock_guard<std::mutex> lock(*mu);
      seen->emplace(x, std::move(e));
    }
    return f;
  }
  [[nodiscard]] std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return problem->bounds();
  }
  [[nodiscard]] pagmo::vector_double::size_type get_nobj() const { return objectives.size(); }
  [[nodiscard]] pagmo::thread_safety get_thread_safety() const {
    return pagmo::thread_safety::constant;
  }
  [[nodiscard]] std::string get_name() const { return "wavebuoy design problem"; }
};

// pagmo's batch fitness evaluator on the evaluation engine: the batch's designs four at a time
// (one SIMD batch each), results by index, so the front is the same for any thread count.
struct BatchEvaluator {
  unsigned threads = 1;
  pagmo::vector_double operator()(const pagmo::problem& p, const pagmo::vector_double& dvs) const {
    const std::size_t dim = p.get_nx();
    const std::size_t n = dvs.size() / dim;
    const std::size_t nf = p.get_nf();
    const ParetoUdp* udp = p.extract<ParetoUdp>();
    if (udp == nullptr)
      throw std::logic_error("the batch evaluator serves wavebuoy's problem only");
    auto design = [&](std::size_t i) {
      const auto first = dvs.begin() + static_cast<std::ptrdiff_t>(i * dim);
      return pagmo::vector_double(first, first + static_cast<std::ptrdiff_t>(dim));
    };
    std::vector<Evaluation> es;
    if (!evaluate_parallel(*udp->problem, n, design, threads, es)) {
      throw Interrupted("the Pareto front was interrupted");
    }
    pagmo::vector_double out(n * nf);
    for (std::size_t i = 0; i < n; ++i) {
      const pagmo::vector_double f = udp->record(design(i), std::move(es[i]));
      std::copy(f.begin(), f.end(), out.begin() + static_cast<std::ptrdiff_t>(i * nf));
    }
    return out;
  }
  [[nodiscard]] std::string get_name() const { return "wavebuoy evaluation engine"; }
};

}  // namespace

OptimizeResult optimize(const SimulationProblem& problem, const OptimizeOptions& options) {
  const auto t0 = Clock::now();
  if (problem.parameters().empty()) {
    throw ConfigError(SourceLocation{"optimize"}, "", "nothing to optimize: no design parameter");
  }
  OptimizeResult r;
  if (options.method == "grid") {
    r = run_grid(problem, options);
  } else if (options.method == "nlopt") {
    r = run_nlopt(problem, options);
  } else {
    throw ConfigError(SourceLocation{"optimize"}, "",
                      fmt::format("unknown method '{}' (grid, nlopt)", options.method));
  }
  r.invalid = count_invalid(r.history, &r.first_invalid);
  if (r.invalid == r.history.size()) {
    throw ConfigError(SourceLocation{"optimize"}, "",
                      fmt::format("every design evaluated ({}) is invalid; the first: {}",
                                  r.invalid, r.first_invalid));
  }
  r.feasible = r.best.feasible;
  r.wall_s = seconds_since(t0);
  return r;
}

nlohmann::json optimize_to_json(const OptimizeResult& r, const SimulationProblem& problem) {
  nlohmann::json constraints = nlohmann::json::array();
  for (std::size_t i = 0; i < problem.constraints().size(); ++i) {
    const Constraint& c = problem.constraints()[i];
    constraints.push_back({{"constraint", c.spec},
                           {"output", c.output},
                           {"value", r.best.figures.value(c.output)},
                           {"satisfied", r.best.g[i] <= 0.0}});
  }
  nlohmann::json stages = nlohmann::json::array();
  for (const auto& s : r.stages) {
    stages.push_back(
        {{"name", s.name}, {"evaluations", s.evaluations}, {"best_objective", s.best_objective}});
  }
  return {{"method", r.method},
          {"best", design_json(r.best, problem)},
          {"objective",
           {{"output", problem.objective().output},
            {"maximize", problem.objective().maximize},
            {"value", r.best.objective}}},
          {"feasible", r.feasible},
          {"constraints", constraints},
          {"summary", figures_json(r.best, problem)},
          {"evaluations", r.evaluations},
          {"invalid_designs", r.invalid},
          {"first_invalid_design", r.first_invalid},
          {"wall_s", r.wall_s},
          {"threads", r.threads},
          {"stages", stages}};
}

std::string optimize_to_text(const OptimizeResult& r, const SimulationProblem& problem) {
  std::string s = fmt::format("wavebuoy optimize | method {} | {} evaluations in {:.2f} s\n",
                              r.method, r.evaluations, r.wall_s);
  for (const auto& st : r.stages) {
    s += fmt::format("  stage {:12} {:6} evaluations, best {} = {:.6g}\n", st.name, st.evaluations,
                     problem.objective().output, st.best_objective);
  }
  if (r.invalid > 0) {
    s += fmt::format("  {} of the {} designs evaluated are invalid (infeasible); the first: {}\n",
                     r.invalid, r.evaluations, r.first_invalid);
  }
  s += r.feasible ? "best design:\n" : "no design satisfies the constraints; least violating:\n";
  for (std::size_t i = 0; i < problem.keys().size(); ++i) {
    s += fmt::format("  {:28} {:.6g}\n", problem.keys()[i], r.best.x[i]);
  }
  s += fmt::format("  {} ({}) = {:.6g}\n", problem.objective().output,
                   problem.objective().maximize ? "maximised" : "minimised", r.best.objective);
  for (std::size_t i = 0; i < problem.constraints().size(); ++i) {
    const Constraint& c = problem.constraints()[i];
    s += fmt::format("  constraint {}: {} = {:.6g} ({})\n", c.spec, c.output,
                     r.best.figures.value(c.output), r.best.g[i] <= 0.0 ? "satisfied" : "violated");
  }
  if (r.best.figures.has_summary) {
    const Summary& m = r.best.figures.summary;
    s += fmt::format(
        "  mean electrical power {:.2f} W, peak tension {:.0f} N, mean RPM {:.1f}, "
        "peak RPM {:.1f}\n",
        m.mean_electrical_power_w, m.peak_tension_n, m.mean_rpm, m.peak_rpm);
  }
  return s;
}

std::string history_to_csv(const OptimizeResult& r, const SimulationProblem& problem) {
  std::string csv = "evaluation,";
  for (const auto& k : problem.keys()) csv += k + ",";
  csv += "objective,feasible";
  for (const auto& o : summary_outputs()) csv += std::string(",") + o.name;
  csv += '\n';
  for (std::size_t n = 0; n < r.history.size(); ++n) {
    const Evaluation& e = r.history[n];
    csv += std::to_string(n) + ",";
    for (double v : e.x) csv += number(v) + ",";
    csv += number(e.objective) + (e.feasible ? ",1" : ",0");
    for (const auto& o : summary_outputs()) {
      csv += ",";
      if (e.figures.has_summary) csv += number(o.get(e.figures.summary));
    }
    csv += '\n';
  }
  return csv;
}

ParetoResult pareto_front(const SimulationProblem& problem, const ParetoOptions& options) {
  const auto t0 = Clock::now();
  if (problem.parameters().empty()) {
    throw ConfigError(SourceLocation{"pareto"}, "", "nothing to vary: no design parameter");
  }
  ParetoResult r;
  r.objectives = options.objectives;
  if (r.objectives.empty()) {
    r.objectives = {parse_objective("max:mean_electrical_power_w"),
                    parse_objective("min:peak_tension_n")};
  }
  if (r.objectives.size() != 2) {
    throw ConfigError(SourceLocation{"pareto"}, "", "a Pareto front needs two objectives");
  }
  if (options.population < 8 || options.population % 4 != 0) {
    throw ConfigError(SourceLocation{"pareto"}, "",
                      "NSGA-II needs a population that is a multiple of 4 and at least 8");
  }
  if (options.generations < 1) {
    throw ConfigError(SourceLocation{"pareto"}, "", "at least one generation");
  }
  ParetoUdp udp{std::make_shared<const SimulationProblem>(problem), r.objectives,
                std::make_shared<std::mutex>(),
                std::make_shared<std::map<std::vector<double>, Evaluation>>(),
                std::make_shared<std::atomic<std::size_t>>(0)};
  auto runs = udp.runs;
  auto seen = udp.seen;
  r.threads = effective_threads(options.threads, options.population);
  pagmo::problem prob{udp};
  // Batch evaluation on our own threads, results by index: the same front for any count.
  const pagmo::bfe bfe{BatchEvaluator{r.threads}};
  pagmo::population pop{prob, bfe, static_cast<pagmo::population::size_type>(options.population),
                        static_cast<unsigned>(options.seed)};
  pagmo::nsga2 nsga2{static_cast<unsigned>(options.generations), 0.95, 10.0, 0.01, 50.0,
                     static_cast<unsigned>(options.seed)};
  nsga2.set_bfe(bfe);
  pagmo::algorithm algo{nsga2};
  pop = algo.evolve(pop);
  r.evaluations = runs->load();
  {
    std::vector<Evaluation> all;
    for (const auto& [x, e] : *seen) all.push_back(e);
    // The first invalid design in the order of the design vectors (deterministic).
    r.invalid = count_invalid(all, &r.first_invalid);
    if (r.invalid == all.size()) {
      throw ConfigError(SourceLocation{"pareto"}, "",
                        fmt::format("every design evaluated ({}) is invalid; the first: {}",
                                    r.invalid, r.first_invalid));
    }
  }

  const auto& xs = pop.get_x();
  const auto& fs = pop.get_f();
  const std::vector<std::size_t> idx = pagmo::non_dominated_front_2d(fs);
  std::map<std::vector<double>, bool> unique;
  for (std::size_t i : idx) {
    if (unique.count(xs[i])) continue;
    unique[xs[i]] = true;
    const Evaluation& e = seen->at(xs[i]);
    if (!e.feasible) continue;
    r.front.push_back(e);
    r.second.push_back(e.figures.value(r.objectives[1].output));
  }
  // Sort by the first objective's value (then the second), for a readable front.
  std::vector<std::size_t> order(r.front.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  const std::string first = r.objectives[0].output;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const double fa = r.front[a].figures.value(first), fb = r.front[b].figures.value(first);
    return fa != fb ? fa < fb : r.second[a] < r.second[b];
  });
  ParetoResult sorted = r;
  sorted.front.clear();
  sorted.second.clear();
  for (std::size_t i : order) {
    sorted.front.push_back(r.front[i]);
    sorted.second.push_back(r.second[i]);
  }
  sorted.wall_s = seconds_since(t0);
  return sorted;
}

nlohmann::json pareto_to_json(const ParetoResult& r, const SimulationProblem& problem) {
  nlohmann::json front = nlohmann::json::array();
  for (const auto& e : r.front) {
    nlohmann::json point = {{"design", design_json(e, problem)}};
    for (const auto& o : r.objectives) point[o.output] = e.figures.value(o.output);
    front.push_back(point);
  }
  nlohmann::json objectives = nlohmann::json::array();
  for (const auto& o : r.objectives) {
    objectives.push_back({{"output", o.output}, {"maximize", o.maximize}});
  }
  return {{"method", "nsga2"},
          {"objectives", objectives},
          {"front", front},
          {"evaluations", r.evaluations},
          {"invalid_designs", r.invalid},
          {"first_invalid_design", r.first_invalid},
          {"wall_s", r.wall_s},
          {"threads", r.threads}};
}

std::string pareto_to_csv(const ParetoResult& r, const SimulationProblem& problem) {
  std::string csv;
  for (const auto& k : problem.keys()) csv += k + ",";
  for (const auto& o : summary_outputs()) csv += std::string(o.name) + ",";
  csv.back() = '\n';
  for (const auto& e : r.front) {
    for (double v : e.x) csv += number(v) + ",";
    for (const auto& o : summary_outputs()) {
      csv += (e.figures.has_summary ? number(o.get(e.figures.summary)) : std::string()) + ",";
    }
    csv.back() = '\n';
  }
  return csv;
}

}  // namespace wavebuoy
