// docs/model.md §7: one run of the prototype bench, its summary (the outputs of §6 that apply), the
// tension-record reader and the bench reports.
#include "wavebuoy/run/bench.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <string_view>

#include "chain_detail.hpp"
#include "run_window.hpp"
#include "wavebuoy/errors.hpp"
#include "wavebuoy/io/io.hpp"
#include "wavebuoy/model/bench_system.hpp"
#include "wavebuoy/model/chain_bench.hpp"
#include "wavebuoy/model/integrate.hpp"
#include "wavebuoy/run/inputs.hpp"
#include "wavebuoy/version.hpp"

namespace wavebuoy {

namespace {

// The state layout for the shared window summary.
struct BenchIdx {
  static constexpr std::size_t e_abs = bx::e_abs, q_cw2 = bx::q_cw2, q_w2 = bx::q_w2, q_w = bx::q_w,
                               q_tension = bx::q_tension, q_load = bx::q_load;
};

const char* rectifier_name(Rectifier r) {
  return r == Rectifier::both ? "both" : "single";
}

}  // namespace

TensionRecord parse_tension_csv(std::string_view text, const std::string& origin) {
  TensionRecord rec;
  const CsvPairEnd end = read_csv_column_pair(
      text, origin, "", "t", "tension", "after the previous sample", [&](const CsvPairRow& r) {
        rec.t.push_back(r.x);
        rec.tension.push_back(r.y);
      });
  if (rec.t.size() < 2) {
    throw ConfigError(
        SourceLocation{origin, std::max(end.last_row_line, end.line), 1}, "",
        fmt::format("a tension record needs at least 2 samples (got {})", rec.t.size()));
  }
  return rec;
}

TensionRecord read_tension_csv(const std::string& path, const std::string& label) {
  return parse_tension_csv(read_text_input(path, label), path);
}

void validate_bench(const Config& config, const SourceLocation& dt_where) {
  // docs/model.md §17's policies act on the buoy: the bench's platform motion is prescribed.
  const LoadPolicy p = config.control.policy;
  if (p != LoadPolicy::threshold && p != LoadPolicy::threshold_upstroke &&
      p != LoadPolicy::always) {
    throw ConfigError(SourceLocation{"control.policy"}, "control.policy",
                      fmt::format("control.policy = \"{}\" acts on the buoy's motion, which the "
                                  "bench prescribes (bench policies: threshold, "
                                  "threshold_upstroke, always)",
                                  policy_name(p)));
  }
  const double tenth = 0.1 / config.bench.frequency;
  if (config.sim.dt > tenth * (1.0 + 1e-12)) {
    throw ConfigError(dt_where, "sim.dt",
                      fmt::format("sim.dt = {:g} s is above a tenth of the bench period ({:g} s)",
                                  config.sim.dt, tenth));
  }
}

Config build_bench_config(const ConfigBuilder& builder) {
  const Config config = builder.build();
  const SourceLocation dt_where = builder.location_of("sim.dt").origin != "default"
                                      ? builder.location_of("sim.dt")
                                      : builder.location_of("bench.frequency");
  validate_bench(config, dt_where);
  return config;
}

namespace {

// docs/model.md §7 with §16: the bench with a compliant chain.
Result run_chain_bench(const Config& config, const BenchOptions& options, double duration,
                       double ws, double we) {
  const ChainParams chain{config.pto.chain_stiffness, config.pto.chain_damping};
  const BenchParams params = bench_params(config);
  detail::check_chain_rk4(config, 1.0 / (params.drive.inertia * params.drive.G * params.drive.G));
  ChainBenchSystem sys(params, chain);
  auto x = sys.initial_state();
  Result result;
  const auto obs = detail::run_observed<BenchIdx>(sys, x, config, duration, ws, we,
                                                  0.01 / config.bench.frequency,
                                                  options.record_timeseries, result);
  const auto& a = obs.start();
  const auto& b = obs.end();
  const double da = a[cbx::stretch], db = b[cbx::stretch];
  detail::add_chain_to_summary(result.summary, chain, sys.params().drive.G,
                               0.5 * chain.stiffness * (db * db - da * da),
                               b[cbx::e_damp] - a[cbx::e_damp]);
  check_summary_finite(result.summary, duration, [&] {
    return fmt::format("omega = {:.6g} rad/s, chain stretch = {:.6g} m, mode = {}",
                       sys.probe(duration, x).omega, x[cbx::stretch], mode_name(sys.mode()));
  });
  return result;
}

}  // namespace

Result run_bench(const Config& config, const BenchOptions& options) {
  const TensionRecord* rec = options.tension_input;
  validate_bench(config);
  if (rec != nullptr && (rec->t.size() < 2 || rec->t.size() != rec->tension.size())) {
    throw ConfigError(SourceLocation{"tension input"}, "",
                      "a tension record needs at least 2 samples of t and tension");
  }
  double duration = config.sim.duration;
  if (rec != nullptr) duration = std::min(duration, rec->t.back());
  if (!(duration > 0.0)) {
    throw ConfigError(SourceLocation{"tension input"}, "",
                      fmt::format("the tension record ends at t = {:g} s, before the run starts",
                                  rec != nullptr ? rec->t.back() : 0.0));
  }
  const double ws = config.sim.average_start;
  const double we =
      std::min(config.sim.average_end > 0.0 ? config.sim.average_end : duration, duration);
  if (!(ws < we)) {
    throw ConfigError(SourceLocation{"sim.average_start"}, "sim.average_start",
                      fmt::format("the averaging window [{:g}, {:g}] s is empty (the run ends at "
                                  "{:g} s)",
                                  ws, we, duration));
  }
  if (config.pto.chain_stiffness > 0.0) {
    if (rec != nullptr) {
      // docs/model.md §16: a recorded tension passes through a massless chain unchanged, so the
      // compliance has no effect there.
      throw ConfigError(SourceLocation{"pto.chain_stiffness"}, "pto.chain_stiffness",
                        fmt::format("pto.chain_stiffness = {:g} N/m with --tension-input: a "
                                    "measured tension drives the shaft through the chain "
                                    "unchanged (the sprocket is massless, docs/model.md §16), so "
                                    "a compliant chain has no effect; leave one of them out",
                                    config.pto.chain_stiffness));
    }
    return run_chain_bench(config, options, duration, ws, we);
  }
  BenchSystem sys(bench_params(config), rec);
  BenchState x = sys.initial_state();
  // The prescribed motion leaves the error estimate little to act on (the integrals of §6 carry
  // the tolerance), so the default largest step is a hundredth of the platform period: the energy
  // balance then closes to ~1e-10 at rtol = 1e-6 (a twentieth gives ~3e-7).
  Result result;
  (void)detail::run_observed<BenchIdx>(sys, x, config, duration, ws, we,
                                       0.01 / config.bench.frequency, options.record_timeseries,
                                       result);
  check_summary_finite(result.summary, duration, [&] {
    return fmt::format("omega = {:.6g} rad/s, mode = {}", sys.probe(duration, x).omega,
                       mode_name(sys.mode()));
  });
  return result;
}

nlohmann::json bench_summary_to_json(const Summary& s, const Config& config) {
  nlohmann::json j = run_summary_json(s, config);
  j["bench"] = {{"amplitude_m", config.bench.amplitude},
                {"frequency_hz", config.bench.frequency},
                {"rectifier", rectifier_name(config.bench.rectifier)},
                {"policy", policy_name(config.control.policy)}};
  return j;
}

std::string bench_summary_to_text(const Summary& s, const Config& c) {
  fmt::memory_buffer o;
  auto out = std::back_inserter(o);
  const char* scheme = s.scheme == "rk4" ? "fixed-step RK4" : "adaptive Dormand-Prince 5(4)";
  fmt::format_to(out, "wavebuoy {} bench (docs/model.md §7) | {} | window {:g}-{:g} s",
                 version_string, scheme, s.window_start_s, s.window_end_s);
  if (c.sim.scheme == Scheme::rk4) fmt::format_to(out, " | dt {:g} s", c.sim.dt);
  fmt::format_to(out,
                 "\nplatform a = {:g} m, f = {:g} Hz, rectifier {} | I = {:g} kg m^2, "
                 "G = {:g} rad/m | relay {}, L = {:g} RPM\n\n",
                 c.bench.amplitude, c.bench.frequency, rectifier_name(c.bench.rectifier),
                 c.pto.inertia,
                 transmission(c.pto.chain_ratio, c.pto.gear_ratio, c.pto.sprocket_radius),
                 policy_name(c.control.policy), c.control.threshold_rpm);
  detail::append_run_figures(o, s);
  fmt::format_to(out, "  time coupled / loaded      {:9.1f} % / {:.1f} %\n",
                 100.0 * s.coupled_fraction, 100.0 * s.loaded_fraction);
  fmt::format_to(out, "  energy-balance residual    {:10.2e}   (docs/model.md §6)\n",
                 s.energy.residual);
  if (s.chain) detail::append_chain_line(o, s);
  detail::append_run_events(o, s);
  return fmt::to_string(o);
}

}  // namespace wavebuoy
