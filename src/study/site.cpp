// Design for a site: the regular-wave optimum, then the annual-energy optimum started from it.
#include "wavebuoy/study/site.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <limits>
#include <memory>
#include <utility>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/stats/contour.hpp"

namespace wavebuoy {

const std::vector<std::string>& site_outputs() {
  static const std::vector<std::string> names = {"annual_energy_kwh", "aep_mean_power_w",
                                                 "aep_capture_width_ratio"};
  return names;
}

PeriodSource parse_period_source(std::string_view name) {
  if (name == "apd") return PeriodSource::apd;
  if (name == "dpd") return PeriodSource::dpd;
  throw ConfigError(SourceLocation{"period"}, "",
                    fmt::format("unknown period source '{}' (apd, dpd)", name));
}

const char* period_source_name(PeriodSource period) {
  return period == PeriodSource::dpd ? "dpd" : "apd";
}

ScatterTable read_site(const std::string& ndbc_path, const Config& design, PeriodSource period,
                       const std::string& label) {
  return scatter_table(read_stdmet(ndbc_path, label), {}, {}, site_scatter_options(design, period));
}

const std::vector<std::string>& design_load_outputs() {
  static const std::vector<std::string> names = {"tension_50yr_n", "torque_50yr_nm",
                                                 "del_tension_n", "del_torque_nm"};
  return names;
}

void enable_design_loads(DesignLoadsOptions& loads, const std::string& output) {
  const auto& n = design_load_outputs();
  if (output == n[0] || output == n[1]) loads.survival = true;
  if (output == n[2] || output == n[3]) loads.fatigue = true;
}

const std::vector<std::string>& site_problem_outputs() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n = site_outputs();
    n.insert(n.end(), design_load_outputs().begin(), design_load_outputs().end());
    return n;
  }();
  return names;
}

namespace {
std::string_view objective_name(std::string_view spec) {
  while (!spec.empty() && spec.front() == ' ') spec.remove_prefix(1);
  while (!spec.empty() && spec.back() == ' ') spec.remove_suffix(1);
  if (spec.substr(0, 4) == "max:" || spec.substr(0, 4) == "min:") spec.remove_prefix(4);
  return spec;
}
}  // namespace

bool names_site_output(std::string_view spec) {
  const std::string_view name = objective_name(spec);
  for (const auto& n : site_problem_outputs()) {
    if (n == name) return true;
  }
  return false;
}

Objective parse_site_objective(std::string_view spec, std::string_view label) {
  Objective o = parse_objective(spec, site_problem_outputs(), label);
  if (spec.find(':') == std::string_view::npos) {  // no max: / min:
    for (const auto& n : design_load_outputs()) {
      if (n == o.output) o.maximize = false;
    }
  }
  return o;
}

void prepare_design_loads(DesignLoadsOptions& loads, const std::string& ndbc_path,
                          const Config& base, PeriodSource period) {
  if (loads.survival) {
    check_survival_options(loads.extremes);
    const SiteSeaStates rec = read_site_sea_states(ndbc_path, base, period);
    stats::ContourOptions co;
    co.return_period_years = loads.extremes.return_period_years;
    co.sea_state_s = loads.extremes.sea_state_duration_s;
    const stats::Contour contour = stats::environmental_contour(rec.hm0, rec.te, co);
    loads.contour_hm0 = contour.hm0_m;
    loads.contour_te = contour.te_s;
  }
  if (loads.fatigue) check_site_loads_options(loads.loads);
}

SiteStudy prepare_site_study(const SiteStudyOptions& s, const Config& base,
                             const std::vector<std::string>& outputs, const std::string& label) {
  if (s.ndbc.empty()) {
    throw ConfigError(
        SourceLocation{label}, "",
        fmt::format("the site outputs ({}) need {}", fmt::join(site_problem_outputs(), ", "),
                    s.python_names ? "ndbc=PATH" : "--ndbc FILE"));
  }
  const PeriodSource period = parse_period_source(s.period);
  SiteStudy st{read_site(s.ndbc, base, period, s.python_names ? "ndbc" : "--ndbc"), {}, {}};
  st.loads.extremes.points = s.survival_points;
  st.loads.extremes.seeds = s.survival_seeds;
  st.loads.extremes.duration = s.survival_duration;
  st.loads.extremes.return_period_years = s.return_period;
  st.loads.loads.duration = s.fatigue_duration;
  st.loads.loads.m = s.fatigue_m;
  for (const auto& out : outputs) enable_design_loads(st.loads, out);
  prepare_design_loads(st.loads, s.ndbc, base, period);
  st.aep.seeds = s.aep_seeds;
  st.aep.duration = s.aep_duration;
  st.aep.duration_label = s.python_names ? fmt::format("aep_duration={}", s.aep_duration)
                                         : fmt::format("--aep-duration {}", s.aep_duration);
  st.aep.seeds_label = s.python_names ? fmt::format("aep_seeds={}", s.aep_seeds)
                                      : fmt::format("--aep-seeds {}", s.aep_seeds);
  check_aep_options(base, st.table, st.aep);
  return st;
}

SimulationProblem site_problem(const Config& base, const std::vector<DesignParameter>& parameters,
                               const Objective& objective,
                               const std::vector<Constraint>& constraints, const SiteStudy& study) {
  return SimulationProblem(base, parameters, objective, constraints,
                           site_evaluator(study.table, study.aep, study.loads));
}

nlohmann::json site_study_json(const SiteStudyOptions& s) {
  return {{"ndbc", s.ndbc},
          {"period_source", s.period},
          {"seeds", s.aep_seeds},
          {"duration_s", s.aep_duration}};
}

DesignEvaluator site_evaluator(const ScatterTable& site, const AepOptions& aep,
                               const DesignLoadsOptions& loads) {
  auto table = std::make_shared<const ScatterTable>(site);
  // The site's sea states are the same for every design: each is synthesised once for the
  // whole search (unless the caller brings its own cache).
  auto seas = std::make_shared<SeaCache>();
  return [table, aep, seas, loads](const Config& design) {
    AepOptions o = aep;
    if (o.seas == nullptr) o.seas = seas.get();
    const AepResult r = annual_energy(design, *table, o);
    Figures f;
    f.has_summary = false;
    const auto& names = site_outputs();
    f.extra = {
        {names[0], r.aep_kwh}, {names[1], r.mean_power_w}, {names[2], r.capture_width_ratio}};
    // The summary outputs at the site (peaks: the worst run), so that constraints on them work.
    f.extra.insert(f.extra.end(), r.outputs.begin(), r.outputs.end());
    // docs/model.md §19.7: the design loads, each a study of this design (no files; threads as
    // the annual energy's).
    const auto& dl = design_load_outputs();
    if (loads.survival) {
      SurvivalOptions so = loads.extremes;
      so.threads = aep.threads;
      so.runs_out.clear();
      const SurvivalResult s =
          run_survival_on_contour(design, loads.contour_hm0, loads.contour_te, so);
      f.extra.emplace_back(dl[0], s.design[static_cast<std::size_t>(Response::tension)]);
      f.extra.emplace_back(dl[1], s.design[static_cast<std::size_t>(Response::torque)]);
    }
    if (loads.fatigue) {
      SiteLoadsOptions lo = loads.loads;
      lo.threads = aep.threads;
      lo.runs_out.clear();
      const SiteLoadsResult l = run_site_loads(design, *table, lo);
      f.extra.emplace_back(dl[2], l.lifetime_del_tension);
      f.extra.emplace_back(dl[3], l.lifetime_del_torque);
    }
    return f;
  };
}

SiteOptimizeResult optimize_site(const Config& base, const ScatterTable& site,
                                 const std::vector<DesignParameter>& parameters,
                                 const std::vector<Constraint>& constraints,
                                 const SiteOptimizeOptions& options) {
  // The site's runs as the options give them, checked once (errors of the options, not invalid
  // designs).
  check_aep_options(base, site, options.aep);
  SimulationProblem problem(base, parameters,
                            parse_objective("max:annual_energy_kwh", site_outputs()), constraints,
                            site_evaluator(site, options.aep, options.loads));
  // First the regular-wave optimum (cheap), then the site optimum, started from it.
  SimulationProblem regular(base, parameters, parse_objective("mean_power"), {});
  OptimizeOptions ro = options.run;
  ro.max_evaluations = options.regular_evaluations;
  ro.initial.clear();
  OptimizeResult reg = optimize(regular, ro);
  OptimizeOptions so = options.run;
  so.initial = {reg.best.x};
  OptimizeResult r = optimize(problem, so);
  // The start design: the regular optimum (nlopt evaluates it first).
  const double reg_aep = r.history.front().objective;
  const double gain = 100.0 * (r.best.objective / reg_aep - 1.0);
  const SiteOptimizeResult::Convergence conv = search_convergence(r.history);
  return SiteOptimizeResult{std::move(problem),
                            std::move(r),
                            std::move(regular),
                            std::move(reg),
                            options.aep,
                            reg_aep,
                            gain,
                            conv};
}

SiteOptimizeResult::Convergence search_convergence(const std::vector<Evaluation>& history) {
  SiteOptimizeResult::Convergence c;
  c.evaluations = history.size();
  c.at = (8 * c.evaluations + 9) / 10;  // ceil(0.8 n)
  double best_at = std::numeric_limits<double>::quiet_NaN();
  double best = best_at;
  for (std::size_t i = 0; i < history.size(); ++i) {
    const Evaluation& e = history[i];
    if (e.feasible && !(e.objective <= best)) best = e.objective;  // NaN best: the first
    if (i + 1 == c.at) best_at = best;
  }
  c.best_at_kwh = best_at;
  c.last_gain_kwh = best - best_at;
  c.last_gain_pct = 100.0 * c.last_gain_kwh / best_at;
  return c;
}

nlohmann::json site_optimize_json(const SiteOptimizeResult& s, const std::string& ndbc,
                                  PeriodSource period) {
  nlohmann::json j = optimize_to_json(s.result, s.problem);
  nlohmann::json reg_design = nlohmann::json::object();
  const auto& keys = s.regular_problem.keys();
  for (std::size_t i = 0; i < keys.size(); ++i) reg_design[keys[i]] = s.regular.best.x[i];
  j["site"] = {{"ndbc", ndbc},
               {"period_source", period_source_name(period)},
               {"seeds", s.aep.seeds},
               {"duration_s", s.aep.duration}};
  j["regular_wave_optimum"] = {{"best", reg_design},
                               {"mean_electrical_power_w", s.regular.best.objective},
                               {"annual_energy_kwh", s.regular_aep_kwh}};
  j["gain_over_regular_wave_optimum_pct"] = s.gain_pct;
  const SiteOptimizeResult::Convergence& c = s.convergence;
  j["convergence"] = {{"evaluations", c.evaluations},
                      {"at_evaluation", c.at},
                      {"best_at_kwh", c.best_at_kwh},
                      {"last_20pct_gain_kwh", c.last_gain_kwh},
                      {"last_20pct_gain_pct", c.last_gain_pct}};
  return j;
}

std::string site_optimize_to_text(const SiteOptimizeResult& s) {
  std::string text = optimize_to_text(s.result, s.problem);
  std::string d;
  const auto& keys = s.regular_problem.keys();
  for (std::size_t i = 0; i < keys.size(); ++i) {
    d += fmt::format("{}{} = {:.4g}", i ? ", " : "", keys[i], s.regular.best.x[i]);
  }
  text += fmt::format(
      "regular-wave optimum ({}; {:.2f} W in the configured wave): {:.1f} kWh/yr at the site\n"
      "site optimum: {:.1f} kWh/yr, {:+.2f} % over the regular-wave optimum\n",
      d, s.regular.best.objective, s.regular_aep_kwh, s.result.best.objective, s.gain_pct);
  const SiteOptimizeResult::Convergence& c = s.convergence;
  text += fmt::format(
      "convergence: {:.1f} kWh/yr after {} of {} evaluations; the last 20 % added {:.3g} kWh/yr "
      "({:+.3g} %)\n",
      c.best_at_kwh, c.at, c.evaluations, c.last_gain_kwh, c.last_gain_pct);
  return text;
}

}  // namespace wavebuoy
