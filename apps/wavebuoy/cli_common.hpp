// Options shared by every subcommand that runs the model: --config, --set and the sim shortcuts.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/study/problem.hpp"

namespace wavebuoy::cli {

// How the program names the library's spec strings in error messages.
inline const SpecLabels kSpecLabels{"--param", "--constraint"};

struct ConfigOptions {
  std::string config_file;
  std::vector<std::string> overrides;
  // Applied right after the defaults, before the file (a command's own starting point).
  std::vector<std::string> base_overrides;
  // Shortcuts for sim.* keys, applied before the --set overrides.
  std::optional<std::string> scheme, dt, rtol, atol, duration, window, output_dt;

  void add_to(CLI::App& app, bool with_sim_shortcuts = true);
  // Defaults, then the file, then the shortcuts, then each --set in order; validated.
  [[nodiscard]] Config build() const;
  // Same, with `extra_shortcuts` (a command's own shortcut flags) applied after the sim shortcuts
  // and before the --set overrides.
  [[nodiscard]] Config build(const std::function<void(ConfigBuilder&)>& extra_shortcuts) const;
  // The layers of build(extra_shortcuts) without the final validation.
  [[nodiscard]] ConfigBuilder builder(
      const std::function<void(ConfigBuilder&)>& extra_shortcuts = {}) const;
};

}  // namespace wavebuoy::cli
