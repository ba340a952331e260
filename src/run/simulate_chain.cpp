// docs/model.md §16: one run of the buoy with a compliant chain (a translation unit of its own, so
// that the paper's runs in simulate.cpp keep the compiler's inlining of the integrators).
#include <string>

#include <fmt/format.h>

#include "chain_detail.hpp"
#include "run_window.hpp"
#include "simulate_detail.hpp"
#include "wavebuoy/model/chain_system.hpp"
#include "wavebuoy/model/integrate.hpp"
#include "wavebuoy/run/inputs.hpp"
#include "wavebuoy/run/simulate.hpp"

namespace wavebuoy {

namespace {

// docs/model.md §16: the Cummins dynamics (§14) are not combined with the compliant chain; the
// first key that asks for them, for the error message.
std::string cummins_key(const Config& c) {
  if (c.hydro.radiation != Radiation::none) return "hydro.radiation";
  if (c.hydro.excitation != ExcitationModel::froude_krylov) return "hydro.excitation";
  if (c.hydro.hydrostatics != Hydrostatics::nonlinear) return "hydro.hydrostatics";
  if (c.pto.type != PtoKind::chain) return "pto.type";
  if (!std::isnan(c.sim.initial_z)) return "sim.initial_z";
  return "sim.initial_zdot";
}

}  // namespace

Result detail::simulate_chain_params(const Config& config, BuoyParams params,
                                     const RunOptions& options) {
  check_buoy_policy(config);
  if (cummins_active(config)) {
    const std::string key = cummins_key(config);
    throw ConfigError(SourceLocation{"pto.chain_stiffness"}, "pto.chain_stiffness",
                      fmt::format("pto.chain_stiffness = {:g} N/m (the compliant chain, "
                                  "docs/model.md §16) is not combined with the Cummins dynamics "
                                  "that {} asks for (docs/model.md §14): use one or the other",
                                  config.pto.chain_stiffness, key));
  }
  const ChainParams chain{config.pto.chain_stiffness, config.pto.chain_damping};
  const Drivetrain& d = params.drive;
  check_chain_rk4(config, 1.0 / params.m + 1.0 / (d.inertia * d.G * d.G));
  ChainBuoySystem sys(std::move(params), chain);
  auto x = sys.initial_state();
  const RunWindow w = run_window(config);
  Result result;
  result.series.sink = options.sink;
  const auto obs = run_observed<BuoyIdx>(
      sys, x, config, w.duration, w.start, w.end, 0.05 / config.wave.frequency,
      options.record_timeseries || options.sink != nullptr, result, sx::v);
  const auto& a = obs.start();
  const auto& b = obs.end();
  const double da = a[scx::stretch], db = b[scx::stretch];
  add_chain_to_summary(result.summary, chain, sys.params().drive.G,
                       0.5 * chain.stiffness * (db * db - da * da),
                       b[scx::e_damp] - a[scx::e_damp]);
  finish_summary(config, sys, x, obs.peak_speed(), result.summary);
  return result;
}

}  // namespace wavebuoy
