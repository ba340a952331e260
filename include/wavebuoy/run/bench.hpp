// The prototype bench (docs/model.md §7): the mechanism on a motion platform z(t) = a sin(2 pi f
// t), chain fixed to the floor, no hydrodynamics. The platform motion is prescribed, so the only
// dynamics is the shaft's; the cable tension is an output (what the strain gauge measured).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/model/bench_system.hpp"
#include "wavebuoy/run/simulate.hpp"

namespace wavebuoy {

// Reads a CSV with a header line naming columns `t` and `tension` (other columns ignored; t
// strictly increasing). Throws ConfigError naming file:line:column for bad content, and
// "LABEL PATH: ..." if the path is a directory or unreadable (read_text_input).
TensionRecord read_tension_csv(const std::string& path, const std::string& label = "");
TensionRecord parse_tension_csv(std::string_view text, const std::string& origin);

struct BenchOptions {
  bool record_timeseries = false;
  const TensionRecord* tension_input = nullptr;  // drive from a tension record instead of z(t)
};

// The bench's own check of a valid Config: sim.dt at most a tenth of the platform period.
// Throws ConfigError (key sim.dt) at `dt_where` (where sim.dt or bench.frequency was set).
void validate_bench(const Config& config, const SourceLocation& dt_where = {"sim.dt", 0, 0});

// The bench's configuration from its layers, as `wavebuoy bench` and the Python bench take it:
// builder.build() (cross-key validation), then validate_bench with sim.dt reported where sim.dt
// was set, or else where bench.frequency was.
Config build_bench_config(const ConfigBuilder& builder);

// One bench run over [0, sim.duration] with the configured scheme (validate_bench first). The
// summary uses the same fields as simulate() where they apply (mean electrical power, mean RPM,
// peak/mean tension, fractions, energy balance, events); the wave bounds and equilibrium are not
// set.
Result run_bench(const Config& config, const BenchOptions& options = {});

// `wavebuoy bench --json`: the bench summary with `bench` (platform amplitude, frequency,
// rectifier, policy), `config` and `version`.
nlohmann::json bench_summary_to_json(const Summary& summary, const Config& config);
std::string bench_summary_to_text(const Summary& summary, const Config& config);

}  // namespace wavebuoy
