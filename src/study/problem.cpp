// The design problem: named outputs, parameters, objective, constraints, parallel evaluation.
#include "wavebuoy/study/problem.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/run/batch.hpp"

namespace wavebuoy {

namespace {

std::string_view trim(std::string_view t) {
  while (!t.empty() && t.front() == ' ') t.remove_prefix(1);
  while (!t.empty() && t.back() == ' ') t.remove_suffix(1);
  return t;
}

// The canonical name of an output: a summary output or one of the evaluator's extras.
std::string resolve_output(std::string_view name, const std::vector<std::string>& extra,
                           const SourceLocation& where) {
  const std::string_view n = trim(name);
  for (const auto& e : extra) {
    if (e == n) return e;
  }
  if (const SummaryOutput* o = find_summary_output(n)) return o->name;
  std::string known;
  for (const auto& o : summary_outputs()) known += std::string(known.empty() ? "" : ", ") + o.name;
  for (const auto& e : extra) known += ", " + e;
  throw ConfigError(where, std::string(n),
                    fmt::format("unknown output '{}' (one of: {}; or the aliases mean_power, "
                                "peak_tension, ... without the unit suffix)",
                                std::string(n), known));
}

// A key varied (or optimised) twice would have every case computed at the last value and
// labelled with the others: refused. `origin(i)` is where the i-th key was given.
template <class Origin>
void check_distinct_keys(const std::vector<std::string>& keys, Origin origin) {
  for (std::size_t i = 0; i < keys.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (keys[i] == keys[j]) {
        throw ConfigError(
            SourceLocation{origin(i)}, keys[i],
            fmt::format("{} is given twice: each key may be varied only once", keys[i]));
      }
    }
  }
}

}  // namespace

std::vector<std::string_view> split_spec(std::string_view text, char sep) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t c = text.find(sep, start);
    parts.push_back(text.substr(start, c == std::string_view::npos ? text.npos : c - start));
    if (c == std::string_view::npos) break;
    start = c + 1;
  }
  return parts;
}

double parse_spec_number(std::string_view text, const SourceLocation& where, const std::string& key,
                         const char* expected) {
  const std::string_view t = trim(text);
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || ec != std::errc() || ptr != t.data() + t.size() || !std::isfinite(v)) {
    throw ConfigError(where, key,
                      fmt::format("'{}' is not a number (expected {})", std::string(t), expected));
  }
  return v;
}

double Figures::value(std::string_view name) const {
  for (const auto& [k, v] : extra) {
    if (k == name) return v;
  }
  if (has_summary) {
    if (const SummaryOutput* o = find_summary_output(name)) return o->get(summary);
  }
  throw ConfigError(SourceLocation{}, std::string(name),
                    fmt::format("this evaluation has no output '{}'", std::string(name)));
}

DesignEvaluator simulate_evaluator() {
  return [](const Config& c) {
    Figures f;
    f.summary = simulate(c).summary;
    return f;
  };
}

DesignParameter parse_parameter(std::string_view spec, std::string_view label) {
  DesignParameter p;
  p.spec = std::string(spec);
  p.origin = fmt::format("{} {}", label, p.spec);
  const SourceLocation where{p.origin};
  const std::size_t eq = spec.find('=');
  if (eq == std::string_view::npos) throw ConfigError(where, "", "expected KEY=LO:HI[:STEP]");
  p.key = std::string(trim(spec.substr(0, eq)));
  const KeySpec* k = find_key(p.key);
  if (k != nullptr && k->kind == KeySpec::Kind::integer) {
    throw ConfigError(where, p.key,
                      fmt::format("cannot optimize '{}': an integer key (the optimizers vary real "
                                  "keys; sweep it with wavebuoy sweep --vary {}=v1,v2,...)",
                                  p.key, p.key));
  }
  if (k == nullptr || k->kind != KeySpec::Kind::real) {
    throw ConfigError(where, p.key,
                      fmt::format("cannot optimize '{}': not a numeric key (did you mean '{}'?)",
                                  p.key, suggest_key(p.key)));
  }
  const std::vector<std::string_view> parts = split_spec(spec.substr(eq + 1), ':');
  if (parts.size() != 2 && parts.size() != 3) {
    throw ConfigError(where, p.key, "expected KEY=LO:HI or KEY=LO:HI:STEP");
  }
  p.lower = parse_spec_number(parts[0], where, p.key, "KEY=LO:HI[:STEP]");
  p.upper = parse_spec_number(parts[1], where, p.key, "KEY=LO:HI[:STEP]");
  if (!(p.upper > p.lower)) throw ConfigError(where, p.key, "expected LO < HI");
  if (parts.size() == 3) {
    p.step = parse_spec_number(parts[2], where, p.key, "KEY=LO:HI[:STEP]");
    if (!(p.step > 0.0)) throw ConfigError(where, p.key, "expected STEP > 0");
  }
  return p;
}

Objective parse_objective(std::string_view spec, const std::vector<std::string>& extra,
                          std::string_view label) {
  Objective o;
  o.extra_names = extra;
  const SourceLocation where{fmt::format("{} {}", label, spec)};
  std::string_view name = trim(spec);
  if (name.substr(0, 4) == "max:") {
    name.remove_prefix(4);
  } else if (name.substr(0, 4) == "min:") {
    o.maximize = false;
    name.remove_prefix(4);
  }
  o.output = resolve_output(name, extra, where);
  return o;
}

Constraint parse_constraint(std::string_view spec, const std::vector<std::string>& extra,
                            std::string_view label) {
  Constraint c;
  c.spec = std::string(spec);
  const SourceLocation where{fmt::format("{} {}", label, c.spec)};
  std::size_t op = spec.find("<=");
  if (op == std::string_view::npos) {
    op = spec.find(">=");
    c.at_most = false;
  }
  if (op == std::string_view::npos) {
    throw ConfigError(where, "", "expected OUTPUT<=VALUE or OUTPUT>=VALUE");
  }
  c.output = resolve_output(spec.substr(0, op), extra, where);
  c.bound = parse_spec_number(spec.substr(op + 2), where, c.output, "OUTPUT<=VALUE");
  return c;
}

double Constraint::g(double value) const {
  const double d = at_most ? value - bound : bound - value;
  return d / std::max(1.0, std::abs(bound));
}

SimulationProblem::SimulationProblem(Config base, std::vector<std::string> keys,
                                     std::vector<double> lower, std::vector<double> upper)
    : base_(std::move(base)),
      keys_(std::move(keys)),
      lower_(std::move(lower)),
      upper_(std::move(upper)),
      evaluator_(simulate_evaluator()),
      seas_(std::make_shared<SeaCache>()) {
  check_distinct_keys(keys_, [&](std::size_t i) { return keys_[i]; });
}

SimulationProblem::SimulationProblem(Config base, const std::vector<DesignParameter>& parameters,
                                     Objective objective, std::vector<Constraint> constraints,
                                     DesignEvaluator evaluator)
    : base_(std::move(base)),
      parameters_(parameters),
      objective_(std::move(objective)),
      constraints_(std::move(constraints)),
      seas_(std::make_shared<SeaCache>()) {
  // (Set here, not in the initialiser list: `evaluator` must be read before it is moved from.)
  simulates_ = !evaluator;
  evaluator_ = evaluator ? std::move(evaluator) : simulate_evaluator();
  for (const auto& p : parameters_) {
    keys_.push_back(p.key);
    lower_.push_back(p.lower);
    upper_.push_back(p.upper);
  }
  check_distinct_keys(keys_, [&](std::size_t i) { return parameters_[i].origin; });
}

std::string SimulationProblem::describe(const std::vector<double>& x) const {
  std::string s;
  for (std::size_t i = 0; i < keys_.size() && i < x.size(); ++i) {
    s += fmt::format("{}{}={}", i == 0 ? "" : " ", keys_[i], x[i]);
  }
  return s;
}

NumericalError SimulationProblem::case_error(const std::vector<double>& x,
                                             const NumericalError& e) const {
  return NumericalError(e.time(), fmt::format("case {}: {}", describe(x), e.what()));
}

std::pair<std::vector<double>, std::vector<double>> SimulationProblem::bounds() const {
  return {lower_, upper_};
}

Config SimulationProblem::configure(const std::vector<double>& x) const {
  Config c = base_;
  for (std::size_t i = 0; i < keys_.size(); ++i) set_number(c, keys_[i], x[i]);
  return c;
}

Summary SimulationProblem::evaluate(const std::vector<double>& x) const {
  const Config c = configure(x);
  return simulate(c, *seas_->get(c)).summary;
}

Evaluation SimulationProblem::score(std::vector<double> x, Figures figures) const {
  Evaluation e;
  e.x = std::move(x);
  e.figures = std::move(figures);
  e.objective = e.figures.value(objective_.output);
  for (const auto& c : constraints_) {
    const double g = c.g(e.figures.value(c.output));
    e.g.push_back(g);
    if (g > 0.0) {
      e.feasible = false;
      e.violation += g;
    }
  }
  return e;
}

Evaluation SimulationProblem::evaluate_design(const std::vector<double>& x) const {
  try {
    return evaluate_one(x);
  } catch (const NumericalError& e) {
    throw case_error(x, e);
  }
}

Evaluation SimulationProblem::invalid_design(const std::vector<double>& x,
                                             const ConfigError& e) const {
  Evaluation r;
  r.x = x;
  r.figures.has_summary = false;
  r.objective = std::numeric_limits<double>::quiet_NaN();
  r.g.assign(constraints_.size(), 1.0);
  r.feasible = false;
  r.violation = static_cast<double>(std::max<std::size_t>(1, constraints_.size()));
  r.valid = false;
  // The case, not the base configuration's "default:" location.
  r.invalid = fmt::format("case {}: {}", describe(x), e.message());
  return r;
}

std::size_t count_invalid(const std::vector<Evaluation>& history, std::string* first) {
  std::size_t n = 0;
  for (const auto& e : history) {
    if (e.valid) continue;
    if (n == 0 && first != nullptr) *first = e.invalid;
    ++n;
  }
  return n;
}

Evaluation SimulationProblem::evaluate_one(const std::vector<double>& x) const {
  const Config c = configure(x);
  Figures f;
  // A design refused by validation or by its run is infeasible, not the end of the study. (The
  // objective and constraints are scored outside: an output they name that the evaluator lacks
  // is the study's error, not the design's.)
  try {
    validate(c);
    if (simulates_) {
      f.summary = simulate(c, *seas_->get(c)).summary;
    } else {
      f = evaluator_(c);
    }
  } catch (const ConfigError& e) {
    return invalid_design(x, e);
  }
  return score(x, std::move(f));
}

std::vector<Evaluation> SimulationProblem::evaluate_designs(
    const std::vector<std::vector<double>>& xs) const {
  std::vector<Evaluation> out;
  out.reserve(xs.size());
  if (!simulates_) {
    for (const auto& x : xs) out.push_back(evaluate_design(x));
    return out;
  }
  // Invalid designs are set aside (infeasible); the valid ones run as one batch.
  out.resize(xs.size());
  std::vector<Config> configs;
  std::vector<std::size_t> at;
  configs.reserve(xs.size());
  for (std::size_t i = 0; i < xs.size(); ++i) {
    Config c = configure(xs[i]);
    try {
      validate(c);
    } catch (const ConfigError& e) {
      out[i] = invalid_design(xs[i], e);
      continue;
    }
    configs.push_back(std::move(c));
    at.push_back(i);
  }
  std::vector<Summary> summaries;
  try {
    summaries = simulate_summaries(configs, *seas_);
  } catch (const NumericalError&) {
    // Which of the cases failed: each on its own (with the batch's results), for the message.
    for (std::size_t i : at) (void)evaluate_design(xs[i]);
    throw;
  } catch (const ConfigError&) {
    // A run refused one of the designs: each on its own, which sets it aside.
    for (std::size_t i : at) out[i] = evaluate_design(xs[i]);
    return out;
  }
  for (std::size_t k = 0; k < at.size(); ++k) {
    Figures f;
    f.summary = std::move(summaries[k]);
    out[at[k]] = score(xs[at[k]], std::move(f));
  }
  return out;
}

std::vector<double> SimulationProblem::fitness(const std::vector<double>& x) const {
  const Evaluation e = evaluate_design(x);
  std::vector<double> f{objective_.maximize ? -e.objective : e.objective};
  f.insert(f.end(), e.g.begin(), e.g.end());
  return f;
}

SimulationProblem make_design_problem(const Config& base, const std::vector<std::string>& params,
                                      const Objective& objective,
                                      const std::vector<std::string>& constraints,
                                      DesignEvaluator evaluator,
                                      const std::vector<std::string>& extra,
                                      const SpecLabels& labels) {
  std::vector<DesignParameter> ps;
  for (const auto& p : params) ps.push_back(parse_parameter(p, labels.parameter));
  std::vector<Constraint> cs;
  for (const auto& c : constraints) cs.push_back(parse_constraint(c, extra, labels.constraint));
  return SimulationProblem(base, ps, objective, cs, std::move(evaluator));
}

}  // namespace wavebuoy
