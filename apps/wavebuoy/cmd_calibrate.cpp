// `wavebuoy calibrate` and `wavebuoy validate` (docs/model.md §7).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "cli_common.hpp"
#include "commands.hpp"
#include "wavebuoy/study/calibrate.hpp"

namespace wavebuoy::cli {

namespace {

std::string percent(double predicted, double measured) {
  return fmt::format("{:+.2f} %", 100.0 * (predicted - measured) / measured);
}

void print_fit(const CalibrationResult& r, const std::vector<Experiment>& used) {
  fmt::print("fitted parameters ({} model evaluations, cost {:.3g}):\n", r.evaluations, r.cost);
  for (std::size_t i = 0; i < r.parameters.size(); ++i) {
    const auto& p = r.parameters[i];
    fmt::print("  {:<28} {:12.6g}   (bounds {:g} .. {:g}){}\n", p.key, r.values[i], p.lower,
               p.upper,
               (r.values[i] <= p.lower * (1 + 1e-6) || r.values[i] >= p.upper * (1 - 1e-6))
                   ? "  at a bound"
                   : "");
  }
  fmt::print("fit on {} experiment(s):\n", used.size());
  fmt::print("  {:<16} {:>12} {:>12} {:>10}   {:>10} {:>10} {:>10}\n", "experiment", "P meas [W]",
             "P model [W]", "error", "RPM meas", "RPM model", "error");
  for (std::size_t i = 0; i < used.size(); ++i) {
    const Experiment& e = used[i];
    const Prediction& p = r.predictions[i];
    fmt::print("  {:<16} {:>12} {:>12.2f} {:>10}   {:>10} {:>10.2f} {:>10}\n", e.name,
               e.mean_power_w ? fmt::format("{:.2f}", *e.mean_power_w) : "-", p.mean_power_w,
               e.mean_power_w ? percent(p.mean_power_w, *e.mean_power_w) : "",
               e.mean_rpm ? fmt::format("{:.2f}", *e.mean_rpm) : "-", p.mean_rpm,
               e.mean_rpm ? percent(p.mean_rpm, *e.mean_rpm) : "");
  }
  if (!r.identifiable) {
    fmt::print("warning: {}\n", r.identifiability_note);
    std::cerr << "wavebuoy: warning: " << r.identifiability_note << '\n';
  }
}

std::vector<Experiment> select(const std::vector<Experiment>& all, const std::string& names) {
  if (names.empty()) return all;
  std::vector<Experiment> out;
  std::size_t start = 0;
  while (start <= names.size()) {
    const std::size_t comma = names.find(',', start);
    const std::string name =
        names.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    start = comma == std::string::npos ? names.size() + 1 : comma + 1;
    bool found = false;
    for (const auto& e : all) {
      if (e.name == name) {
        out.push_back(e);
        found = true;
      }
    }
    if (!found) {
      throw ConfigError(SourceLocation{"--use " + names}, "", "no experiment named '" + name + "'");
    }
  }
  return out;
}

struct CalibrateOptions {
  ConfigOptions config;
  std::string experiments, fit = "transmission,generator.power_constant", use;
  bool json = false;
};

void run_calibrate(const CalibrateOptions& o) {
  const std::vector<FitParameter> params = parse_fit_list(o.fit, "--fit");
  const Config base = o.config.build();
  const std::vector<Experiment> all = o.experiments.empty()
                                          ? paper_experiments()
                                          : read_experiments(o.experiments, "--experiments");
  const std::vector<Experiment> used = select(all, o.use);
  const CalibrationResult r = calibrate(base, used, params);
  if (o.json) {
    std::cout << calibration_to_json(r, used).dump(2) << '\n';
    if (!r.identifiable) std::cerr << "wavebuoy: warning: " << r.identifiability_note << '\n';
  } else {
    print_fit(r, used);
  }
}

struct ValidateOptions {
  ConfigOptions config;
  std::string experiments;
  bool json = false;
  bool splits = false;
  int starts = 5, evaluations = 300;
};

std::string cell_pct(double v) {
  return std::isfinite(v) ? fmt::format("{:+.1f}", v) : "-";
}

// validate --splits (docs/model.md §15): one line per split and model, the held-out errors first.
void print_splits(const SplitTable& t) {
  const auto& ex = t.experiments;
  fmt::print(
      "validate --splits: every split of the {} experiments, fit on the listed ones, the others "
      "held out (errors in %, [brackets] = fitted, not held out)\n",
      ex.size());
  for (std::size_t i = 0; i < ex.size(); ++i) {
    fmt::print("  E{} = {}: {}{}\n", i + 1, ex[i].name,
               ex[i].mean_power_w ? fmt::format("{:.2f} W", *ex[i].mean_power_w) : "",
               ex[i].mean_rpm ? fmt::format(", {:.2f} RPM", *ex[i].mean_rpm) : " (no RPM)");
  }
  fmt::print("\n{:<21} {:<8}", "model", "fit on");
  for (std::size_t i = 0; i < ex.size(); ++i)
    fmt::print(" {:>8} {:>8}", fmt::format("E{} P", i + 1), fmt::format("E{} RPM", i + 1));
  fmt::print("  {:>7} {:>6} {:>7} {:>7}  {}\n", "G", "eff", "corner", "k_s", "flags");
  for (const SplitResult& r : t.splits) {
    std::string fit;
    for (std::size_t i : r.fitted) fit += (fit.empty() ? "E" : "+E") + std::to_string(i + 1);
    fmt::print("{:<21} {:<8}", r.model, fit);
    for (std::size_t i = 0; i < ex.size(); ++i) {
      const bool held = std::find(r.held_out.begin(), r.held_out.end(), i) != r.held_out.end();
      const Prediction& p = r.predictions[i];
      auto show = [&](const std::optional<double>& m, double v) {
        if (!m) return std::string("-");
        const std::string c = cell_pct(100.0 * (v - *m) / *m);
        return held ? c : "[" + c + "]";
      };
      fmt::print(" {:>8} {:>8}", show(ex[i].mean_power_w, p.mean_power_w),
                 show(ex[i].mean_rpm, p.mean_rpm));
    }
    const std::string flags = [&] {
      std::string f;
      for (const auto& x : r.flags) f += (f.empty() ? "" : "; ") + x;
      return f;
    }();
    fmt::print(
        "  {:>7.1f} {:>6.3f} {:>7} {:>7}  {}\n", r.G, r.efficiency,
        std::isfinite(r.corner_rpm) ? fmt::format("{:.0f}", r.corner_rpm) : "inf",
        r.chain_shaft_stiffness > 0.0 ? fmt::format("{:.3g}", r.chain_shaft_stiffness) : "rigid",
        flags);
  }
  fmt::print(
      "(k_s = the compliant chain's shaft-side stiffness k_c/G^2 [N m/rad], docs/model.md "
      "§16, at a damping ratio of 0.1)\n");
}

// Calibrate on the first experiment (10 cm, I = 0.10), predict the others, report honestly.
void run_validate(const ValidateOptions& o) {
  const std::vector<Experiment> all = o.experiments.empty()
                                          ? paper_experiments()
                                          : read_experiments(o.experiments, "--experiments");
  if (all.size() < 2) {
    throw ConfigError(SourceLocation{o.experiments}, "", "validate needs at least 2 experiments");
  }
  if (o.splits) {
    const SplitTable t = validate_splits(o.config.build(), all, {o.starts, o.evaluations});
    if (o.json) {
      std::cout << t.json.dump(2) << '\n';
    } else {
      print_splits(t);
    }
    return;
  }
  const Validation v = validate_prototype(o.config.build(), all);
  const auto& params = v.parameters;
  const auto& fit = v.fit;
  const auto& pred = v.predictions;
  const nlohmann::json& j = v.json;
  const Experiment &a = all[0], &b = all[1];
  if (o.json) {
    std::cout << j.dump(2) << '\n';
    return;
  }
  fmt::print("calibrated on {} (fit G = n GR / r and K_P; everything else as configured):\n",
             a.name);
  for (std::size_t i = 0; i < params.size(); ++i) {
    fmt::print("  {:<28} {:12.6g}\n", params[i].key, fit.values[i]);
  }
  if (!fit.identifiable) fmt::print("  warning: {}\n", fit.identifiability_note);
  fmt::print("\n  {:<16} {:>9} {:>12} {:>12} {:>10}   {:>10} {:>10} {:>10}\n", "experiment", "",
             "P meas [W]", "P model [W]", "error", "RPM meas", "RPM model", "error");
  for (std::size_t i = 0; i < all.size(); ++i) {
    const Experiment& e = all[i];
    fmt::print("  {:<16} {:>9} {:>12} {:>12.2f} {:>10}   {:>10} {:>10.2f} {:>10}\n", e.name,
               i == 0 ? "(fit)" : "held out",
               e.mean_power_w ? fmt::format("{:.2f}", *e.mean_power_w) : "-", pred[i].mean_power_w,
               e.mean_power_w ? percent(pred[i].mean_power_w, *e.mean_power_w) : "",
               e.mean_rpm ? fmt::format("{:.2f}", *e.mean_rpm) : "-", pred[i].mean_rpm,
               e.mean_rpm ? percent(pred[i].mean_rpm, *e.mean_rpm) : "");
  }
  if (j.contains("ratios")) {
    const auto& r = j["ratios"];
    fmt::print(
        "\n  {} -> {}: RPM {:+.2f} % measured, {:+.2f} % predicted; power {:+.2f} % "
        "measured, {:+.2f} % predicted\n",
        a.name, b.name, r["rpm_increase_measured_pct"].get<double>(),
        r["rpm_increase_predicted_pct"].get<double>(),
        r["power_increase_measured_pct"].get<double>(),
        r["power_increase_predicted_pct"].get<double>());
  }
}

}  // namespace

void add_calibrate_commands(CLI::App& app) {
  auto c = std::make_shared<CalibrateOptions>();
  c->config.base_overrides = prototype_overrides();
  auto* cal = app.add_subcommand(
      "calibrate",
      "Fit unknown prototype parameters to bench measurements by least squares (NLopt BOBYQA)");
  c->config.add_to(*cal);
  cal->add_option("--experiments", c->experiments,
                  "Experiments CSV (name, amplitude_m, frequency_hz, inertia_kgm2, mean_power_w, "
                  "mean_rpm); default: the paper's measurements");
  cal->add_option("--fit", c->fit,
                  "Parameters to fit: KEY or KEY=LO:HI, comma-separated; 'transmission' is "
                  "G = n GR / r")
      ->capture_default_str();
  cal->add_option("--use", c->use, "Fit only these experiments (names, comma-separated)");
  cal->add_flag("--json", c->json, "Print the result as JSON");
  cal->callback([c] { run_calibrate(*c); });

  auto v = std::make_shared<ValidateOptions>();
  v->config.base_overrides = prototype_overrides();
  auto* val = app.add_subcommand(
      "validate",
      "Calibrate on the 10 cm / I = 0.10 experiment, predict the others, report the errors");
  v->config.add_to(*val);
  val->add_option("--experiments", v->experiments, "Experiments CSV (default: the paper's)");
  val->add_flag("--json", v->json, "Print the result as JSON");
  val->add_flag("--splits", v->splits,
                "Every split of the experiments (fit on one, predict the others; fit on all but "
                "one, predict it) for the paper and circuit generators and both downstroke modes "
                "(docs/model.md §15)");
  val->add_option("--starts", v->starts, "--splits: optimizer starts per fit (1-5)")
      ->check(CLI::Range(1, 5))
      ->capture_default_str();
  val->add_option("--max-evals", v->evaluations,
                  "--splits: model evaluations per start (at least 2 d + 2 for d parameters)")
      ->capture_default_str();
  val->callback([v] { run_validate(*v); });
}

}  // namespace wavebuoy::cli
