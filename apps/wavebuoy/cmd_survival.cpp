// `wavebuoy survival` (the long-term extremes of the chain drive's loads at a site: contour or
// full-sea-state method, docs/model.md §19.5) and the site mode of `wavebuoy loads --ndbc` (the
// lifetime DEL and Miner damage of the chain tension and the shaft torque over the site's scatter
// table, §19.6). Thin: the library runs everything (study/survival.hpp).
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "cmd_loads.hpp"
#include "cmd_survival.hpp"
#include "commands.hpp"
#include "mpi_transport.hpp"
#include "plot.hpp"
#include "wavebuoy/errors.hpp"
#include "wavebuoy/io/csv_columns.hpp"
#include "wavebuoy/io/files.hpp"
#include "wavebuoy/report/report.hpp"
#include "wavebuoy/study/site.hpp"
#include "wavebuoy/study/survival.hpp"

namespace wavebuoy::cli {

namespace {

struct SurvivalCommandOptions {
  ConfigOptions config;
  std::string ndbc, contour, period = "apd";
  std::string method = "contour";
  SurvivalOptions run;
  std::string out = "survival";
  bool json = false;
  std::string plot, report;
};

std::string response_label(std::size_t k) {
  static const char* labels[] = {"chain tension [N]", "shaft speed [RPM]", "shaft torque [N m]",
                                 "buoy excursion |z - z_eq| [m]", "buoy speed |z'| [m/s]"};
  return labels[k];
}

// A contour CSV: columns hm0_m and te_s (as `wavebuoy contour` names them), or Hm0 and Te.
std::pair<std::vector<double>, std::vector<double>> read_contour_csv(const std::string& path) {
  const std::string text = read_text_input_gz(path, "--contour");
  CsvNumericColumns c;
  try {
    c = read_csv_numeric_columns(text, path, {"hm0_m", "te_s"});
  } catch (const ConfigError&) {
    c = read_csv_numeric_columns(text, path, {"hm0", "te"});
  }
  for (std::size_t k = 0; k < c.lines.size(); ++k) {
    for (const auto& col : c.columns) {
      if (!std::isfinite(col[k]) || col[k] < 0.0) {
        throw ConfigError(SourceLocation{path, c.lines[k], 1}, "",
                          "a contour point needs a finite Hm0 >= 0 and Te >= 0");
      }
    }
  }
  return {c.columns[0], c.columns[1]};
}

// The output folder's files: checked before anything runs (the folder itself when it does not
// exist yet: it is created by make_out once the inputs were read and checked).
struct OutFiles {
  std::string folder, runs, result;
  OutFiles(const std::string& out, const char* name)
      : folder(out),
        runs((std::filesystem::path(out) / "runs.csv").string()),
        result((std::filesystem::path(out) / name).string()) {
    check_output("--out", folder, OutputKind::folder);
    if (std::filesystem::is_directory(folder)) check_files();
  }
  void check_files() const {
    for (const std::string& p : {runs, runs + ".partial", runs + ".json"}) {
      check_output("--out", p, OutputKind::journaled);
    }
    check_output("--out", result);
  }
  // Creates the folder (and, if this study fails before it wrote anything there, removes it
  // again: remove_if_unused).
  void make() {
    created = !std::filesystem::exists(folder);
    std::error_code ec;
    std::filesystem::create_directories(folder, ec);
    if (ec)
      throw IoError(fmt::format("--out: cannot create the folder '{}': {}", folder, ec.message()));
    check_files();
  }
  void remove_if_unused() const noexcept {
    std::error_code ec;
    if (created && std::filesystem::is_empty(folder, ec)) std::filesystem::remove(folder, ec);
  }
  bool created = false;
};

void plot_survival(const SurvivalResult& r, const std::string& path) {
  // Top: the contour (or the scatter bins) with the sea states coloured by the design tension's
  // response; bottom: each response per sea state, relative to its design value.
  std::string data;
  for (std::size_t i = 0; i < r.contour_hm0.size(); ++i) {
    data += fmt::format("{} {}\n", r.contour_te[i], r.contour_hm0[i]);
  }
  data += "\n\n";
  for (std::size_t p = 0; p < r.points.size(); ++p) {
    const SurvivalPoint& pt = r.points[p];
    data += fmt::format("{} {} {} {}", p, pt.te, pt.hm0, pt.value[0]);
    for (std::size_t k = 0; k < kResponses; ++k)
      data += fmt::format(" {}", pt.value[k] / r.design[k]);
    data += '\n';
  }
  const std::string script = fmt::format(
      "set multiplot layout 2,1 title {}\n"
      "set xlabel 'energy period T_e [s]'\nset ylabel 'H_{{m0}} [m]'\n"
      "set palette rgbformulae 22,13,-31\nset cblabel 'design chain tension [N]'\n"
      "plot DATA index 0 using 1:2 with lines lc rgb 'gray' title 'contour', "
      "DATA index 1 using 2:3:4 with points pt 7 ps 1.5 palette title 'sea states run'\n"
      "set xlabel 'sea state'\nset ylabel 'response / design value [-]'\nunset colorbox\n"
      "set key outside right\n"
      "plot for [k=1:5] DATA index 1 using 1:(column(4 + k)) with linespoints "
      "title word('tension rpm torque excursion speed', k)\n"
      "unset multiplot\n",
      gnuplot_quote(
          fmt::format("wavebuoy survival ({}): {} years, {} s sea states, {} seeds x {} s",
                      survival_method_name(r.method), r.options.return_period_years,
                      r.options.sea_state_duration_s, r.options.seeds, r.options.duration)));
  run_gnuplot(data, script, path);
}

// A study's --report page from its result JSON (written at `result`), and with --json the JSON
// on standard output; returns whether the JSON was printed (the text summary is then not).
bool report_study_result(const std::string& result, const nlohmann::json& j,
                         const std::string& report_path, bool json) {
  if (!report_path.empty()) {
    (void)report::write_report(report_path, {report::Document{result, true, j, {}}});
  }
  if (json) std::cout << j.dump(2) << '\n';
  return json;
}

// The design of a study of many runs (survival, site loads) and what its runs take from the
// command: the design's sea checked, its duration, the journal, the MPI transport and the
// progress bar.
template <class RunOptions>
Config prepare_study_runs(const ConfigOptions& config, RunOptions& run, const std::string& runs) {
  Config design = config.build();
  check_matrix_sea(design, config.builder().location_of("wave.type"));
  run.duration = design.sim.duration;
  run.runs_out = runs;
  run.transport = mpi_transport();
  auto bar = std::make_shared<ProgressBar>("runs");
  run.progress = [bar](std::size_t d, std::size_t t, std::size_t c) { return (*bar)(d, t, c); };
  return design;
}

void run_survival_command(const SurvivalCommandOptions& o_in) {
  SurvivalCommandOptions o = o_in;
  o.run.method = parse_survival_method(o.method);
  if (o.ndbc.empty() == o.contour.empty()) {
    throw ConfigError(SourceLocation{"survival"}, "",
                      "give the site as --ndbc FILE or --contour FILE.csv");
  }
  if (!o.contour.empty() && o.run.method != SurvivalMethod::contour) {
    throw ConfigError(SourceLocation{"--contour"}, "",
                      "the full-sea-state method needs the site's record: --ndbc FILE");
  }
  check_survival_options(o.run);
  OutFiles out(o.out, "survival.json");
  const std::string& runs = out.runs;
  const std::string& result = out.result;
  check_output("--plot", o.plot, OutputKind::plot);
  check_output("--report", o.report);
  const Config design = prepare_study_runs(o.config, o.run, runs);
  SurvivalResult r;
  try {
    if (!o.contour.empty()) {
      const auto [hm0, te] = read_contour_csv(o.contour);
      out.make();
      r = run_survival_on_contour(design, hm0, te, o.run);
    } else {
      const PeriodSource period = parse_period_source(o.period);
      const SiteSeaStates record = read_site_sea_states(o.ndbc, design, period);
      const ScatterTable site = read_site(o.ndbc, design, period, "--ndbc");
      out.make();
      r = run_survival(design, record, site, o.run);
    }
  } catch (...) {
    out.remove_if_unused();
    throw;
  }
  if (!r.root) return;
  nlohmann::json j = survival_json(r);
  j["site"] = o.contour.empty() ? nlohmann::json{{"ndbc", o.ndbc}, {"period_source", o.period}}
                                : nlohmann::json{{"contour", o.contour}};
  j["config"] = config_to_json(design);
  write_file_atomic(result, j.dump(2) + "\n");
  if (!o.plot.empty()) plot_survival(r, o.plot);
  if (report_study_result(result, j, o.report, o.json)) return;
  fmt::print(
      "wavebuoy survival ({}) | {} | {} years, sea states of {} s | {} seeds x {} s | {}{}\n\n",
      survival_method_name(r.method), o.contour.empty() ? o.ndbc : o.contour,
      o.run.return_period_years, o.run.sea_state_duration_s, o.run.seeds, o.run.duration,
      o.run.extreme.method,
      o.run.extreme.quantile > 0.0 ? fmt::format(", quantile {}", o.run.extreme.quantile)
                                   : std::string(", most probable maximum"));
  fmt::print("{:<32} {:>12} {:>9} {:>9}\n", "design value", "", "Hm0 [m]", "Te [s]");
  for (std::size_t k = 0; k < kResponses; ++k) {
    const SurvivalPoint& p = r.points[r.design_point[k]];
    fmt::print("{:<32} {:>12.5g} {:>9.3f} {:>9.3f}\n", response_label(k), r.design[k], p.hm0, p.te);
  }
  fmt::print("\n{} runs ({} computed now) in {:.1f} s on {} threads; {} and {}\n", r.runs,
             r.computed, r.wall_s, r.threads, result, runs);
}

SnCurve parse_sn(double k, const std::string& reference, const char* flag) {
  SnCurve c;
  c.k = k;
  if (reference.empty()) return c;
  const auto parts = split_spec(reference, ',');
  if (parts.size() != 2) throw ConfigError(SourceLocation{flag}, "", "expected S,N");
  c.s = parse_spec_number(parts[0], SourceLocation{flag}, "", "S,N");
  c.n = parse_spec_number(parts[1], SourceLocation{flag}, "", "S,N");
  if (k > 0.0) throw ConfigError(SourceLocation{flag}, "", "give K or a reference point, not both");
  return c;
}

}  // namespace

bool loads_site_given(const LoadsSiteOptions& o) {
  return !o.ndbc.empty();
}

void run_loads_site(const LoadsSiteOptions& given, const LoadsSeriesOptions& series, bool json) {
  if (!series.series.empty() || !series.column.empty()) {
    throw ConfigError(SourceLocation{"--ndbc"}, "", "give --series or --ndbc, not both");
  }
  if (!std::isfinite(series.m)) {
    throw ConfigError(SourceLocation{"--m"}, "", "the S-N slope m is required with --ndbc");
  }
  LoadsSiteOptions o = given;
  o.json = json;
  o.run.m = series.m;
  o.run.bins = static_cast<int>(std::min<std::size_t>(series.bins, 1u << 30));
  o.run.sn_tension.k = std::isfinite(series.sn_k) ? series.sn_k : 0.0;
  o.run.sn_tension = parse_sn(o.run.sn_tension.k, o.sn_reference, "--sn-reference");
  o.run.sn_torque = parse_sn(o.run.sn_torque.k, o.sn_reference_torque, "--sn-reference-torque");
  check_site_loads_options(o.run);
  OutFiles out(o.out, "loads.json");
  const std::string& runs = out.runs;
  const std::string& result = out.result;
  check_output("--report", o.report);
  const Config design = prepare_study_runs(o.config, o.run, runs);
  const ScatterTable site = read_site(o.ndbc, design, parse_period_source(o.period), "--ndbc");
  out.make();
  SiteLoadsResult r;
  try {
    r = run_site_loads(design, site, o.run);
  } catch (...) {
    out.remove_if_unused();
    throw;
  }
  if (!r.root) return;
  nlohmann::json j = site_loads_json(r);
  j["site"] = {{"ndbc", o.ndbc}, {"period_source", o.period}};
  j["config"] = config_to_json(design);
  write_file_atomic(result, j.dump(2) + "\n");
  if (report_study_result(result, j, o.report, o.json)) return;
  fmt::print(
      "wavebuoy site loads | {} | {} occupied sea states, {} seed(s) x {} s | m = {}, "
      "{} years\n\n",
      o.ndbc, r.hm0.size(), o.run.seeds, o.run.duration, o.run.m, o.run.life_years);
  fmt::print("lifetime 1 Hz DEL: chain tension {:.5g} N, shaft torque {:.5g} N m\n",
             r.lifetime_del_tension, r.lifetime_del_torque);
  if (r.sn_k_tension > 0.0) fmt::print("Miner damage, chain: {:.4g}\n", r.damage_tension);
  if (r.sn_k_torque > 0.0) fmt::print("Miner damage, shaft: {:.4g}\n", r.damage_torque);
  fmt::print("\n{} runs ({} computed now) in {:.1f} s on {} threads; {} and {}\n", r.runs,
             r.computed, r.wall_s, r.threads, result, runs);
}

std::shared_ptr<LoadsSiteOptions> add_loads_site_options(CLI::App& loads) {
  auto l = std::make_shared<LoadsSiteOptions>();
  l->config.base_overrides = {"sim.scheme=rk4", "sim.duration=1200.0"};
  l->config.add_to(loads);
  auto* g = loads.add_option_group(
      "site",
      "Site fatigue (docs/guide/survival.md): runs of the design over the NDBC scatter "
      "table; --m, --bins and --sn-k (the chain's S-N K) as for a series");
  g->add_option("--ndbc", l->ndbc, "The site's NDBC standard meteorological file");
  g->add_option("--period", l->period, "Te from APD or DPD")
      ->check(CLI::IsMember({"apd", "dpd"}))
      ->capture_default_str();
  g->add_option("--life-years", l->run.life_years, "Design life [years]")->capture_default_str();
  g->add_option("--sn-reference", l->sn_reference,
                "Chain S-N curve through the point S,N (S [N], N cycles)");
  g->add_option("--sn-k-torque", l->run.sn_torque.k, "Shaft S-N curve: K [(N m)^m]");
  g->add_option("--sn-reference-torque", l->sn_reference_torque,
                "Shaft S-N curve through the point S,N (S [N m])");
  g->add_option("--seeds", l->run.seeds, "Seeds per sea state")->capture_default_str();
  g->add_option("-o,--out", l->out, "Output folder: loads.json, runs.csv")->capture_default_str();
  g->add_option("-j,--threads", l->run.threads, "Worker threads (0 = all cores)")
      ->capture_default_str();
  g->add_flag("--resume", l->run.resume, "Continue an interrupted study from its journal");
  g->add_option("--report", l->report, "Write an HTML report");
  return l;
}

std::shared_ptr<ExtremesRunsOptions> add_extremes_runs_options(CLI::App& extremes) {
  auto r = std::make_shared<ExtremesRunsOptions>();
  // The paper's RK4 unless the file says otherwise; the sea must be irregular (no sim shortcuts:
  // --duration is the command's own).
  r->config.base_overrides = {"sim.scheme=rk4"};
  r->config.add_to(extremes, false);
  auto* g = extremes.add_option_group(
      "runs",
      "From runs (docs/guide/survival.md): the five responses of --seeds runs of the "
      "configuration's irregular sea, each --duration seconds (default 10800)");
  g->add_option("--seeds", r->seeds, "Random-phase seeds (wave.seed, +1, ...)");
  g->add_option("-j,--threads", r->threads, "Worker threads (0 = all cores)")
      ->capture_default_str();
  return r;
}

bool extremes_runs_given(const ExtremesRunsOptions& o) {
  return o.seeds != 0 || !o.config.config_file.empty() || !o.config.overrides.empty();
}

void run_extremes_runs(const ExtremesRunsOptions& o, const std::string& method, double duration,
                       double block, double quantile, bool json) {
  RunExtremesOptions ro;
  ro.seeds = o.seeds == 0 ? 10 : o.seeds;
  ro.duration = std::isfinite(duration) ? duration : 10800.0;
  ro.extreme.method = method.empty() ? "peaks_weibull_tail_fit" : method;
  ro.extreme.short_term_s = ro.duration;
  if (block > 0.0) ro.extreme.block_s = block;
  // The series mode's default quantile (0.5) is a report; here the design value is the most
  // probable maximum unless another quantile is asked.
  ro.extreme.quantile = quantile == 0.5 ? 0.0 : quantile;
  ro.threads = o.threads;
  const Config c = o.config.build();
  const RunExtremes r = extremes_from_runs(c, ro);
  nlohmann::json j = run_extremes_json(r, ro);
  j["config"] = config_to_json(c);
  if (json) {
    std::cout << j.dump(2) << '\n';
    return;
  }
  fmt::print("wavebuoy extremes from runs | {} seeds x {} s | {} ({})\n\n", ro.seeds, ro.duration,
             ro.extreme.method,
             ro.extreme.quantile > 0.0 ? fmt::format("quantile {}", ro.extreme.quantile)
                                       : std::string("most probable maximum"));
  fmt::print("{:<32} {:>12} {:>12} {:>12}\n", "response", "value", "spread", "largest seen");
  for (std::size_t k = 0; k < kResponses; ++k) {
    fmt::print("{:<32} {:>12.5g} {:>12.4g} {:>12.5g}\n", response_label(k), r.value[k], r.spread[k],
               r.maximum[k]);
  }
}

void add_survival_commands(CLI::App& app) {
  auto o = std::make_shared<SurvivalCommandOptions>();
  auto* sub = app.add_subcommand(
      "survival",
      "Long-term extremes of the chain drive at a site (docs/model.md 19.5): the design chain "
      "tension, shaft speed and torque, buoy excursion and speed, by the environmental contour "
      "or the full-sea-state method; all cores, MPI ranks, resumable");
  // Defaults of a survival study: the paper's RK4 (dt 0.02 s), 3-hour runs.
  o->config.base_overrides = {"sim.scheme=rk4", "sim.duration=10800.0"};
  o->config.add_to(*sub);
  sub->add_option("--ndbc", o->ndbc, "The site's NDBC standard meteorological file");
  sub->add_option("--contour", o->contour,
                  "A contour CSV (columns hm0_m, te_s, or Hm0, Te; gzip accepted) instead of the "
                  "site's");
  sub->add_option("--period", o->period, "Te from APD (zero-crossing) or DPD (peak) period")
      ->check(CLI::IsMember({"apd", "dpd"}))
      ->capture_default_str();
  sub->add_option("--method", o->method, "contour or full-sea-state")
      ->check(CLI::IsMember({"contour", "full-sea-state"}))
      ->capture_default_str();
  sub->add_option("--return-period", o->run.return_period_years, "Return period [years]")
      ->capture_default_str();
  sub->add_option("--sea-state-duration", o->run.sea_state_duration_s,
                  "Duration of one sea state [s] (the contour's and the short-term period)")
      ->capture_default_str();
  sub->add_option("--points", o->run.points, "Contour: sea states sampled along it")
      ->capture_default_str();
  sub->add_option("--seeds", o->run.seeds, "Random-phase seeds per sea state")
      ->capture_default_str();
  sub->add_option("--extreme-method", o->run.extreme.method,
                  "Short-term extreme: peaks_weibull, peaks_weibull_tail_fit, "
                  "peaks_over_threshold, block_maxima_gev, block_maxima_gumbel")
      ->capture_default_str();
  sub->add_option("--block", o->run.extreme.block_s, "Block maxima: the block [s]")
      ->capture_default_str();
  sub->add_option("--quantile", o->run.extreme.quantile,
                  "Design value: this quantile of the short-term extreme (0: most probable "
                  "maximum)")
      ->capture_default_str();
  sub->add_option("-o,--out", o->out,
                  "Output folder: survival.json, runs.csv (with its journal and manifest)")
      ->capture_default_str();
  sub->add_option("-j,--threads", o->run.threads, "Worker threads (0 = all cores)")
      ->capture_default_str();
  sub->add_flag("--resume", o->run.resume, "Continue an interrupted study from its journal");
  sub->add_flag("--json", o->json, "Print the result as JSON on stdout");
  sub->add_option("--plot", o->plot, "Contour and responses per sea state (.png or .svg)");
  sub->add_option("--report", o->report, "Write an HTML report");
  sub->callback([o] { run_survival_command(*o); });
}

}  // namespace wavebuoy::cli
