// `wavebuoy matrix` (IEC TS 62600-100 power matrix over Hm0 x Te, on all cores, resumable) and
// `wavebuoy aep` (annual energy production at an NDBC site).
#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "commands.hpp"
#include "mpi_transport.hpp"
#include "plot.hpp"
#include "wavebuoy/errors.hpp"
#include "wavebuoy/io/files.hpp"
#include "wavebuoy/io/io.hpp"
#include "wavebuoy/report/report.hpp"
#include "wavebuoy/run/inputs.hpp"
#include "wavebuoy/run/summary.hpp"
#include "wavebuoy/sea/ndbc.hpp"
#include "wavebuoy/study/matrix.hpp"
#include "wavebuoy/study/sweep.hpp"
#include "wavebuoy/version.hpp"

namespace wavebuoy::cli {

namespace {

struct MatrixCommandOptions {
  ConfigOptions config;
  std::string hs = "0.25:3.75:0.5", te = "3.5:12.5:1";
  int seeds = 3;
  double duration = 1200.0;
  std::string out = "matrix.csv";
  bool json = false;
  std::string plot;
  unsigned threads = 0;
  bool resume = false;
  std::string report;
};

std::vector<double> axis_values(const std::string& key, const std::string& spec,
                                const std::string& flag) {
  try {
    return parse_axis(key + "=" + spec).values;
  } catch (const ConfigError& e) {
    throw ConfigError(SourceLocation{flag + " " + spec}, key, e.message());
  }
}

std::string sea_name(const Config& c) {
  return c.wave.type == WaveType::pm ? std::string("Pierson-Moskowitz")
                                     : fmt::format("JONSWAP gamma = {}", c.wave.gamma);
}

std::string design_name(const Config& c) {
  if (c.buoy.shape != hull::Shape::sphere) {  // docs/model.md §18: the hull and its own mass
    return fmt::format("{}, m = {:g} kg, I = {} kg m^2, GR = {}, L = {} RPM", buoy_body_text(c),
                       buoy_mass(c), c.pto.inertia, c.pto.gear_ratio, c.control.threshold_rpm);
  }
  return fmt::format("R = {} m, m = {} kg, I = {} kg m^2, GR = {}, L = {} RPM", c.buoy.radius,
                     c.buoy.mass, c.pto.inertia, c.pto.gear_ratio, c.control.threshold_rpm);
}

// A text table: rows Hm0, columns Te.
std::string table(const std::vector<double>& hs, const std::vector<double>& te,
                  const std::vector<double>& v, const std::string& corner, const char* cell) {
  std::string s = fmt::format("{:>9}", corner);
  for (double t : te) s += fmt::format(" {:>7}", fmt::format("{:g}", t));
  s += '\n';
  for (std::size_t i = 0; i < hs.size(); ++i) {
    s += fmt::format("{:>9}", fmt::format("{:g}", hs[i]));
    for (std::size_t j = 0; j < te.size(); ++j) {
      const double x = v[i * te.size() + j];
      s += fmt::format(" {:>7}",
                       std::isnan(x) ? std::string("-") : fmt::format(fmt::runtime(cell), x));
    }
    s += '\n';
  }
  return s;
}

void plot_matrix(const PowerMatrix& m, const std::string& path, const std::string& title) {
  std::string data;
  for (std::size_t i = 0; i < m.hs.size(); ++i) {
    for (std::size_t j = 0; j < m.te.size(); ++j) {
      const std::size_t k = m.index(i, j);
      data += fmt::format("{} {} {} {}\n", m.te[j], m.hs[i], m.power[k], m.capture[k] / m.width);
    }
    data += '\n';
  }
  const std::string script = fmt::format(
      "set multiplot layout 2,1 title {}\n"
      "set xlabel 'energy period T_e [s]'\nset ylabel 'significant wave height H_{{m0}} [m]'\n"
      "set palette rgbformulae 22,13,-31\nset view map\nunset key\n"
      "set xrange [{}:{}]\nset yrange [{}:{}]\n"
      "set title 'mean electrical power [W]'\nset cblabel 'P [W]'\n"
      "plot DATA using 1:2:3 with image, DATA using 1:2:(sprintf('%.0f', $3)) with labels "
      "font ',8'\n"
      "set title 'capture width ratio P / (J D) [-], D = buoy diameter'\nset cblabel 'CWR [-]'\n"
      "plot DATA using 1:2:4 with image, DATA using 1:2:(sprintf('%.3f', $4)) with labels "
      "font ',8'\n"
      "unset multiplot\n",
      gnuplot_quote(title), m.te.front() - 0.5 * (m.te.size() > 1 ? m.te[1] - m.te[0] : 1.0),
      m.te.back() + 0.5 * (m.te.size() > 1 ? m.te[1] - m.te[0] : 1.0),
      m.hs.front() - 0.5 * (m.hs.size() > 1 ? m.hs[1] - m.hs[0] : 0.5),
      m.hs.back() + 0.5 * (m.hs.size() > 1 ? m.hs[1] - m.hs[0] : 0.5));
  run_gnuplot(data, script, path);
}

std::string stem_of(const std::string& out) {
  std::filesystem::path p(out);
  return p.extension() == ".csv" ? p.replace_extension("").string() : out;
}
std::string runs_path(const std::string& out) {
  return stem_of(out) + ".runs.csv";
}
std::string json_path(const std::string& out) {
  return stem_of(out) + ".json";
}

void run_matrix_command(const MatrixCommandOptions& o_in) {
  for (const std::string& path :
       {o_in.out, json_path(o_in.out), runs_path(o_in.out), runs_path(o_in.out) + ".partial",
        runs_path(o_in.out) + ".json"}) {
    check_output("--out", path, OutputKind::journaled);
  }
  check_output("--plot", o_in.plot, OutputKind::plot);
  check_output("--report", o_in.report);
  const Config design = o_in.config.build();
  check_matrix_sea(design, o_in.config.builder().location_of("wave.type"));
  MatrixCommandOptions o = o_in;
  o.duration = design.sim.duration;
  MatrixOptions mo;
  mo.hs = axis_values("wave.hs", o.hs, "--hs");
  mo.te = axis_values("wave.te", o.te, "--te");
  if (o.seeds < 1) throw ConfigError(SourceLocation{"--seeds"}, "", "--seeds must be >= 1");
  mo.seeds = o.seeds;
  mo.duration = o.duration;
  mo.threads = o.threads;
  mo.resume = o.resume;
  mo.runs_out = runs_path(o.out);
  mo.transport = mpi_transport();  // under mpirun: the ranks share the runs
  // The matrix and its JSON are this process's for the whole run, as a sweep's output is: another
  // sweep or matrix on the same --out stops at once (rank 0 writes them).
  std::optional<OutputLock> out_lock, json_lock;
  if (mo.transport == nullptr || mo.transport->rank() == 0) {
    out_lock.emplace(o.out);
    json_lock.emplace(json_path(o.out));
  }
  const MatrixReport r = run_power_matrix(design, mo);
  if (!r.root) return;  // rank 0 writes and reports
  const PowerMatrix& m = r.matrix;
  write_file_atomic(o.out, power_matrix_csv(m));
  const std::string title =
      fmt::format("wavebuoy power matrix: {}, {} seed{} x {} s | {}", sea_name(design), m.seeds,
                  m.seeds == 1 ? "" : "s", o.duration, design_name(design));
  if (!o.plot.empty()) plot_matrix(m, o.plot, title);
  nlohmann::json j = power_matrix_json(m);
  j["version"] = version_string;
  j["sea"] = sea_name(design);
  j["duration_s"] = o.duration;
  j["runs"] = r.runs;  // run statistics (computed now, wall time, threads) are printed, not kept
  j["config"] = config_to_json(
      sea_state_config(design, m.hs.front(), m.te.front(), design.wave.seed, o.duration));
  if (design.hydro.radiation != Radiation::none) j["radiation_fit"] = radiation_fit_json(design);
  write_file_atomic(json_path(o.out), j.dump(2) + "\n");
  if (!o.report.empty()) {
    (void)report::write_report(o.report, {report::Document{json_path(o.out), true, j, {}}});
  }
  if (o.json) {
    std::cout << j.dump(2) << '\n';
    return;
  }
  fmt::print("{}\n\nmean electrical power [W] (rows Hm0 [m], columns Te [s])\n{}\n", title,
             table(m.hs, m.te, m.power, "Hm0\\Te", "{:.1f}"));
  fmt::print("spread over seeds, standard deviation [W]\n{}\n",
             table(m.hs, m.te, m.spread, "Hm0\\Te", "{:.1f}"));
  std::vector<double> cwr(m.capture.size());
  for (std::size_t k = 0; k < cwr.size(); ++k) cwr[k] = m.capture[k] / m.width;
  fmt::print("capture width ratio P / (J D), D = {} m\n{}\n", m.width,
             table(m.hs, m.te, cwr, "Hm0\\Te", "{:.3f}"));
  fmt::print("{} runs ({} computed now) in {:.1f} s on {} threads; matrix {}, runs {}\n", r.runs,
             r.computed, r.wall_s, r.threads, o.out, mo.runs_out);
}

struct AepCommandOptions {
  ConfigOptions config;
  std::string ndbc, matrix;
  std::string period = "apd";
  int seeds = 1;
  unsigned threads = 0;
  bool json = false;
  std::string schedule;  // candidate thresholds of the sea-state schedule
  std::string report;
};

void run_aep_command(const AepCommandOptions& o) {
  check_output("--report", o.report);
  const Config design = o.config.build();
  if (o.matrix.empty()) check_matrix_sea(design, o.config.builder().location_of("wave.type"));
  const double duration = design.sim.duration;
  const StdmetData data = read_stdmet(o.ndbc, "--ndbc");
  const ScatterOptions so =
      site_scatter_options(design, o.period == "dpd" ? PeriodSource::dpd : PeriodSource::apd);
  AepResult r;
  ScatterTable site;
  std::optional<ScheduledAep> sched;
  if (!o.schedule.empty()) {
    if (!o.matrix.empty()) {
      throw ConfigError(SourceLocation{"--schedule-threshold"}, "",
                        "the schedule is chosen by simulation: drop --matrix");
    }
    const std::vector<double> candidates = parse_axis("control.threshold_rpm=" + o.schedule).values;
    site = scatter_table(data, {}, {}, so);
    AepOptions ao;
    ao.seeds = o.seeds;
    ao.duration = duration;
    ao.duration_label = "--duration";
    ao.seeds_label = fmt::format("--seeds {}", o.seeds);
    ao.threads = o.threads;
    sched = scheduled_threshold_aep(design, site, candidates, ao);
    r = sched->fixed;
  } else if (!o.matrix.empty()) {
    const PowerMatrix m = read_power_matrix(o.matrix, "--matrix");
    site = scatter_table(data, m.hs, m.te, so);
    r = annual_energy(m, site, design);
  } else {
    site = scatter_table(data, {}, {}, so);
    AepOptions ao;
    ao.seeds = o.seeds;
    ao.duration = duration;
    ao.duration_label = "--duration";
    ao.seeds_label = fmt::format("--seeds {}", o.seeds);
    ao.threads = o.threads;
    r = annual_energy(design, site, ao);
  }
  nlohmann::json j = {{"aep_kwh", r.aep_kwh},
                      {"mean_power_w", r.mean_power_w},
                      {"mean_flux_w_per_m", r.mean_flux_w_per_m},
                      {"capture_width_ratio", r.capture_width_ratio},
                      {"outside_share", r.outside_share},
                      {"sea_states", r.records},
                      {"rows_without_waves", site.skipped},
                      {"period_source", o.period},
                      {"hs_m", site.hs},
                      {"te_s", site.te},
                      {"count", site.count},
                      {"bin_power_w", r.bin_power},
                      {"ndbc", o.ndbc},
                      {"matrix", o.matrix},
                      {"version", version_string}};
  if (sched) {
    nlohmann::json th = nlohmann::json::array();
    for (double t : sched->threshold)
      th.push_back(std::isnan(t) ? nlohmann::json() : nlohmann::json(t));
    j["schedule"] = {{"candidates_rpm", sched->candidates},
                     {"threshold_rpm", th},
                     {"fixed_aep_kwh", sched->fixed.aep_kwh},
                     {"scheduled_aep_kwh", sched->scheduled.aep_kwh},
                     {"scheduled_mean_power_w", sched->scheduled.mean_power_w},
                     {"gain_pct", 100.0 * (sched->scheduled.aep_kwh / sched->fixed.aep_kwh - 1.0)}};
  }
  if (!o.report.empty()) {
    nlohmann::json doc = j;
    doc["config"] = config_to_json(design);
    report::write_report(o.report, {report::Document{"aep", true, doc, {}}});
  }
  if (o.json) {
    std::cout << j.dump(2) << '\n';
    return;
  }
  fmt::print("wavebuoy annual energy | {} | {} sea states ({} rows without wave data)\n", o.ndbc,
             r.records, site.skipped);
  fmt::print("sea states as {} (Te from {} by the spectral shape) | {}\n\n", sea_name(design),
             o.period == "dpd" ? "DPD" : "APD", design_name(design));
  std::vector<double> share(site.count.size());
  for (std::size_t k = 0; k < share.size(); ++k) {
    share[k] = site.records > 0.0 ? 100.0 * site.count[k] / site.records : 0.0;
  }
  fmt::print("occurrence [% of sea states] (rows Hm0 [m], columns Te [s])\n{}\n",
             table(site.hs, site.te, share, "Hm0\\Te", "{:.1f}"));
  fmt::print("  annual energy (8766 h)   {:10.1f} kWh\n", r.aep_kwh);
  fmt::print("  mean electrical power    {:10.2f} W\n", r.mean_power_w);
  fmt::print("  mean energy flux J       {:10.1f} W/m\n", r.mean_flux_w_per_m);
  fmt::print("  capture width ratio      {:10.4f}     (mean P / (mean J x {} m))\n",
             r.capture_width_ratio, buoy_width(design));
  fmt::print("  outside the matrix       {:10.2f} %   of the sea states (counted as 0 W)\n",
             100.0 * r.outside_share);
  if (sched) {
    fmt::print(
        "\nload threshold scheduled on the sea state (chosen on seeds {}+, evaluated on seeds "
        "{}+)\n"
        "chosen L [RPM] per bin:\n{}\n",
        design.wave.seed + 1000, design.wave.seed,
        table(site.hs, site.te, sched->threshold, "Hm0\\Te", "{:.0f}"));
    fmt::print("  fixed L = {:g} RPM         {:10.1f} kWh\n", design.control.threshold_rpm,
               sched->fixed.aep_kwh);
    fmt::print("  scheduled L              {:10.1f} kWh   ({:+.2f} %)\n", sched->scheduled.aep_kwh,
               100.0 * (sched->scheduled.aep_kwh / sched->fixed.aep_kwh - 1.0));
  }
}

}  // namespace

void add_matrix_commands(CLI::App& app) {
  auto o = std::make_shared<MatrixCommandOptions>();
  auto* sub = app.add_subcommand(
      "matrix",
      "IEC TS 62600-100 power matrix: mean electrical power over random-phase seeds per Hm0 x Te "
      "bin of an irregular sea (JONSWAP unless wave.type = pm), capture width; all cores, "
      "resumable");
  // Defaults of a matrix run: the paper's RK4 (dt 0.02 s) over 20 minutes (--duration, --scheme).
  o->config.base_overrides = {"sim.scheme=rk4", "sim.duration=1200.0"};
  o->config.add_to(*sub);
  sub->add_option("--hs", o->hs, "Hm0 bin centres [m], LO:HI:STEP or v1,v2,...")
      ->capture_default_str();
  sub->add_option("--te", o->te, "Te bin centres [s], LO:HI:STEP or v1,v2,...")
      ->capture_default_str();
  sub->add_option("--seeds", o->seeds, "Random-phase seeds per bin (wave.seed, +1, ...)")
      ->capture_default_str();
  sub->add_option("-o,--out", o->out,
                  "Matrix CSV (also FILE.json; the runs go to FILE.runs.csv with their journal)")
      ->capture_default_str();
  sub->add_flag("--json", o->json, "Print the matrix as JSON on stdout");
  sub->add_option("--plot", o->plot, "Heat maps of power and capture width ratio (.png or .svg)");
  sub->add_option("-j,--threads", o->threads, "Worker threads (0 = all cores)")
      ->capture_default_str();
  sub->add_flag("--resume", o->resume, "Continue an interrupted matrix from its journal");
  sub->add_option("--report", o->report,
                  "Write an HTML report (interactive heat maps, tables, configuration)");
  sub->callback([o] { run_matrix_command(*o); });

  auto a = std::make_shared<AepCommandOptions>();
  auto* aep = app.add_subcommand(
      "aep",
      "Annual energy production at an NDBC site: scatter table of the stdmet record, AEP = "
      "8766 h x sum P f, mean power, capture width ratio");
  a->config.base_overrides = {"sim.scheme=rk4", "sim.duration=1200.0"};
  a->config.add_to(*aep);
  aep->add_option("--ndbc", a->ndbc, "NDBC standard meteorological file")->required();
  aep->add_option("--matrix", a->matrix,
                  "Power matrix CSV of `wavebuoy matrix` (default: simulate the occupied bins)");
  aep->add_option("--period", a->period, "Te from APD (zero-crossing) or DPD (peak) period")
      ->check(CLI::IsMember({"apd", "dpd"}))
      ->capture_default_str();
  aep->add_option("--seeds", a->seeds, "Seeds per bin when simulating (no --matrix)")
      ->capture_default_str();
  aep->add_option("-j,--threads", a->threads, "Worker threads (0 = all cores)")
      ->capture_default_str();
  aep->add_option("--schedule-threshold", a->schedule,
                  "Also schedule the load threshold on the sea state: candidate L values [RPM], "
                  "LO:HI:STEP or v1,v2,... (chosen per bin on other seeds, then compared with the "
                  "fixed control.threshold_rpm)");
  aep->add_flag("--json", a->json, "Print the result as JSON on stdout");
  aep->add_option("--report", a->report,
                  "Write an HTML report (scatter table, energy by sea state, configuration)");
  aep->callback([a] { run_aep_command(*a); });
}

}  // namespace wavebuoy::cli
