// wavebuoy command-line program: parses, calls the library, writes results. Every error is caught
// here once and turned into one message and an exit code (2 bad input, 3 numerical failure,
// 4 file error, 1 anything else).
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <string>

#include "cli_common.hpp"
#include "wavebuoy/errors.hpp"
#include "wavebuoy/io.hpp"
#include "wavebuoy/simulate.hpp"
#include "wavebuoy/version.hpp"

namespace {

enum ExitCode : int { ok = 0, failure = 1, bad_input = 2, numerical = 3, file_error = 4 };

struct SimulateCommand {
  wavebuoy::cli::ConfigOptions config;
  bool json = false;
  std::string timeseries;

  void add(CLI::App& app) {
    auto* sub = app.add_subcommand(
        "simulate", "Run one case (default: the paper's Table 1, 60 s) and print its summary");
    config.add_to(*sub);
    sub->add_flag("--json", json, "Print the summary as one JSON object on stdout");
    sub->add_option("--timeseries", timeseries,
                    "Write the time series CSV (t, eta, z, zdot, omega, rpm, tension, p_e, mode, "
                    "load) to this file");
    sub->callback([this] { run(); });
  }

  void run() const {
    const wavebuoy::Config cfg = config.build();
    wavebuoy::RunOptions options;
    options.record_timeseries = !timeseries.empty();
    const wavebuoy::Result result = wavebuoy::simulate(cfg, options);
    if (!timeseries.empty()) {
      wavebuoy::write_file_atomic(timeseries, wavebuoy::timeseries_to_csv(result.series));
    }
    if (json) {
      std::cout << wavebuoy::summary_to_json(result.summary, cfg).dump(2) << '\n';
    } else {
      std::cout << wavebuoy::summary_to_text(result.summary, cfg);
    }
  }
};

struct ConfigCommand {
  wavebuoy::cli::ConfigOptions config;
  bool plain = false;
  std::string out;

  void add(CLI::App& app) {
    auto* sub = app.add_subcommand(
        "config",
        "Print the complete effective configuration as commented TOML (every key, "
        "unit and meaning)");
    config.add_to(*sub, false);
    sub->add_flag("--plain", plain, "Without comments");
    sub->add_option("-o,--out", out, "Write to this file instead of stdout");
    sub->callback([this] { run(); });
  }

  void run() const {
    const std::string text = wavebuoy::config_to_toml(config.build(), !plain);
    if (out.empty()) {
      std::cout << text;
    } else {
      wavebuoy::write_file_atomic(out, text);
    }
  }
};

int fail(int code, const std::string& message) {
  std::cout.flush();
  std::cerr << "wavebuoy: error: " << message << '\n';
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "wavebuoy: wave power buoy with a mechanical power take-off (clutch, flywheel, "
      "generator): simulation and design"};
  app.set_version_flag("--version", std::string("wavebuoy ") + wavebuoy::version_string);
  app.require_subcommand(1);
  SimulateCommand simulate;
  ConfigCommand config;
  simulate.add(app);
  config.add(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return bad_input;
  } catch (const wavebuoy::ConfigError& e) {
    return fail(bad_input, e.what());
  } catch (const wavebuoy::NumericalError& e) {
    return fail(numerical, e.what());
  } catch (const wavebuoy::IoError& e) {
    return fail(file_error, e.what());
  } catch (const std::exception& e) {
    return fail(failure, e.what());
  }
  return ok;
}
