// docs/model.md §7: calibration of the prototype's unknown parameters on bench measurements.
#include "wavebuoy/study/calibrate.hpp"

#include <fmt/format.h>

#include <Eigen/SVD>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <nlopt.hpp>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/io/io.hpp"
#include "wavebuoy/run/bench.hpp"

namespace wavebuoy {

namespace {

const char kPaperCsv[] =
#include "prototype_data.inc"
    ;

std::string trim(std::string_view s) {
  std::size_t a = 0, b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\t' || s[a] == '\r')) ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\r')) --b;
  return std::string(s.substr(a, b - a));
}

struct Cell {
  std::string text;
  int column = 1;
};

std::vector<Cell> split_csv_line(std::string_view line) {
  std::vector<Cell> cells;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    const std::size_t end = comma == std::string_view::npos ? line.size() : comma;
    cells.push_back({trim(line.substr(start, end - start)), static_cast<int>(start) + 1});
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return cells;
}

double parse_number(const Cell& cell, const SourceLocation& where, const std::string& column) {
  double value = 0.0;
  const char* first = cell.text.data();
  const char* last = first + cell.text.size();
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec != std::errc() || ptr != last || !std::isfinite(value)) {
    throw ConfigError(where, column,
                      fmt::format("{} must be a finite number (got \"{}\")", column, cell.text));
  }
  return value;
}

// Default bounds of the parameters users fit most.
struct DefaultBounds {
  const char* key;
  double lower, upper;
};
constexpr DefaultBounds kDefaultBounds[] = {
    {"transmission", 5.0, 1000.0},         {"generator.power_constant", 1.0, 1000.0},
    {"pto.friction", 1e-3, 10.0},          {"control.threshold_rpm", 0.0, 400.0},
    {"generator.back_torque", 1e-2, 50.0}, {"generator.start_torque", 1e-2, 50.0},
    {"circuit_efficiency", 0.05, 1.0},     {"circuit_corner_rpm", 10.0, 10000.0},
    {"chain_shaft_stiffness", 0.5, 500.0},
};

// docs/model.md §16: the compliant chain's damping ratio held by the pseudo-parameter
// chain_shaft_stiffness (light damping; three bench measurements cannot identify it as well).
constexpr double kChainDampingRatio = 0.1;

// docs/model.md §15: a circuit generator given by its rated point, rewritten as its direct keys
// (the pseudo-parameters of the fit edit those).
void to_direct_circuit(Config& c) {
  GeneratorConfig& g = c.generator;
  if (g.rated_power > 0.0) {
    const GeneratorCircuit d = generator_circuit(c);
    g.ke = d.ke;
    g.winding_resistance = d.winding_resistance;
    g.winding_inductance = d.winding_inductance;
    g.rated_power = g.rated_rpm = g.rated_efficiency = g.corner_rpm = 0.0;
  }
}

void require_circuit(const Config& c, const std::string& key) {
  if (c.generator.model != GeneratorModel::circuit) {
    throw ConfigError(SourceLocation{"fit"}, key,
                      fmt::format("{} is a parameter of the circuit generator: set "
                                  "generator.model = \"circuit\"",
                                  key));
  }
}

constexpr int kSettleCycles = 10;
constexpr int kAverageCycles = 10;

}  // namespace

const char* paper_experiments_csv() {
  return kPaperCsv;
}

std::vector<Experiment> parse_experiments(std::string_view input, const std::string& origin) {
  const std::string_view csv = without_bom(input);
  static const std::vector<std::string> required = {"name", "amplitude_m", "frequency_hz",
                                                    "inertia_kgm2"};
  std::vector<Experiment> out;
  std::map<std::string, std::size_t> column;
  bool have_header = false;
  std::map<std::string, int> first_line;  // each experiment name, at its line
  int line_no = 0;
  std::size_t pos = 0;
  while (pos <= csv.size()) {
    const std::size_t nl = csv.find('\n', pos);
    const std::string_view raw =
        csv.substr(pos, nl == std::string_view::npos ? csv.size() - pos : nl - pos);
    pos = nl == std::string_view::npos ? csv.size() + 1 : nl + 1;
    ++line_no;
    const std::string line = trim(raw);
    if (line.empty() || line[0] == '#') continue;
    const std::vector<Cell> cells = split_csv_line(raw);
    if (!have_header) {
      for (std::size_t i = 0; i < cells.size(); ++i) {
        if (!column.emplace(cells[i].text, i).second) {
          throw ConfigError(SourceLocation{origin, line_no, cells[i].column}, cells[i].text,
                            fmt::format("the header names the column '{}' twice", cells[i].text));
        }
      }
      for (const auto& r : required) {
        if (!column.count(r)) {
          throw ConfigError(SourceLocation{origin, line_no, 1}, r,
                            fmt::format("the header has no column '{}' (expected name, "
                                        "amplitude_m, frequency_hz, inertia_kgm2, mean_power_w, "
                                        "mean_rpm)",
                                        r));
        }
      }
      if (!column.count("mean_power_w") && !column.count("mean_rpm")) {
        throw ConfigError(SourceLocation{origin, line_no, 1}, "mean_power_w",
                          "the header has neither 'mean_power_w' nor 'mean_rpm': nothing to fit");
      }
      have_header = true;
      continue;
    }
    if (cells.size() != column.size()) {
      throw ConfigError(SourceLocation{origin, line_no, 1}, "",
                        fmt::format("{} cells, the header has {}", cells.size(), column.size()));
    }
    auto cell = [&](const std::string& name) -> const Cell& { return cells[column.at(name)]; };
    auto where = [&](const std::string& name) {
      return SourceLocation{origin, line_no, cell(name).column};
    };
    auto positive = [&](const std::string& name) {
      const double v = parse_number(cell(name), where(name), name);
      if (!(v > 0.0)) {
        throw ConfigError(where(name), name, fmt::format("{} must be > 0 (got {})", name, v));
      }
      // A subnormal value is no measurement (a relative error against it is infinite), as the
      // configuration's keys refuse it.
      if (v < std::numeric_limits<double>::min()) {
        throw ConfigError(where(name), name,
                          fmt::format("{} = {} is too small to be a measured value", name, v));
      }
      return v;
    };
    Experiment e;
    e.line = line_no;
    e.name = cell("name").text;
    if (e.name.empty()) throw ConfigError(where("name"), "name", "empty experiment name");
    e.amplitude_m = positive("amplitude_m");
    e.frequency_hz = positive("frequency_hz");
    e.inertia_kgm2 = positive("inertia_kgm2");
    for (const char* m : {"mean_power_w", "mean_rpm"}) {
      if (!column.count(m) || cell(m).text.empty()) continue;
      (std::string(m) == "mean_power_w" ? e.mean_power_w : e.mean_rpm) = positive(m);
    }
    if (!e.mean_power_w && !e.mean_rpm) {
      throw ConfigError(SourceLocation{origin, line_no, 1}, "",
                        fmt::format("experiment '{}' has no measured value", e.name));
    }
    // An experiment is named once: a second row of the same name (whatever its values) would be
    // fitted twice, or pick one of two measurements.
    if (const auto [it, fresh] = first_line.emplace(e.name, line_no); !fresh) {
      throw ConfigError(
          where("name"), "name",
          fmt::format("experiment '{}' is given twice (first at line {})", e.name, it->second));
    }
    out.push_back(e);
  }
  if (!have_header) throw ConfigError(SourceLocation{origin}, "", "no header line");
  if (out.empty()) throw ConfigError(SourceLocation{origin}, "", "no experiments");
  return out;
}

std::vector<Experiment> read_experiments(const std::string& path, const std::string& label) {
  return parse_experiments(read_text_input(path, label), path);
}

std::vector<Experiment> paper_experiments() {
  return parse_experiments(kPaperCsv, "data/prototype_measurements.csv");
}

std::vector<FitParameter> parse_fit_list(std::string_view list, std::string_view label) {
  std::vector<FitParameter> out;
  const SourceLocation where{std::string(label) + " " + std::string(list)};
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = list.find(',', start);
    const std::string item = trim(list.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    start = comma == std::string_view::npos ? list.size() + 1 : comma + 1;
    if (item.empty()) continue;
    FitParameter p;
    const std::size_t eq = item.find('=');
    p.key = trim(std::string_view(item).substr(0, eq));
    if (p.key != "transmission" && p.key != "circuit_efficiency" && p.key != "circuit_corner_rpm" &&
        p.key != "chain_shaft_stiffness") {
      const KeySpec* spec = find_key(p.key);
      if (spec == nullptr || spec->kind != KeySpec::Kind::real) {
        throw ConfigError(where, p.key,
                          fmt::format("cannot fit '{}': not a numeric key (did you mean '{}'? "
                                      "or 'transmission' for G = n GR / r)",
                                      p.key, suggest_key(p.key)));
      }
    }
    if (eq != std::string::npos) {
      const std::string range = item.substr(eq + 1);
      const std::size_t colon = range.find(':');
      if (colon == std::string::npos) {
        throw ConfigError(where, p.key, fmt::format("expected {}=LO:HI", p.key));
      }
      const Cell lo{trim(std::string_view(range).substr(0, colon)), 1};
      const Cell hi{trim(std::string_view(range).substr(colon + 1)), 1};
      p.lower = parse_number(lo, where, p.key + " lower bound");
      p.upper = parse_number(hi, where, p.key + " upper bound");
    } else {
      const auto* d = std::find_if(std::begin(kDefaultBounds), std::end(kDefaultBounds),
                                   [&](const DefaultBounds& b) { return p.key == b.key; });
      if (d == std::end(kDefaultBounds)) {
        throw ConfigError(where, p.key, fmt::format("give bounds for {}: {}=LO:HI", p.key, p.key));
      }
      p.lower = d->lower;
      p.upper = d->upper;
    }
    if (!(p.lower < p.upper)) {
      throw ConfigError(
          where, p.key,
          fmt::format("bounds of {} must satisfy LO < HI (got {}:{})", p.key, p.lower, p.upper));
    }
    for (const auto& q : out) {
      if (q.key == p.key) throw ConfigError(where, p.key, p.key + " is listed twice");
    }
    out.push_back(p);
  }
  if (out.empty()) throw ConfigError(where, "", "the fit needs at least one key");
  return out;
}

void apply_parameter(Config& config, const std::string& key, double value) {
  if (key == "chain_shaft_stiffness") {
    // docs/model.md §16: the shaft-side stiffness k_s = k_c / G^2 [N m/rad] at the damping ratio
    // kChainDampingRatio against the shaft's inertia: c_c / G^2 = 2 zeta sqrt(k_s I). (G as it
    // is when applied: list transmission first.)
    const double G = read_parameter(config, "transmission");
    config.pto.chain_stiffness = value * G * G;
    config.pto.chain_damping =
        2.0 * kChainDampingRatio * std::sqrt(value * config.pto.inertia) * G * G;
    return;
  }
  if (key == "circuit_efficiency" || key == "circuit_corner_rpm") {
    // docs/model.md §15: the efficiency R_L / (R_w + R_L) or the corner (R_w + R_L)/(p L_w),
    // holding R_L, p, the low-speed torque constant k_e^2 / (R_w + R_L) and the other one.
    require_circuit(config, key);
    to_direct_circuit(config);
    GeneratorConfig& g = config.generator;
    const double R = g.winding_resistance + g.load_resistance;
    const double c0 = g.ke * g.ke / R;
    const double corner = g.winding_inductance > 0.0 ? R / (g.pole_pairs * g.winding_inductance)
                                                     : std::numeric_limits<double>::infinity();
    double R_new = R;
    double corner_new = corner;
    if (key == "circuit_efficiency") {
      R_new = g.load_resistance / value;
      g.winding_resistance = std::max(0.0, R_new - g.load_resistance);
      R_new = g.winding_resistance + g.load_resistance;
    } else {
      corner_new = from_rpm(value);
    }
    g.ke = std::sqrt(c0 * R_new);
    g.winding_inductance = std::isfinite(corner_new) ? R_new / (g.pole_pairs * corner_new) : 0.0;
    return;
  }
  if (key == "transmission") {
    config.pto.gear_ratio = value * config.pto.sprocket_radius / config.pto.chain_ratio;
  } else {
    set_number(config, key, value);
  }
}

double read_parameter(const Config& config, const std::string& key) {
  if (key == "chain_shaft_stiffness") {
    const double G = read_parameter(config, "transmission");
    return config.pto.chain_stiffness / (G * G);
  }
  if (key == "circuit_efficiency" || key == "circuit_corner_rpm") {
    require_circuit(config, key);
    const GeneratorCircuit g = generator_circuit(config);
    return key == "circuit_efficiency"
               ? g.load_resistance / (g.winding_resistance + g.load_resistance)
               : to_rpm(corner_speed(g));
  }
  if (key == "transmission") {
    return config.pto.chain_ratio * config.pto.gear_ratio / config.pto.sprocket_radius;
  }
  return get_number(config, key);
}

const std::vector<std::string>& prototype_overrides() {
  static const std::vector<std::string> list = {"pto.chain_ratio=4", "bench.rectifier=both",
                                                "control.policy=threshold_upstroke",
                                                "generator.start_torque=0.05", "pto.friction=0.01"};
  return list;
}

Config prototype_config() {
  ConfigBuilder b;
  for (const auto& o : prototype_overrides()) b.apply_override(o);
  return b.build();
}

Config experiment_config(const Config& base, const Experiment& e) {
  Config c = base;
  set_number(c, "bench.amplitude", e.amplitude_m);
  set_number(c, "bench.frequency", e.frequency_hz);
  c.pto.inertia = e.inertia_kgm2;
  const double period = 1.0 / e.frequency_hz;
  c.sim.duration = (kSettleCycles + kAverageCycles) * period;
  c.sim.average_start = kSettleCycles * period;
  c.sim.average_end = 0.0;
  c.sim.dt = std::min(c.sim.dt, 0.1 * period);
  return c;
}

Prediction predict(const Config& base, const Experiment& e) {
  const Result r = run_bench(experiment_config(base, e));
  return {r.summary.mean_electrical_power_w, r.summary.mean_rpm, r.summary.peak_tension_n};
}

CalibrationProblem::CalibrationProblem(Config base, std::vector<Experiment> experiments,
                                       std::vector<FitParameter> parameters)
    : base_(std::move(base)),
      experiments_(std::move(experiments)),
      parameters_(std::move(parameters)) {}

std::pair<std::vector<double>, std::vector<double>> CalibrationProblem::bounds() const {
  return {std::vector<double>(parameters_.size(), 0.0),
          std::vector<double>(parameters_.size(), 1.0)};
}

// Unit coordinates: logarithmic for bounds that are both positive, linear otherwise.
std::vector<double> CalibrationProblem::from_unit(const std::vector<double>& x) const {
  std::vector<double> v(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const FitParameter& p = parameters_[i];
    const double u = std::clamp(x[i], 0.0, 1.0);
    v[i] = p.lower > 0.0 ? p.lower * std::pow(p.upper / p.lower, u)
                         : p.lower + u * (p.upper - p.lower);
  }
  return v;
}

std::vector<double> CalibrationProblem::to_unit(const std::vector<double>& values) const {
  std::vector<double> x(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    const FitParameter& p = parameters_[i];
    x[i] = p.lower > 0.0 ? std::log(values[i] / p.lower) / std::log(p.upper / p.lower)
                         : (values[i] - p.lower) / (p.upper - p.lower);
  }
  return x;
}

Config CalibrationProblem::configure(const std::vector<double>& x) const {
  Config c = base_;
  const std::vector<double> v = from_unit(x);
  for (std::size_t i = 0; i < v.size(); ++i) apply_parameter(c, parameters_[i].key, v[i]);
  return c;
}

std::size_t CalibrationProblem::residual_count() const {
  std::size_t n = 0;
  for (const auto& e : experiments_) n += (e.mean_power_w ? 1 : 0) + (e.mean_rpm ? 1 : 0);
  return n;
}

std::vector<double> CalibrationProblem::residuals(const std::vector<double>& x) const {
  const Config c = configure(x);
  std::vector<double> r;
  r.reserve(residual_count());
  for (const auto& e : experiments_) {
    const Prediction p = predict(c, e);
    if (e.mean_power_w) r.push_back((p.mean_power_w - *e.mean_power_w) / *e.mean_power_w);
    if (e.mean_rpm) r.push_back((p.mean_rpm - *e.mean_rpm) / *e.mean_rpm);
  }
  return r;
}

std::vector<double> CalibrationProblem::fitness(const std::vector<double>& x) const {
  double cost = 0.0;
  for (double v : residuals(x)) cost += v * v;
  return {cost};
}

CalibrationResult calibrate(const Config& base, const std::vector<Experiment>& experiments,
                            const std::vector<FitParameter>& parameters,
                            const CalibrationBudget& budget) {
  const CalibrationProblem problem(base, experiments, parameters);
  const std::size_t d = parameters.size();
  // A budget that cannot move from the start point would report the start as "fitted": BOBYQA's
  // first model takes 2d + 1 evaluations, so a start needs at least 2d + 2.
  if (budget.starts < 1 || budget.starts > 5) {
    throw ConfigError(SourceLocation{"calibration budget"}, "starts",
                      fmt::format("starts = {}: the fit takes 1 to 5 starts", budget.starts));
  }
  const int needed = 2 * static_cast<int>(d) + 2;
  if (budget.evaluations_per_start < needed) {
    throw ConfigError(SourceLocation{"calibration budget"}, "evaluations_per_start",
                      fmt::format("{} evaluations per start cannot move from the start point: "
                                  "fitting {} parameters takes at least {}",
                                  budget.evaluations_per_start, d, needed));
  }
  std::size_t evaluations = 0;
  auto objective = [&](const std::vector<double>& x) {
    ++evaluations;
    const double f = problem.fitness(x)[0];
    return std::isfinite(f) ? f : 1e30;
  };
  struct Context {
    decltype(objective)* f;
  } ctx{&objective};
  const auto [lo, hi] = problem.bounds();

  // Deterministic starts: the centre, then points of a Halton sequence.
  std::vector<std::vector<double>> starts{std::vector<double>(d, 0.5)};
  constexpr int primes[] = {2, 3, 5, 7, 11, 13, 17, 19};
  for (int k = 1; k <= 4; ++k) {
    std::vector<double> s(d);
    for (std::size_t i = 0; i < d; ++i) {
      double f = 1.0, r = 0.0;
      const int b = primes[i % 8];
      for (int n = k; n > 0; n /= b) {
        f /= b;
        r += f * (n % b);
      }
      s[i] = 0.1 + 0.8 * r;
    }
    starts.push_back(s);
  }
  std::vector<double> best_x = starts[0];
  double best_f = std::numeric_limits<double>::infinity();
  starts.resize(static_cast<std::size_t>(budget.starts));
  for (const auto& s : starts) {
    nlopt::opt opt(d == 1 ? nlopt::LN_COBYLA : nlopt::LN_BOBYQA, static_cast<unsigned>(d));
    opt.set_lower_bounds(lo);
    opt.set_upper_bounds(hi);
    opt.set_min_objective([](const std::vector<double>& x, std::vector<double>&,
                             void* data) { return (*static_cast<Context*>(data)->f)(x); },
                          &ctx);
    opt.set_xtol_abs(1e-9);
    opt.set_ftol_abs(1e-16);
    opt.set_maxeval(budget.evaluations_per_start);
    opt.set_initial_step(0.1);
    std::vector<double> x = s;
    double f = 0.0;
    try {
      opt.optimize(x, f);
    } catch (const nlopt::roundoff_limited&) {
      f = objective(x);  // converged as far as rounding allows
    }
    if (f < best_f) {
      best_f = f;
      best_x = x;
    }
  }

  CalibrationResult result;
  result.parameters = parameters;
  result.values = problem.from_unit(best_x);
  result.config = problem.configure(best_x);
  result.residuals = problem.residuals(best_x);
  result.cost = best_f;
  for (const auto& e : experiments) result.predictions.push_back(predict(result.config, e));

  // Identifiability: singular values of the residual Jacobian (central differences in unit
  // coordinates, stepping inwards at the bounds).
  const std::size_t m = result.residuals.size();
  Eigen::MatrixXd J(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(d));
  constexpr double h = 1e-4;
  for (std::size_t j = 0; j < d; ++j) {
    std::vector<double> xp = best_x, xm = best_x;
    xp[j] = std::min(1.0, best_x[j] + h);
    xm[j] = std::max(0.0, best_x[j] - h);
    const std::vector<double> rp = problem.residuals(xp), rm = problem.residuals(xm);
    evaluations += 2;
    for (std::size_t i = 0; i < m; ++i) {
      J(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
          (rp[i] - rm[i]) / (xp[j] - xm[j]);
    }
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J);
  const Eigen::VectorXd sv = svd.singularValues();
  for (Eigen::Index i = 0; i < sv.size(); ++i) result.singular_values.push_back(sv(i));
  result.evaluations = evaluations;
  if (m < d) {
    result.identifiable = false;
    result.identifiability_note =
        fmt::format("{} measured values for {} parameters: the fit is not unique", m, d);
  } else {
    const double smax = sv.size() > 0 ? sv(0) : 0.0;
    const double smin = sv.size() > 0 ? sv(sv.size() - 1) : 0.0;
    if (!(smin > 1e-6 * smax)) {
      result.identifiable = false;
      result.identifiability_note = fmt::format(
          "the measurements barely depend on some combination of the parameters (Jacobian "
          "condition number {:.3g}): that combination is not identifiable",
          smin > 0.0 ? smax / smin : std::numeric_limits<double>::infinity());
    }
  }
  return result;
}

nlohmann::json calibration_to_json(const CalibrationResult& r,
                                   const std::vector<Experiment>& experiments) {
  nlohmann::json j;
  nlohmann::json fitted = nlohmann::json::object();
  for (std::size_t i = 0; i < r.parameters.size(); ++i) {
    fitted[r.parameters[i].key] = {
        {"value", r.values[i]}, {"lower", r.parameters[i].lower}, {"upper", r.parameters[i].upper}};
  }
  j["fitted"] = fitted;
  nlohmann::json ex = nlohmann::json::array();
  for (std::size_t i = 0; i < experiments.size(); ++i) {
    const Experiment& e = experiments[i];
    nlohmann::json o = {{"name", e.name},
                        {"predicted_power_w", r.predictions[i].mean_power_w},
                        {"predicted_rpm", r.predictions[i].mean_rpm}};
    if (e.mean_power_w) o["measured_power_w"] = *e.mean_power_w;
    if (e.mean_rpm) o["measured_rpm"] = *e.mean_rpm;
    ex.push_back(o);
  }
  j["experiments"] = ex;
  j["residuals"] = r.residuals;
  j["cost"] = r.cost;
  j["evaluations"] = r.evaluations;
  j["singular_values"] = r.singular_values;
  j["identifiable"] = r.identifiable;
  if (!r.identifiable) j["identifiability_note"] = r.identifiability_note;
  j["config"] = config_to_json(r.config);
  return j;
}

Validation validate_prototype(const Config& base, std::vector<Experiment> all) {
  if (all.size() < 2) {
    throw ConfigError(SourceLocation{"validate"}, "", "validate needs at least 2 experiments");
  }
  Validation v;
  v.experiments = std::move(all);
  v.parameters = parse_fit_list("transmission,generator.power_constant");
  const std::vector<Experiment> train{v.experiments.front()};
  v.fit = calibrate(base, train, v.parameters);
  for (const auto& e : v.experiments) v.predictions.push_back(predict(v.fit.config, e));
  const auto& exps = v.experiments;
  const auto& pred = v.predictions;
  nlohmann::json& j = v.json;
  j["calibrated_on"] = exps.front().name;
  j["calibration"] = calibration_to_json(v.fit, train);
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t i = 0; i < exps.size(); ++i) {
    const Experiment& e = exps[i];
    nlohmann::json row = {{"name", e.name},
                          {"held_out", i != 0},
                          {"predicted_power_w", pred[i].mean_power_w},
                          {"predicted_rpm", pred[i].mean_rpm}};
    if (e.mean_power_w) {
      row["measured_power_w"] = *e.mean_power_w;
      row["power_error_pct"] = 100.0 * (pred[i].mean_power_w - *e.mean_power_w) / *e.mean_power_w;
    }
    if (e.mean_rpm) {
      row["measured_rpm"] = *e.mean_rpm;
      row["rpm_error_pct"] = 100.0 * (pred[i].mean_rpm - *e.mean_rpm) / *e.mean_rpm;
    }
    rows.push_back(row);
  }
  j["experiments"] = rows;
  // The paper's highlighted ratios: from the first to the second experiment (10 -> 12 cm).
  const Experiment &a = exps[0], &b = exps[1];
  if (a.mean_rpm && b.mean_rpm && a.mean_power_w && b.mean_power_w) {
    j["ratios"] = {
        {"rpm_increase_measured_pct", 100.0 * (*b.mean_rpm / *a.mean_rpm - 1.0)},
        {"rpm_increase_predicted_pct", 100.0 * (pred[1].mean_rpm / pred[0].mean_rpm - 1.0)},
        {"power_increase_measured_pct", 100.0 * (*b.mean_power_w / *a.mean_power_w - 1.0)},
        {"power_increase_predicted_pct",
         100.0 * (pred[1].mean_power_w / pred[0].mean_power_w - 1.0)}};
  }
  return v;
}

// ---------------------------------------------------------------------------------------------
// validate --splits (docs/model.md §15)

std::vector<PrototypeModel> prototype_models() {
  std::vector<PrototypeModel> out;
  for (const bool chain : {false, true}) {
    for (const GeneratorModel g : {GeneratorModel::paper, GeneratorModel::circuit}) {
      for (const Rectifier r : {Rectifier::both, Rectifier::single}) {
        PrototypeModel m;
        m.generator = g;
        m.downstroke = r;
        m.chain = chain;
        m.name = fmt::format("{}{}/{}", g == GeneratorModel::paper ? "paper" : "circuit",
                             chain ? "+chain" : "", r == Rectifier::both ? "driven" : "free");
        std::string list = g == GeneratorModel::paper
                               ? "transmission,generator.power_constant"
                               : "transmission,circuit_efficiency,circuit_corner_rpm";
        // docs/model.md §16: the compliant chain's shaft-side stiffness (after G, which it uses)
        if (chain) list += ",chain_shaft_stiffness";
        m.parameters = parse_fit_list(list);
        out.push_back(std::move(m));
      }
    }
  }
  return out;
}

Config model_config(const Config& base, const PrototypeModel& model) {
  Config c = base;
  c.bench.rectifier = model.downstroke;
  if (model.chain && !(c.pto.chain_stiffness > 0.0)) {
    apply_parameter(c, "chain_shaft_stiffness", 10.0);  // docs/model.md §16: a start
  } else if (!model.chain) {
    c.pto.chain_stiffness = 0.0;
    c.pto.chain_damping = 0.0;
  }
  if (model.generator == GeneratorModel::circuit && c.generator.model != GeneratorModel::circuit) {
    // The paper's law at low speed: C_gen = k_e^2 / R, the eq. 10 efficiency = R_L / R.
    GeneratorConfig& g = c.generator;
    const double eta =
        std::min(1.0, rpm_per_rad_s * rpm_per_rad_s / (g.power_constant * g.back_torque));
    g.model = GeneratorModel::circuit;
    const double R = g.load_resistance / eta;
    g.winding_resistance = R - g.load_resistance;
    g.ke = std::sqrt(g.back_torque * R);
    g.winding_inductance = R / (g.pole_pairs * from_rpm(400.0));
  } else if (model.generator == GeneratorModel::paper) {
    c.generator = GeneratorConfig{};
    c.generator.back_torque = base.generator.back_torque;
    c.generator.start_torque = base.generator.start_torque;
    c.generator.power_constant = base.generator.power_constant;
  }
  return c;
}

namespace {

// Plausibility of a fitted prototype (docs/model.md §15): efficiency at most 1, a corner speed in
// 50-3000 RPM, no negative resistance, no fitted value at a bound, identifiability.
std::vector<std::string> plausibility_flags(const SplitResult& r) {
  std::vector<std::string> f;
  if (r.efficiency > 1.0) f.push_back(fmt::format("efficiency {:.3g} > 1", r.efficiency));
  if (std::isfinite(r.corner_rpm) && (r.corner_rpm < 50.0 || r.corner_rpm > 3000.0)) {
    f.push_back(fmt::format("corner {:.0f} RPM outside 50-3000", r.corner_rpm));
  }
  if (r.winding_resistance < 0.0) f.push_back("negative winding resistance");
  for (std::size_t i = 0; i < r.fit.parameters.size(); ++i) {
    const FitParameter& p = r.fit.parameters[i];
    const double v = r.fit.values[i];
    if (v <= p.lower * (1 + 1e-6) || v >= p.upper * (1 - 1e-6)) {
      f.push_back(fmt::format("{} at a bound", p.key));
    }
  }
  if (r.chain_shaft_stiffness > 0.0 &&
      (r.chain_shaft_stiffness < 1.0 || r.chain_shaft_stiffness > 300.0)) {
    f.push_back(fmt::format("chain {:.3g} N m/rad outside 1-300", r.chain_shaft_stiffness));
  }
  if (!r.fit.identifiable) f.push_back("not identifiable");
  return f;
}

double pct(double predicted, double measured) {
  return 100.0 * (predicted - measured) / measured;
}

}  // namespace

SplitTable validate_splits(const Config& base, std::vector<Experiment> all,
                           const CalibrationBudget& budget) {
  if (all.size() < 2) {
    throw ConfigError(SourceLocation{"validate"}, "", "validate needs at least 2 experiments");
  }
  SplitTable t;
  t.experiments = std::move(all);
  t.models = prototype_models();
  const std::size_t n = t.experiments.size();
  std::vector<std::vector<std::size_t>> fitted_sets;
  for (std::size_t k = 0; k < n; ++k) fitted_sets.push_back({k});
  for (std::size_t k = 0; k < n; ++k) {
    std::vector<std::size_t> s;
    for (std::size_t i = 0; i < n; ++i) {
      if (i != k) s.push_back(i);
    }
    fitted_sets.push_back(s);
  }
  nlohmann::json jm = nlohmann::json::array();
  for (const PrototypeModel& m : t.models) {
    const Config mc = model_config(base, m);
    nlohmann::json js = nlohmann::json::array();
    for (const auto& fitted : fitted_sets) {
      SplitResult r;
      r.model = m.name;
      r.fitted = fitted;
      std::vector<Experiment> train;
      for (std::size_t i = 0; i < n; ++i) {
        if (std::find(fitted.begin(), fitted.end(), i) != fitted.end()) {
          train.push_back(t.experiments[i]);
        } else {
          r.held_out.push_back(i);
        }
      }
      r.fit = calibrate(mc, train, m.parameters, budget);
      for (const auto& e : t.experiments) r.predictions.push_back(predict(r.fit.config, e));
      const Config& fc = r.fit.config;
      r.G = read_parameter(fc, "transmission");
      if (m.generator == GeneratorModel::circuit) {
        const GeneratorCircuit g = generator_circuit(fc);
        r.efficiency = g.load_resistance / (g.winding_resistance + g.load_resistance);
        r.corner_rpm = to_rpm(corner_speed(g));
        r.winding_resistance = g.winding_resistance;
      } else {
        r.efficiency = rpm_per_rad_s * rpm_per_rad_s /
                       (fc.generator.power_constant * fc.generator.back_torque);
        r.corner_rpm = std::numeric_limits<double>::infinity();
      }
      if (m.chain) r.chain_shaft_stiffness = read_parameter(fc, "chain_shaft_stiffness");
      r.flags = plausibility_flags(r);

      nlohmann::json j;
      nlohmann::json names = nlohmann::json::array(), held = nlohmann::json::array();
      for (std::size_t i : r.fitted) names.push_back(t.experiments[i].name);
      for (std::size_t i : r.held_out) held.push_back(t.experiments[i].name);
      j["fitted_on"] = names;
      j["held_out"] = held;
      nlohmann::json fitted_values = nlohmann::json::object();
      for (std::size_t i = 0; i < r.fit.parameters.size(); ++i) {
        fitted_values[r.fit.parameters[i].key] = r.fit.values[i];
      }
      j["fitted"] = fitted_values;
      j["G_rad_per_m"] = r.G;
      j["generator_efficiency"] = r.efficiency;
      if (std::isfinite(r.corner_rpm)) j["corner_rpm"] = r.corner_rpm;
      if (m.chain) {  // docs/model.md §16: both sides, and the damping ratio held
        j["chain_shaft_stiffness_n_m_per_rad"] = r.chain_shaft_stiffness;
        j["chain_stiffness_n_per_m"] = fc.pto.chain_stiffness;
        j["chain_damping_n_s_per_m"] = fc.pto.chain_damping;
        j["chain_damping_ratio"] = kChainDampingRatio;
      }
      j["cost"] = r.fit.cost;
      j["identifiable"] = r.fit.identifiable;
      nlohmann::json rows = nlohmann::json::array();
      for (std::size_t i = 0; i < n; ++i) {
        const Experiment& e = t.experiments[i];
        const Prediction& p = r.predictions[i];
        nlohmann::json row = {
            {"name", e.name},
            {"held_out", std::find(r.held_out.begin(), r.held_out.end(), i) != r.held_out.end()},
            {"predicted_power_w", p.mean_power_w},
            {"predicted_rpm", p.mean_rpm}};
        if (e.mean_power_w) row["power_error_pct"] = pct(p.mean_power_w, *e.mean_power_w);
        if (e.mean_rpm) row["rpm_error_pct"] = pct(p.mean_rpm, *e.mean_rpm);
        rows.push_back(row);
      }
      j["experiments"] = rows;
      j["flags"] = r.flags;
      js.push_back(j);
      t.splits.push_back(std::move(r));
    }
    jm.push_back({{"model", m.name},
                  {"generator", m.generator == GeneratorModel::paper ? "paper" : "circuit"},
                  {"downstroke", m.downstroke == Rectifier::both ? "driven" : "free"},
                  {"chain", m.chain ? "compliant" : "rigid"},
                  {"splits", js}});
  }
  t.json["models"] = jm;
  t.json["budget"] = {{"starts", budget.starts},
                      {"evaluations_per_start", budget.evaluations_per_start}};
  return t;
}

}  // namespace wavebuoy
