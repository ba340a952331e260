// Design for a site (`wavebuoy optimize --objective aep`, Python `optimize(objective="aep")`):
// the design parameters tuned to the annual energy at a measured site (matrix.hpp's
// annual_energy over the occupied sea states of its scatter table), warm-started from the same
// parameters optimized for the configured regular wave, with the gain over that regular-wave
// optimum reported.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/sea/ndbc.hpp"
#include "wavebuoy/study/matrix.hpp"
#include "wavebuoy/study/optimize.hpp"
#include "wavebuoy/study/problem.hpp"
#include "wavebuoy/study/survival.hpp"

namespace wavebuoy {

// The outputs a site evaluation adds (Figures::extra; no run summary): "annual_energy_kwh",
// "aep_mean_power_w", "aep_capture_width_ratio". Constraints may name them
// (parse_constraint(spec, site_outputs())).
const std::vector<std::string>& site_outputs();

// "apd" / "dpd" <-> PeriodSource. parse_period_source throws ConfigError (at "period") for
// anything else.
PeriodSource parse_period_source(std::string_view name);
const char* period_source_name(PeriodSource period);

// A site's NDBC stdmet record as a scatter table on the IEC default bins, Te converted from the
// record's APD or DPD with the spectral shape of the design (site_scatter_options). Throws
// IoError / ConfigError as read_stdmet.
ScatterTable read_site(const std::string& ndbc_path, const Config& design, PeriodSource period,
                       const std::string& label = "");

// Design for survival (docs/model.md §19.7): the design loads a site evaluation may add to
// site_outputs(), each from a study of its own per design: "tension_50yr_n" and
// "torque_50yr_nm" (the contour method's design chain tension and shaft torque, §19.5, at the
// options' return period, 50 years by default), "del_tension_n" and "del_torque_nm" (the
// lifetime 1 Hz DEL, §19.6).
const std::vector<std::string>& design_load_outputs();
struct DesignLoadsOptions {
  bool survival = false;  // add tension_50yr_n, torque_50yr_nm
  bool fatigue = false;   // add del_tension_n, del_torque_nm
  // The site's contour (computed once for the whole search).
  std::vector<double> contour_hm0, contour_te;
  // Cheaper than `wavebuoy survival`'s defaults, for a search (docs/guide/survival.md states
  // what they cost in accuracy): 8 points, 2 seeds of 30 minutes.
  SurvivalOptions extremes = [] {
    SurvivalOptions o;
    o.points = 8;
    o.seeds = 2;
    o.duration = 1800.0;
    return o;
  }();
  SiteLoadsOptions loads = [] {
    SiteLoadsOptions o;
    o.duration = 600.0;
    return o;
  }();
};
// Whether a constraint or objective names one of design_load_outputs(): which studies to add.
void enable_design_loads(DesignLoadsOptions& loads, const std::string& output);

// What the objectives and constraints of a site problem may name: site_outputs(), then
// design_load_outputs() (and, as always, the summary outputs).
const std::vector<std::string>& site_problem_outputs();
// Whether an objective spec ("min:tension_50yr_n", "annual_energy_kwh", ...) names one of
// site_problem_outputs().
bool names_site_output(std::string_view spec);
// parse_objective over site_problem_outputs(), except that a design load named without max: or
// min: is minimised (a load is what a designer keeps down). Throws ConfigError listing the valid
// outputs for an unknown name.
Objective parse_site_objective(std::string_view spec, std::string_view label = "objective");
// Readies `loads` for a search at the site of `ndbc_path`: checks the options of the studies
// enabled, and for loads.survival computes the site's contour once (read_site_sea_states,
// environmental_contour at loads.extremes' return period and sea-state duration). Throws
// ConfigError / IoError.
void prepare_design_loads(DesignLoadsOptions& loads, const std::string& ndbc_path,
                          const Config& base, PeriodSource period);

// An evaluator of designs at the site: annual_energy(design, site, aep) as the site_outputs(),
// plus the design loads `loads` asks for.
DesignEvaluator site_evaluator(const ScatterTable& site, const AepOptions& aep,
                               const DesignLoadsOptions& loads = {});

// A site problem as `optimize --objective OUTPUT` and `pareto` give it (docs/guide/survival.md):
// the site, its annual-energy runs and the design-load studies' settings.
struct SiteStudyOptions {
  std::string ndbc;  // the site's NDBC stdmet file
  std::string period = "apd";
  int aep_seeds = 1;
  double aep_duration = 1200.0;
  int survival_points = 8, survival_seeds = 2;
  double survival_duration = 1800.0, return_period = 50.0;
  double fatigue_duration = 600.0, fatigue_m = 4.0;
  bool python_names = false;  // errors name aep_duration=... rather than --aep-duration ...
};
struct SiteStudy {
  ScatterTable table;
  AepOptions aep;
  DesignLoadsOptions loads;  // the studies `outputs` name, ready (prepare_design_loads)
};
// Reads the site and readies the studies that `outputs` (the objectives' and constraints'
// outputs) name. Throws ConfigError (at `label`; no ndbc, bad options) or IoError.
SiteStudy prepare_site_study(const SiteStudyOptions& options, const Config& base,
                             const std::vector<std::string>& outputs, const std::string& label);
// The problem of `parameters` at the study's site: site_evaluator(table, aep, loads).
SimulationProblem site_problem(const Config& base, const std::vector<DesignParameter>& parameters,
                               const Objective& objective,
                               const std::vector<Constraint>& constraints, const SiteStudy& study);
// The "site" block of a site problem's JSON: {ndbc, period_source, seeds, duration_s}.
nlohmann::json site_study_json(const SiteStudyOptions& options);

struct SiteOptimizeOptions {
  // The site search (method, stages, budget, seed, threads). Its `initial` is replaced by the
  // regular-wave optimum.
  OptimizeOptions run;
  // Budget of the regular-wave optimum (max mean electrical power in the configured wave), which
  // otherwise uses `run`'s method, stages and seed, without constraints.
  std::size_t regular_evaluations = 500;
  // Per design at the site: seeds per occupied sea state, seconds per run, threads (0 = all
  // cores; deterministic for any count).
  AepOptions aep;
  // The design loads the constraints may name (design_load_outputs()).
  DesignLoadsOptions loads;
};

struct SiteOptimizeResult {
  SimulationProblem problem;  // the site problem: max annual_energy_kwh, with the constraints
  OptimizeResult result;      // the site search; with nlopt its first evaluation is the start
  SimulationProblem regular_problem;  // max mean electrical power in the configured wave
  OptimizeResult regular;             // the regular-wave optimum
  AepOptions aep;                     // as used for every site evaluation
  // The annual energy of the site search's first evaluated design: with method nlopt, the
  // regular-wave optimum at the site. (method grid takes no start design: it is then the first
  // grid point's.)
  double regular_aep_kwh = 0.0;
  double gain_pct = 0.0;  // 100 (result.best.objective / regular_aep_kwh - 1)
  // The search's own convergence: the best feasible annual energy after the first 80 % of the
  // evaluations (ceil(0.8 n), n = result.history.size()) and what the last 20 % added to it
  // (0 when they found nothing better; NaN when no design was feasible by then).
  struct Convergence {
    std::size_t evaluations = 0;  // n
    std::size_t at = 0;           // ceil(0.8 n)
    double best_at_kwh = 0.0;     // best after `at` evaluations
    double last_gain_kwh = 0.0;   // result.best.objective - best_at_kwh
    double last_gain_pct = 0.0;   // 100 last_gain_kwh / best_at_kwh
  } convergence;
};

// SiteOptimizeResult::Convergence of a search's history (maximised objective).
SiteOptimizeResult::Convergence search_convergence(const std::vector<Evaluation>& history);

// Optimizes `parameters` for the configured regular wave (cheap), then for the annual energy at
// `site` subject to `constraints` (which may name site_outputs()), started from the regular-wave
// optimum. Throws ConfigError as optimize() and annual_energy() (e.g. aep.seeds < 1, no
// parameters, an unknown method).
SiteOptimizeResult optimize_site(const Config& base, const ScatterTable& site,
                                 const std::vector<DesignParameter>& parameters,
                                 const std::vector<Constraint>& constraints,
                                 const SiteOptimizeOptions& options);

// `optimize --objective aep --json`: optimize_to_json of the site search plus "site" {ndbc (as
// given), period_source, seeds, duration_s}, "regular_wave_optimum" {best, mean_electrical_power_w,
// annual_energy_kwh}, "gain_over_regular_wave_optimum_pct" and "convergence" {evaluations,
// at_evaluation, best_at_kwh, last_20pct_gain_kwh, last_20pct_gain_pct}.
nlohmann::json site_optimize_json(const SiteOptimizeResult& result, const std::string& ndbc,
                                  PeriodSource period);
// The text report: optimize_to_text of the site search, then the regular-wave optimum and the
// gain.
std::string site_optimize_to_text(const SiteOptimizeResult& result);

}  // namespace wavebuoy
