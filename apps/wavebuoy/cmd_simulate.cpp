// `wavebuoy simulate` and `wavebuoy config`.
#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <string>

#include "cli_common.hpp"
#include "commands.hpp"
#include "plot.hpp"
#include "wavebuoy/io/io.hpp"
#include "wavebuoy/report/report.hpp"
#include "wavebuoy/run/simulate.hpp"

namespace wavebuoy::cli {

namespace {

struct SimulateOptions {
  ConfigOptions config;
  bool json = false;
  std::string timeseries;
  std::string plot;
  std::string report;
};

void run_simulate(const SimulateOptions& o) {
  check_output("--timeseries", o.timeseries);
  check_output("--plot", o.plot, OutputKind::plot);
  check_output("--report", o.report);
  const Config cfg = o.config.build();
  RunOptions options;
  options.record_timeseries = !o.timeseries.empty() || !o.plot.empty() || !o.report.empty();
  const Result result = simulate(cfg, options);
  if (!o.timeseries.empty()) write_timeseries_csv(o.timeseries, result.series);
  if (!o.report.empty()) {
    report::write_report(
        o.report, {report::Document{"simulate", true, summary_to_json(result.summary, cfg), {}},
                   report::Document{o.timeseries.empty() ? "time series" : o.timeseries, false,
                                    nullptr, csv_rows(timeseries_to_csv(result.series))}});
  }
  if (!o.plot.empty()) {
    plot_simulation(
        result.series, o.plot,
        fmt::format("wavebuoy simulate: A = {:g} m, F = {:g} Hz, R = {:g} m, "
                    "I = {:g} kg m^2, GR = {:g}, L = {:g} RPM ({})",
                    cfg.wave.amplitude, cfg.wave.frequency, cfg.buoy.radius, cfg.pto.inertia,
                    cfg.pto.gear_ratio, cfg.control.threshold_rpm, result.summary.scheme));
  }
  if (o.json) {
    std::cout << summary_to_json(result.summary, cfg).dump(2) << '\n';
  } else {
    std::cout << summary_to_text(result.summary, cfg);
  }
}

struct ConfigCommandOptions {
  ConfigOptions config;
  bool plain = false;
  bool markdown = false;
  std::string out;
};

void run_config(const ConfigCommandOptions& o) {
  check_output("--out", o.out);
  const std::string text =
      o.markdown ? config_reference_markdown() : config_to_toml(o.config.build(), !o.plain);
  if (o.out.empty()) {
    std::cout << text;
  } else {
    write_file_atomic(o.out, text);
  }
}

}  // namespace

void add_simulate_command(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  auto* sub = app.add_subcommand(
      "simulate", "Run one case (default: the paper's Table 1, 60 s) and print its summary");
  o->config.add_to(*sub);
  sub->add_flag("--json", o->json, "Print the summary as one JSON object on stdout");
  sub->add_option("--timeseries", o->timeseries,
                  "Write the time series CSV (t, eta, z, zdot, omega, rpm, tension, p_e, mode, "
                  "load) to this file");
  sub->add_option("--plot", o->plot,
                  "Draw the time series (eta and z, RPM, tension, power, mode) to FILE.png or .svg "
                  "(gnuplot)");
  sub->add_option("--report", o->report,
                  "Write an HTML report (summary, interactive time series, bounds, "
                  "configuration) to this file");
  sub->callback([o] { run_simulate(*o); });
}

void add_config_command(CLI::App& app) {
  auto o = std::make_shared<ConfigCommandOptions>();
  auto* sub = app.add_subcommand(
      "config",
      "Print the complete effective configuration as commented TOML (every key, unit and "
      "meaning), or with --markdown the configuration reference");
  o->config.add_to(*sub, false);
  auto* plain = sub->add_flag("--plain", o->plain, "Without comments");
  sub->add_flag("--markdown", o->markdown,
                "Print the configuration reference (every key's type, default, unit, allowed "
                "values and meaning) as Markdown instead, generated from the schema")
      ->excludes(plain)
      ->excludes(sub->get_option("--config"))
      ->excludes(sub->get_option("--set"));
  sub->add_option("-o,--out", o->out, "Write to this file instead of stdout");
  sub->callback([o] { run_config(*o); });
}

}  // namespace wavebuoy::cli
