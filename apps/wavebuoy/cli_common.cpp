#include "cli_common.hpp"

namespace wavebuoy::cli {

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

Config ConfigOptions::build() const {
  return build({});
}

Config ConfigOptions::build(const std::function<void(ConfigBuilder&)>& extra_shortcuts) const {
  return builder(extra_shortcuts).build();
}

ConfigBuilder ConfigOptions::builder(
    const std::function<void(ConfigBuilder&)>& extra_shortcuts) const {
  ConfigBuilder builder;
  for (const auto& assignment : base_overrides) builder.apply_override(assignment);
  if (!config_file.empty()) builder.load_file(config_file);
  auto shortcut = [&](const std::optional<std::string>& value, const char* key, const char* flag) {
    if (value) builder.set(key, *value, SourceLocation{std::string(flag) + " " + *value});
  };
  shortcut(scheme, "sim.scheme", "--scheme");
  shortcut(dt, "sim.dt", "--dt");
  shortcut(rtol, "sim.rtol", "--rtol");
  shortcut(atol, "sim.atol", "--atol");
  shortcut(duration, "sim.duration", "--duration");
  shortcut(output_dt, "sim.output_dt", "--output-dt");
  if (window) {
    const auto colon = window->find(':');
    const SourceLocation where{"--window " + *window};
    if (colon == std::string::npos) {
      throw ConfigError(where, "sim.average_start", "expected --window START:END");
    }
    builder.set("sim.average_start", window->substr(0, colon), where);
    builder.set("sim.average_end", window->substr(colon + 1), where);
  }
  if (extra_shortcuts) extra_shortcuts(builder);
  for (const auto& assignment : overrides) builder.apply_override(assignment);
  return builder;
}

}  // namespace wavebuoy::cli
