// `wavebuoy sweep`: an N-D grid over any numeric config keys, on all cores, resumable.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "cli_common.hpp"
#include "commands.hpp"
#include "mpi_transport.hpp"
#include "plot.hpp"
#include "wavebuoy/io/io.hpp"
#include "wavebuoy/report/report.hpp"
#include "wavebuoy/study/sweep.hpp"

namespace wavebuoy::cli {

namespace {

struct SweepCommandOptions {
  ConfigOptions config;
  std::vector<std::string> vary;
  std::string out = "sweep.csv";
  unsigned threads = 0;
  bool resume = false;
  std::string plot;
  std::vector<std::string> plot_y{"mean_electrical_power_w"};
  std::string plot_style = "auto";
  std::string report;
};

// Labels and units of the sweep's summary columns (the scalar keys of `simulate --json`).
std::string summary_label(const std::string& column) {
  static const std::vector<std::pair<std::string, std::string>> labels = {
      {"mean_electrical_power_w", "mean electrical power [W]"},
      {"electrical_energy_j", "electrical energy [J]"},
      {"mean_generator_input_w", "mean generator input power [W]"},
      {"absorbed_energy_j", "energy absorbed by the drivetrain [J]"},
      {"mean_absorbed_power_w", "mean absorbed power [W]"},
      {"peak_tension_n", "peak cable tension [N]"},
      {"mean_tension_n", "mean cable tension [N]"},
      {"mean_rpm", "mean shaft speed [RPM]"},
      {"peak_rpm", "peak shaft speed [RPM]"},
      {"coupled_fraction", "time coupled [-]"},
      {"stuck_fraction", "time stuck [-]"},
      {"loaded_fraction", "time loaded [-]"},
      {"sliding_fraction", "time sliding [-]"},
      {"energy_balance_residual", "energy-balance residual [-]"},
      {"absorbed_to_budal", "absorbed power / Budal bound [-]"},
      {"z_equilibrium_m", "static equilibrium [m]"},
      {"budal_bound_w", "Budal bound [W]"},
      {"capture_width_bound_w", "capture-width bound [W]"},
      {"peak_reynolds", "peak Reynolds number [-]"},
      {"steps", "integrator steps [-]"},
      {"rhs_evaluations", "right-hand-side evaluations [-]"}};
  for (const auto& [key, label] : labels) {
    if (key == column) return label;
  }
  return column;
}

// The axis label of a varied key with its unit from the schema: "pto.inertia [kg m^2]".
std::string key_label(const std::string& key) {
  const KeySpec* spec = find_key(key);
  return spec == nullptr || spec->unit.empty() ? key : key + " [" + spec->unit + "]";
}

// Checks --plot before anything runs: the file (check_output), 1-D or 2-D grid, known --plot-y
// columns.
void check_plot_options(const SweepCommandOptions& o, const Grid& grid) {
  if (o.plot.empty()) return;
  check_output("--plot", o.plot, OutputKind::plot);
  if (grid.axes.size() > 2) {
    throw ConfigError(
        SourceLocation{"--plot " + o.plot}, "",
        fmt::format("--plot draws 1-D and 2-D sweeps (this one varies {} keys)", grid.axes.size()));
  }
  const auto& columns = sweep_summary_columns();
  for (const auto& y : o.plot_y) {
    if (std::find(columns.begin(), columns.end(), y) == columns.end()) {
      throw ConfigError(
          SourceLocation{"--plot-y " + y}, y,
          fmt::format("unknown summary column '{}' (one of: {})", y, fmt::join(columns, ", ")));
    }
  }
}

void plot_sweep_table(const SweepCommandOptions& o, const Grid& grid, const Config& base,
                      const SweepTable& table) {
  SweepPlot p;
  std::string varied, what;
  for (const auto& a : grid.axes) {
    p.axes.push_back(a.key);
    p.axis_labels.push_back(key_label(a.key));
    varied += (varied.empty() ? "" : " and ") + a.key;
  }
  for (const auto& y : o.plot_y) {
    p.y.push_back(y);
    p.y_labels.push_back(summary_label(y));
    const std::string label = summary_label(y);
    what += (what.empty() ? "" : ", ") + label.substr(0, label.rfind(" ["));
  }
  p.heatmap =
      grid.axes.size() == 2 &&
      (o.plot_style == "heatmap" || (o.plot_style == "auto" && grid.axes[1].values.size() > 10));
  p.title = fmt::format(
      "wavebuoy sweep: {} vs {} ({} cases)\nbase case: A = {:g} m, F = {:g} Hz, R = {:g} m, "
      "m = {:g} kg, I = {:g} kg m^2, GR = {:g}, L = {:g} RPM, {}",
      what, varied, grid.size(), base.wave.amplitude, base.wave.frequency, base.buoy.radius,
      base.buoy.mass, base.pto.inertia, base.pto.gear_ratio, base.control.threshold_rpm,
      base.sim.scheme == Scheme::rk4 ? "rk4" : "adaptive");
  plot_sweep(table, p, o.plot);
}

void run_sweep_command(const SweepCommandOptions& o) {
  Grid grid;
  for (const auto& spec : o.vary) grid.axes.push_back(parse_axis(spec, "--vary"));
  if (o.out.empty()) throw ConfigError(SourceLocation{"--out"}, "", "no output file");
  for (const char* suffix : {"", ".partial", ".json"}) {
    check_output("--out", o.out + suffix, OutputKind::journaled);
  }
  check_plot_options(o, grid);
  check_output("--report", o.report);
  const Config base = o.config.build();
  SweepOptions options;
  options.out = o.out;
  options.threads = o.threads;
  options.resume = o.resume;
  auto bar = std::make_shared<ProgressBar>();
  options.progress = [bar](std::size_t d, std::size_t t, std::size_t c) { return (*bar)(d, t, c); };
  options.transport = mpi_transport();  // under mpirun: the ranks share the cases
  const SweepReport r = run_sweep(base, grid, options);
  if (!r.root) return;  // rank 0 writes and reports
  if (r.already_complete) {
    fmt::print("{}: all {} cases already done, nothing to do\n", o.out, r.cases);
  } else {
    fmt::print(
        "{}: {} cases ({} computed now, {} from the journal) in {:.2f} s on {} threads; "
        "manifest {}.json\n",
        o.out, r.cases, r.computed, r.cases - r.computed, r.wall_s, r.threads, o.out);
  }
  if (!o.plot.empty() && !r.interrupted) {
    plot_sweep_table(o, grid, base, r.table);
    fmt::print("{}: figure\n", o.plot);
  }
  if (!o.report.empty() && !r.interrupted) {
    report::write_report(o.report, report::read_documents(o.out + ".json"));
    fmt::print("{}: report\n", o.report);
  }
}

}  // namespace

void add_sweep_command(CLI::App& app) {
  auto o = std::make_shared<SweepCommandOptions>();
  auto* sub = app.add_subcommand(
      "sweep", "Evaluate a full N-D grid over numeric config keys on all cores (resumable)");
  o->config.add_to(*sub);
  sub->add_option("--vary", o->vary, "KEY=LO:HI:STEP or KEY=v1,v2,... (repeatable: N-D grid)")
      ->required();
  sub->add_option("-o,--out", o->out, "Output CSV (journal FILE.partial, manifest FILE.json)")
      ->capture_default_str();
  sub->add_option("-j,--threads", o->threads, "Worker threads (0 = all cores)")
      ->capture_default_str();
  sub->add_flag("--resume", o->resume,
                "Continue an interrupted sweep from its journal (does nothing if it finished)");
  sub->add_option("--plot", o->plot,
                  "Draw the sweep to FILE.png or .svg (gnuplot): --plot-y against the varied key; "
                  "2-D: one curve per value of the second key, or a heat map");
  sub->add_option("--plot-y", o->plot_y,
                  "Summary column(s) drawn by --plot, one panel each (repeatable)")
      ->capture_default_str();
  sub->add_option("--plot-style", o->plot_style,
                  "2-D sweeps: curves, heatmap or auto (heat map "
                  "when the second key has more than 10 values)")
      ->check(CLI::IsMember({"auto", "curves", "heatmap"}))
      ->capture_default_str();
  sub->add_option("--report", o->report,
                  "Write an HTML report (interactive curves or heat maps, the best cases, the "
                  "base configuration)");
  sub->callback([o] { run_sweep_command(*o); });
}

}  // namespace wavebuoy::cli
