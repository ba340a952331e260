// Options shared by every subcommand that runs the model: --config, --set and the sim shortcuts.
#pragma once

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/config/layers.hpp"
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
  // The layers (the library's layered_builder): the base overrides, the file, the sim shortcuts,
  // then `extra_shortcuts` (a command's own shortcut flags), then each --set in order.
  [[nodiscard]] ConfigLayers layers(std::vector<ConfigSetting> extra_shortcuts = {}) const;
  // The validated configuration of layers().
  [[nodiscard]] Config build() const;
  // The layers of layers(extra_shortcuts) applied, without the final validation.
  [[nodiscard]] ConfigBuilder builder(std::vector<ConfigSetting> extra_shortcuts = {}) const;
};

// What an output option names.
enum class OutputKind {
  file,    // a file written by write_file_atomic
  plot,    // a figure: a file ending in .png or .svg
  folder,  // a folder, created if missing (study paper --out-dir)
  // A regular file with companions beside it (a sweep's or matrix's journal, manifest and lock):
  // a device or FIFO is refused.
  journaled,
};
// Checks an output option before anything runs, so that no command computes (or writes its other
// files) and then fails on a bad output: a plot's extension (ConfigError, exit 2), then that the
// path can be written (io's check_output_file: not a directory, the folder exists and is
// writable; IoError naming the option, exit 4). Every command calls it for every output option,
// with each file derived from it (a sweep's journal and manifest). Nothing when `path` is empty.
void check_output(const std::string& flag, const std::string& path,
                  OutputKind kind = OutputKind::file);

// A shortcut flag as a layer setting: `key` set from the flag's value, located at "FLAG VALUE"
// (e.g. "--dt 0.01"); nothing when the flag was not given.
void add_shortcut(std::vector<ConfigSetting>& settings, const std::optional<std::string>& value,
                  const char* key, const char* flag);

// A progress bar with rate and ETA on a terminal (sweep, survival, loads); nothing when stderr is
// not a TTY. Its call has the shape of SweepOptions::progress.
class ProgressBar {
 public:
  explicit ProgressBar(std::string unit = "cases");
  bool operator()(std::size_t done, std::size_t total, std::size_t computed);

 private:
  bool tty_;
  std::string unit_;
  std::chrono::steady_clock::time_point start_, last_{};
};

}  // namespace wavebuoy::cli
