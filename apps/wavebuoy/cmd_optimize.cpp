// `wavebuoy optimize` (grid or NLopt global + local, with constraints) and `wavebuoy pareto`
// (NSGA-II front of two outputs).
#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "commands.hpp"
#include "plot.hpp"
#include "wavebuoy/io/io.hpp"
#include "wavebuoy/report/report.hpp"
#include "wavebuoy/stats/contour.hpp"
#include "wavebuoy/study/optimize.hpp"
#include "wavebuoy/study/site.hpp"

namespace wavebuoy::cli {

namespace {

// The options of the site studies (site.hpp's SiteStudyOptions), as optimize and pareto take them.
void add_site_study_options(CLI::App& sub, SiteStudyOptions& s, const std::string& site_label) {
  sub.add_option("--ndbc", s.ndbc,
                 site_label +
                     ": the site's NDBC standard meteorological file (its sea states as "
                     "JONSWAP/PM seas, wave.gamma)");
  sub.add_option("--period", s.period, site_label + ": Te from APD or DPD")
      ->check(CLI::IsMember({"apd", "dpd"}))
      ->capture_default_str();
  sub.add_option("--aep-seeds", s.aep_seeds, site_label + ": seeds per sea state")
      ->capture_default_str();
  sub.add_option("--aep-duration", s.aep_duration, site_label + ": seconds simulated per sea state")
      ->capture_default_str();
  sub.add_option("--survival-points", s.survival_points,
                 "tension_50yr_n / torque_50yr_nm: contour points per design")
      ->capture_default_str();
  sub.add_option("--survival-seeds", s.survival_seeds,
                 "tension_50yr_n / torque_50yr_nm: seeds per contour point")
      ->capture_default_str();
  sub.add_option("--survival-duration", s.survival_duration,
                 "tension_50yr_n / torque_50yr_nm: seconds per run")
      ->capture_default_str();
  sub.add_option("--return-period", s.return_period,
                 "tension_50yr_n / torque_50yr_nm: the contour's return period [years]")
      ->capture_default_str();
  sub.add_option("--fatigue-duration", s.fatigue_duration,
                 "del_tension_n / del_torque_nm: seconds per sea state")
      ->capture_default_str();
  sub.add_option("--fatigue-m", s.fatigue_m,
                 "del_tension_n / del_torque_nm: the S-N slope of the DEL")
      ->capture_default_str();
}

struct OptimizeCommandOptions {
  ConfigOptions config;
  std::vector<std::string> params;
  std::string objective = "mean_power";
  std::vector<std::string> constraints;
  OptimizeOptions run;
  bool json = false;
  std::string history;
  // --objective aep (or any site output): the site and its studies.
  SiteStudyOptions site;
  std::string report;
};

// Tunes the design to the site's climate, and reports the gain over the regular-wave optimum
// (the same parameters optimized for the configured regular wave, then taken to the site):
// site.hpp's optimize_site.
void run_site_optimize(const OptimizeCommandOptions& o) {
  if (o.site.ndbc.empty()) {
    throw ConfigError(SourceLocation{"--objective aep"}, "", "the annual energy needs --ndbc FILE");
  }
  const Config base = o.config.build();
  const PeriodSource period = parse_period_source(o.site.period);
  std::vector<DesignParameter> params;
  for (const auto& p : o.params) params.push_back(parse_parameter(p, "--param"));
  // docs/model.md §19.7: constraints may name the design loads, each a study per design.
  std::vector<Constraint> constraints;
  std::vector<std::string> named;
  for (const auto& c : o.constraints) {
    constraints.push_back(parse_constraint(c, site_problem_outputs(), "--constraint"));
    named.push_back(constraints.back().output);
  }
  SiteStudy st = prepare_site_study(o.site, base, named, "--objective aep");
  SiteOptimizeOptions so;
  so.loads = std::move(st.loads);
  so.run = o.run;
  so.aep = st.aep;
  const ScatterTable& site = st.table;
  const SiteOptimizeResult r = optimize_site(base, site, params, constraints, so);
  if (!o.history.empty()) write_file_atomic(o.history, history_to_csv(r.result, r.problem));
  if (!o.report.empty()) {
    report::write_report(
        o.report,
        {report::Document{"optimize", true, site_optimize_json(r, o.site.ndbc, period), {}},
         report::Document{o.history.empty() ? "history" : o.history, false, nullptr,
                          csv_rows(history_to_csv(r.result, r.problem))}});
  }
  if (o.json) {
    std::cout << site_optimize_json(r, o.site.ndbc, period).dump(2) << '\n';
    return;
  }
  std::cout << site_optimize_to_text(r);
}

// `optimize --objective OUTPUT` with a site output (annual_energy_kwh, tension_50yr_n, ...): the
// search over the site problem itself (no regular-wave warm start); a bare design load is
// minimised.
void run_site_objective_optimize(const OptimizeCommandOptions& o) {
  const Config base = o.config.build();
  std::vector<DesignParameter> params;
  for (const auto& p : o.params) params.push_back(parse_parameter(p, "--param"));
  const Objective objective = parse_site_objective(o.objective, "--objective");
  std::vector<Constraint> constraints;
  std::vector<std::string> named{objective.output};
  for (const auto& c : o.constraints) {
    constraints.push_back(parse_constraint(c, site_problem_outputs(), "--constraint"));
    named.push_back(constraints.back().output);
  }
  const SimulationProblem problem =
      site_problem(base, params, objective, constraints,
                   prepare_site_study(o.site, base, named, "--objective " + o.objective));
  const OptimizeResult r = optimize(problem, o.run);
  nlohmann::json doc = optimize_to_json(r, problem);
  doc["site"] = site_study_json(o.site);
  if (!o.history.empty()) write_file_atomic(o.history, history_to_csv(r, problem));
  if (!o.report.empty()) {
    report::write_report(
        o.report, {report::Document{"optimize", true, doc, {}},
                   report::Document{o.history.empty() ? "history" : o.history, false, nullptr,
                                    csv_rows(history_to_csv(r, problem))}});
  }
  if (o.json) {
    std::cout << doc.dump(2) << '\n';
  } else {
    std::cout << optimize_to_text(r, problem);
  }
}

struct ParetoCommandOptions {
  ConfigOptions config;
  std::vector<std::string> params;
  std::vector<std::string> objectives;
  std::vector<std::string> constraints;
  ParetoOptions run;
  std::string out;
  std::string plot;
  bool json = false;
  std::string report;
  // Objectives or constraints naming a site output (annual_energy_kwh, tension_50yr_n, ...).
  SiteStudyOptions site;
};

void run_optimize_command(const OptimizeCommandOptions& o) {
  check_output("--history", o.history);
  check_output("--report", o.report);
  if (o.objective == "aep") {
    run_site_optimize(o);
    return;
  }
  if (names_site_output(o.objective)) {
    run_site_objective_optimize(o);
    return;
  }
  const SimulationProblem problem = make_design_problem(
      o.config.build(), o.params, parse_objective(o.objective, {}, "--objective"), o.constraints,
      {}, {}, kSpecLabels);
  const OptimizeResult r = optimize(problem, o.run);
  if (!o.history.empty()) write_file_atomic(o.history, history_to_csv(r, problem));
  if (!o.report.empty()) {
    report::write_report(
        o.report, {report::Document{"optimize", true, optimize_to_json(r, problem), {}},
                   report::Document{o.history.empty() ? "history" : o.history, false, nullptr,
                                    csv_rows(history_to_csv(r, problem))}});
  }
  if (o.json) {
    std::cout << optimize_to_json(r, problem).dump(2) << '\n';
  } else {
    std::cout << optimize_to_text(r, problem);
  }
}

// "peak_tension_n" -> "peak tension [N]".
std::string axis_label(const std::string& output) {
  const SummaryOutput* o = find_summary_output(output);
  std::string name = output;
  if (o != nullptr) {
    const std::size_t u = name.rfind('_');
    if (u != std::string::npos && name.size() - u <= 2) name.resize(u);
  }
  for (char& c : name) c = c == '_' ? ' ' : c;
  return fmt::format("{} [{}]", name, o != nullptr ? o->unit : "-");
}

void plot_pareto(const ParetoResult& r, const SimulationProblem& problem, const ParetoOptions& run,
                 const std::string& path) {
  std::string data;
  for (std::size_t i = 0; i < r.front.size(); ++i) {
    data += fmt::format("{} {}\n", r.second[i], r.front[i].figures.value(r.objectives[0].output));
  }
  std::string keys;
  for (const auto& p : problem.parameters()) {
    keys += fmt::format("{}{} in [{:g}, {:g}]", keys.empty() ? "" : ", ", p.key, p.lower, p.upper);
  }
  const Config& b = problem.base();
  const std::string title = fmt::format(
      "Pareto front, {} {} vs {} {} (NSGA-II, population {}, {} generations, {} runs)\n"
      "varying {}\nwave A = {:g} m, F = {:g} Hz, buoy R = {:g} m, {} scheme, {:g} s",
      r.objectives[0].maximize ? "max" : "min", r.objectives[0].output,
      r.objectives[1].maximize ? "max" : "min", r.objectives[1].output, run.population,
      run.generations, r.evaluations, keys, b.wave.amplitude, b.wave.frequency, b.buoy.radius,
      b.sim.scheme == Scheme::rk4 ? "rk4" : "adaptive", b.sim.duration);
  const std::string body = fmt::format(
      "set title {} noenhanced\nset grid\nset key bottom right\n"
      "set xlabel {} noenhanced\nset ylabel {} noenhanced\n"
      "plot DATA using 1:2 with linespoints pt 7 ps 1.2 lw 1.5 title 'non-dominated designs'\n",
      gnuplot_text(title), gnuplot_quote(axis_label(r.objectives[1].output)),
      gnuplot_quote(axis_label(r.objectives[0].output)));
  run_gnuplot(data, body, path);
}

void run_pareto_command(const ParetoCommandOptions& o) {
  check_output("--out", o.out);
  check_output("--plot", o.plot, OutputKind::plot);
  check_output("--report", o.report);
  ParetoOptions run = o.run;
  // A site front (docs/guide/survival.md): an objective or a constraint names a site output.
  bool at_site = !o.site.ndbc.empty();
  for (const auto& spec : o.objectives) at_site = at_site || names_site_output(spec);
  for (const auto& c : o.constraints) {
    const std::size_t op = std::min(c.find("<="), c.find(">="));
    at_site = at_site || names_site_output(c.substr(0, op));
  }
  if (at_site) {
    for (const auto& spec : o.objectives) {
      run.objectives.push_back(parse_site_objective(spec, "--objective"));
    }
  } else {
    for (const auto& spec : o.objectives) {
      run.objectives.push_back(parse_objective(spec, {}, "--objective"));
    }
  }
  // The problem's own objective is the front's first one (the front uses both).
  const Objective first = run.objectives.empty() ? Objective{} : run.objectives[0];
  std::optional<SimulationProblem> site_front;
  if (at_site) {
    const Config base = o.config.build();
    std::vector<DesignParameter> params;
    for (const auto& p : o.params) params.push_back(parse_parameter(p, "--param"));
    std::vector<Constraint> constraints;
    std::vector<std::string> named;
    for (const auto& ob : run.objectives) named.push_back(ob.output);
    for (const auto& c : o.constraints) {
      constraints.push_back(parse_constraint(c, site_problem_outputs(), "--constraint"));
      named.push_back(constraints.back().output);
    }
    site_front.emplace(site_problem(base, params, first, constraints,
                                    prepare_site_study(o.site, base, named, "pareto")));
  }
  const SimulationProblem problem = at_site
                                        ? *site_front
                                        : make_design_problem(o.config.build(), o.params, first,
                                                              o.constraints, {}, {}, kSpecLabels);
  const ParetoResult r = pareto_front(problem, run);
  if (!o.out.empty()) write_file_atomic(o.out, pareto_to_csv(r, problem));
  if (!o.plot.empty()) plot_pareto(r, problem, run, o.plot);
  if (!o.report.empty()) {
    nlohmann::json doc = pareto_to_json(r, problem);
    if (at_site) doc["site"] = site_study_json(o.site);
    doc["config"] = config_to_json(problem.base());
    report::write_report(o.report, {report::Document{"pareto", true, doc, {}}});
  }
  if (o.json) {
    nlohmann::json doc = pareto_to_json(r, problem);
    if (at_site) doc["site"] = site_study_json(o.site);
    std::cout << doc.dump(2) << '\n';
    return;
  }
  fmt::print("wavebuoy pareto | NSGA-II | {} evaluations in {:.2f} s on {} threads\n",
             r.evaluations, r.wall_s, r.threads);
  if (r.invalid > 0) {
    fmt::print("{} invalid designs (infeasible, left off the front); the first: {}\n", r.invalid,
               r.first_invalid);
  }
  fmt::print("{} non-dominated designs ({} {}, {} {}):\n", r.front.size(),
             r.objectives[0].maximize ? "max" : "min", r.objectives[0].output,
             r.objectives[1].maximize ? "max" : "min", r.objectives[1].output);
  std::string head;
  for (const auto& k : problem.keys()) head += fmt::format(" {:>20}", k);
  fmt::print("{} {:>24} {:>24}\n", head, r.objectives[0].output, r.objectives[1].output);
  for (std::size_t i = 0; i < r.front.size(); ++i) {
    std::string row;
    for (double v : r.front[i].x) row += fmt::format(" {:>20.4g}", v);
    fmt::print("{} {:>24.6g} {:>24.6g}\n", row, r.front[i].figures.value(r.objectives[0].output),
               r.second[i]);
  }
}

void add_param_option(CLI::App& sub, std::vector<std::string>& params) {
  sub.add_option("--param", params,
                 "KEY=LO:HI or KEY=LO:HI:STEP (a design variable; the grid method needs STEP)")
      ->required();
}

}  // namespace

void add_optimize_command(CLI::App& app) {
  auto o = std::make_shared<OptimizeCommandOptions>();
  auto* sub = app.add_subcommand(
      "optimize", "Find the best design: the paper's grid, or NLopt global + local polish");
  o->config.add_to(*sub);
  add_param_option(*sub, o->params);
  sub->add_option(
         "--objective", o->objective,
         "Output to maximise (mean_power, or max:KEY / min:KEY for any summary key; aep: the "
         "annual energy at the --ndbc site; a site output, e.g. tension_50yr_n (a bare design "
         "load is minimised) or annual_energy_kwh)")
      ->capture_default_str();
  sub->add_option("--constraint", o->constraints,
                  "OUTPUT<=VALUE or OUTPUT>=VALUE, e.g. peak_tension<=3000 (repeatable)");
  sub->add_option("--method", o->run.method, "grid or nlopt")
      ->check(CLI::IsMember({"grid", "nlopt"}))
      ->capture_default_str();
  sub->add_option("--global", o->run.global, "NLopt global stage: direct-l, crs2 or none")
      ->check(CLI::IsMember({"direct-l", "crs2", "none"}))
      ->capture_default_str();
  sub->add_option("--local", o->run.local,
                  "Local polish: bobyqa, neldermead, cobyla, none; auto = bobyqa, or cobyla with "
                  "constraints")
      ->check(CLI::IsMember({"auto", "bobyqa", "neldermead", "cobyla", "none"}))
      ->capture_default_str();
  sub->add_option("--max-evals", o->run.max_evaluations, "Simulation budget of the NLopt route")
      ->capture_default_str();
  sub->add_option("--global-share", o->run.global_share,
                  "Share of the budget spent in the global stage")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  sub->add_option("--seed", o->run.seed, "Random seed (crs2)")->capture_default_str();
  sub->add_option("-j,--threads", o->run.threads, "Worker threads of the grid (0 = all cores)")
      ->capture_default_str();
  sub->add_option("--history", o->history, "Write every evaluated design to this CSV");
  add_site_study_options(*sub, o->site, "--objective aep or a site output");
  sub->add_flag("--json", o->json,
                "Print one JSON object: best, objective, summary, evaluations, wall_s, stages");
  sub->add_option("--report", o->report,
                  "Write an HTML report (best design, convergence plot, configuration)");
  sub->callback([o] { run_optimize_command(*o); });
}

void add_pareto_command(CLI::App& app) {
  auto o = std::make_shared<ParetoCommandOptions>();
  auto* sub = app.add_subcommand(
      "pareto", "Pareto front of two outputs (default: mean power vs peak chain tension), NSGA-II");
  o->config.add_to(*sub);
  add_param_option(*sub, o->params);
  sub->add_option(
         "--objective", o->objectives,
         "Two objectives, max:KEY or min:KEY (default max:mean_power min:peak_tension); with "
         "--ndbc "
         "also a site output (annual_energy_kwh, tension_50yr_n, del_tension_n, ...; a bare "
         "design load is minimised)")
      ->expected(2);
  sub->add_option("--constraint", o->constraints,
                  "OUTPUT<=VALUE or OUTPUT>=VALUE: infeasible designs are left off the front");
  sub->add_option("--population", o->run.population, "NSGA-II population (multiple of 4, >= 8)")
      ->capture_default_str();
  sub->add_option("--generations", o->run.generations, "NSGA-II generations")
      ->capture_default_str();
  sub->add_option("--seed", o->run.seed, "Random seed")->capture_default_str();
  sub->add_option("-j,--threads", o->run.threads, "Worker threads (0 = all cores)")
      ->capture_default_str();
  sub->add_option("-o,--out", o->out, "Write the front (designs and summaries) to this CSV");
  sub->add_option("--plot", o->plot, "Draw the front into FILE.png or FILE.svg");
  sub->add_flag("--json", o->json, "Print one JSON object");
  sub->add_option("--report", o->report,
                  "Write an HTML report (the interactive front with each design, configuration)");
  add_site_study_options(*sub, o->site, "a site output");
  sub->callback([o] { run_pareto_command(*o); });
}

}  // namespace wavebuoy::cli
