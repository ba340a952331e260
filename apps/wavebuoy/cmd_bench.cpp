// `wavebuoy bench`: the prototype bench of docs/model.md §7 (the mechanism on a motion platform).
#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cli_common.hpp"
#include "commands.hpp"
#include "plot.hpp"
#include "wavebuoy/io/io.hpp"
#include "wavebuoy/run/bench.hpp"

namespace wavebuoy::cli {

namespace {

std::string unquote(std::string s) {
  s.erase(std::remove(s.begin(), s.end(), '"'), s.end());
  return s;
}

struct BenchCommandOptions {
  ConfigOptions config;
  // Shortcuts for bench.* and control.policy, applied after the sim shortcuts, before --set.
  std::optional<std::string> amplitude, frequency, rectifier, policy;
  bool json = false;
  std::string timeseries;
  std::string tension_input;
  std::string plot;
  int plot_cycles = 3;
};

void run_bench_command(const BenchCommandOptions& o) {
  check_output("--timeseries", o.timeseries);
  check_output("--plot", o.plot, OutputKind::plot);
  std::vector<ConfigSetting> shortcuts;
  add_shortcut(shortcuts, o.amplitude, "bench.amplitude", "--amplitude");
  add_shortcut(shortcuts, o.frequency, "bench.frequency", "--frequency");
  add_shortcut(shortcuts, o.rectifier, "bench.rectifier", "--rectifier");
  add_shortcut(shortcuts, o.policy, "control.policy", "--policy");
  const Config cfg = build_bench_config(o.config.builder(std::move(shortcuts)));
  TensionRecord record;
  BenchOptions options;
  options.record_timeseries = !o.timeseries.empty() || !o.plot.empty();
  if (!o.tension_input.empty()) {
    record = read_tension_csv(o.tension_input, "--tension-input");
    options.tension_input = &record;
  }
  const Result result = run_bench(cfg, options);
  if (!o.timeseries.empty()) write_timeseries_csv(o.timeseries, result.series);
  if (!o.plot.empty()) {
    plot_bench(result.series, cfg.bench.frequency, o.plot_cycles, o.plot,
               fmt::format("wavebuoy bench: a = {:g} cm, f = {:g} Hz, I = {:g} kg m^2, "
                           "G = {:.4g} rad/m, rectifier {}, relay {} (L = {:g} RPM)",
                           100.0 * cfg.bench.amplitude, cfg.bench.frequency, cfg.pto.inertia,
                           cfg.pto.chain_ratio * cfg.pto.gear_ratio / cfg.pto.sprocket_radius,
                           unquote(get_text(cfg, "bench.rectifier")),
                           unquote(get_text(cfg, "control.policy")), cfg.control.threshold_rpm));
  }
  if (o.json) {
    nlohmann::json j = bench_summary_to_json(result.summary, cfg);
    j["bench"]["tension_input"] =
        o.tension_input.empty() ? nlohmann::json(nullptr) : nlohmann::json(o.tension_input);
    std::cout << j.dump(2) << '\n';
  } else {
    std::cout << bench_summary_to_text(result.summary, cfg);
    if (!o.tension_input.empty()) {
      std::cout << "  driven by the tension record " << o.tension_input << '\n';
    }
  }
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto o = std::make_shared<BenchCommandOptions>();
  auto* sub = app.add_subcommand("bench",
                                 "Prototype bench (docs/model.md §7): the drivetrain on a platform "
                                 "z(t) = a sin(2 pi f t), chain "
                                 "fixed to the floor; prints the summary");
  o->config.add_to(*sub);
  sub->add_option("--amplitude", o->amplitude, "Platform amplitude a [m] (bench.amplitude)");
  sub->add_option("--frequency", o->frequency, "Platform frequency f [Hz] (bench.frequency)");
  sub->add_option("--rectifier", o->rectifier,
                  "both (two reversed one-way clutches, the prototype) or single (up-stroke "
                  "only) (bench.rectifier)");
  sub->add_option("--policy", o->policy,
                  "Load relay: threshold, threshold_upstroke (the prototype's) or always "
                  "(control.policy)");
  sub->add_flag("--json", o->json, "Print the summary as one JSON object on stdout");
  sub->add_option("--timeseries", o->timeseries,
                  "Write the time series CSV (t, eta, z, zdot, omega, rpm, tension, p_e, mode, "
                  "load) to this file");
  sub->add_option("--tension-input", o->tension_input,
                  "Drive the shaft by a measured cable tension record (CSV with columns t, "
                  "tension) instead of the platform motion");
  sub->add_option("--plot", o->plot,
                  "Draw the shaft RPM and platform position of the last cycles (the paper's "
                  "Figure 5) to FILE.png or .svg (gnuplot)");
  sub->add_option("--plot-cycles", o->plot_cycles, "Platform cycles shown by --plot")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  sub->callback([o] { run_bench_command(*o); });
}

}  // namespace wavebuoy::cli
