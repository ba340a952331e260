// Options shared by every subcommand that runs the model: --config, --set and the sim shortcuts.
#pragma once

#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

#include "wavebuoy/config.hpp"

namespace wavebuoy::cli {

struct ConfigOptions {
  std::string config_file;
  std::vector<std::string> overrides;
  // Shortcuts for sim.* keys, applied before the --set overrides.
  std::optional<std::string> scheme, dt, rtol, atol, duration, window, output_dt;

  void add_to(CLI::App& app, bool with_sim_shortcuts = true);
  // Defaults, then the file, then the shortcuts, then each --set in order; validated.
  [[nodiscard]] Config build() const;
};

}  // namespace wavebuoy::cli
