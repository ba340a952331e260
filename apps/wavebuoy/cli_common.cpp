#include "cli_common.hpp"

#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <utility>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/io/files.hpp"

namespace wavebuoy::cli {

namespace {

// A --set assignment (or a command's base override) as a layer setting, located as --set.
ConfigSetting set_assignment(const std::string& assignment) {
  return ConfigSetting::assignment(assignment, "--set " + assignment);
}

}  // namespace

void check_output(const std::string& flag, const std::string& path, OutputKind kind) {
  if (path.empty()) return;
  namespace fs = std::filesystem;
  if (kind == OutputKind::plot) {
    const std::string ext = fs::path(path).extension().string();
    if (ext != ".png" && ext != ".svg") {
      throw ConfigError(SourceLocation{flag + " " + path}, "",
                        "the plot file must end in .png or .svg");
    }
  }
  try {
    if (kind != OutputKind::folder) {
      check_output_file(path);
      if (kind == OutputKind::journaled && written_in_place(path)) {
        throw IoError(fmt::format(
            "cannot write '{}': not a regular file (its journal and lock go beside it)", path));
      }
      return;
    }
    // A folder: an existing one must be writable; a missing one is created under the nearest
    // existing ancestor, which must be a writable folder.
    fs::path p = fs::path(path).lexically_normal();
    for (;;) {
      struct stat st {};
      if (::stat(p.c_str(), &st) == 0) {
        if (!S_ISDIR(st.st_mode)) {
          throw IoError(
              fmt::format("cannot create the folder '{}': '{}' is not a folder", path, p.string()));
        }
        if (::access(p.c_str(), W_OK | X_OK) != 0) {
          throw IoError(fmt::format("cannot write in '{}': '{}': {}", path, p.string(),
                                    std::strerror(errno)));
        }
        return;
      }
      if (errno != ENOENT && errno != ENOTDIR) {
        throw IoError(
            fmt::format("cannot write in '{}': '{}': {}", path, p.string(), std::strerror(errno)));
      }
      const fs::path parent = p.parent_path();
      if (p == "." || parent == p) {
        throw IoError(
            fmt::format("cannot create the folder '{}': '{}' does not exist", path, p.string()));
      }
      p = parent.empty() ? fs::path(".") : parent;
    }
  } catch (const IoError& e) {
    throw IoError(flag + ": " + e.what());
  }
}

void add_shortcut(std::vector<ConfigSetting>& settings, const std::optional<std::string>& value,
                  const char* key, const char* flag) {
  if (value) settings.push_back(ConfigSetting::text_value(key, *value, flag + (" " + *value)));
}

void ConfigOptions::add_to(CLI::App& app, bool with_sim_shortcuts) {
  app.add_option("-c,--config", config_file, "TOML configuration file (see `wavebuoy config`)");
  app.add_option("-s,--set", overrides, "Override one key: section.key=value (repeatable)")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  if (!with_sim_shortcuts) return;
  app.add_option("--scheme", scheme, "Integrator: adaptive (events located) or rk4 (the paper's)")
      ->check(CLI::IsMember({"rk4", "adaptive"}));
  app.add_option("--dt", dt, "Fixed step of rk4 [s] (sim.dt)");
  app.add_option("--rtol", rtol, "Relative tolerance of the adaptive scheme (sim.rtol)");
  app.add_option("--atol", atol, "Absolute tolerance of the adaptive scheme (sim.atol)");
  app.add_option("--duration", duration, "Simulated time [s] (sim.duration)");
  app.add_option("--window", window, "Averaging window START:END [s] (sim.average_start/end)")
      ->type_name("START:END");
  app.add_option("--output-dt", output_dt, "Time-series sampling interval [s] (sim.output_dt)");
}

ConfigLayers ConfigOptions::layers(std::vector<ConfigSetting> extra_shortcuts) const {
  ConfigLayers layers;
  for (const auto& assignment : base_overrides) layers.base.push_back(set_assignment(assignment));
  if (!config_file.empty()) layers.config = ConfigSource::file(config_file, "--config");
  std::vector<ConfigSetting>& s = layers.shortcuts;
  add_shortcut(s, scheme, "sim.scheme", "--scheme");
  add_shortcut(s, dt, "sim.dt", "--dt");
  add_shortcut(s, rtol, "sim.rtol", "--rtol");
  add_shortcut(s, atol, "sim.atol", "--atol");
  add_shortcut(s, duration, "sim.duration", "--duration");
  add_shortcut(s, output_dt, "sim.output_dt", "--output-dt");
  if (window) {
    const auto colon = window->find(':');
    const std::string where = "--window " + *window;
    if (colon == std::string::npos) {
      // Thrown in the window's turn: the file and the shortcuts before it report first.
      s.push_back(ConfigSetting::failed(std::make_exception_ptr(
          ConfigError(SourceLocation{where}, "sim.average_start", "expected --window START:END"))));
    } else {
      s.push_back(ConfigSetting::text_value("sim.average_start", window->substr(0, colon), where));
      s.push_back(ConfigSetting::text_value("sim.average_end", window->substr(colon + 1), where));
    }
  }
  for (auto& extra : extra_shortcuts) s.push_back(std::move(extra));
  for (const auto& assignment : overrides) layers.overrides.push_back(set_assignment(assignment));
  return layers;
}

Config ConfigOptions::build() const {
  return layered_config(layers());
}

ConfigBuilder ConfigOptions::builder(std::vector<ConfigSetting> extra_shortcuts) const {
  return layered_builder(layers(std::move(extra_shortcuts)));
}

ProgressBar::ProgressBar(std::string unit)
    : tty_(::isatty(2) != 0), unit_(std::move(unit)), start_(std::chrono::steady_clock::now()) {}

bool ProgressBar::operator()(std::size_t done, std::size_t total, std::size_t computed) {
  if (!tty_) return true;
  const auto now = std::chrono::steady_clock::now();
  if (done != total && now - last_ < std::chrono::milliseconds(100)) return true;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0.0 ? static_cast<double>(computed) / elapsed : 0.0;
  const double eta = rate > 0.0 ? static_cast<double>(total - done) / rate : 0.0;
  constexpr int width = 30;
  const int filled = static_cast<int>(width * static_cast<double>(done) /
                                      static_cast<double>(std::max<std::size_t>(1, total)));
  std::fprintf(stderr, "\r[%s%s] %5.1f %% %zu/%zu %s, %.*f %s/s, ETA %.0f s ",
               std::string(static_cast<std::size_t>(filled), '#').c_str(),
               std::string(static_cast<std::size_t>(width - filled), '.').c_str(),
               100.0 * static_cast<double>(done) / static_cast<double>(total), done, total,
               unit_.c_str(), rate < 10.0 ? 2 : 0, rate, unit_.c_str(), eta);
  if (done == total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
  return true;
}

}  // namespace wavebuoy::cli
