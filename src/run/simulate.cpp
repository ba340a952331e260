// docs/model.md §5–§6: one run, its observer and its outputs.
#include "wavebuoy/run/simulate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "run_window.hpp"
#include "simulate_detail.hpp"
#include "wavebuoy/control/chain_policy.hpp"
#include "wavebuoy/model/integrate.hpp"
#include "wavebuoy/run/inputs.hpp"

namespace wavebuoy {

void TimeSeries::reserve(std::size_t n) {
  if (sink != nullptr) return;
  for (auto* v : {&t, &eta, &z, &zdot, &omega, &rpm, &tension, &power, &load}) v->reserve(n);
  mode.reserve(n);
  if (cummins) {
    radiation_force.reserve(n);
    pto_force.reserve(n);
  }
  if (cummins) {
    radiation_force.reserve(n);
    pto_force.reserve(n);
  }
}

void TimeSeries::push(const Sample& s) {
  if (sink != nullptr) {
    sink->push(s);
    return;
  }
  t.push_back(s.t);
  eta.push_back(s.eta);
  z.push_back(s.z);
  zdot.push_back(s.v);
  omega.push_back(s.omega);
  rpm.push_back(s.rpm);
  tension.push_back(s.tension);
  power.push_back(s.power);
  load.push_back(s.load);
  mode.push_back(s.mode);
  if (cummins) {
    radiation_force.push_back(s.radiation_force);
    pto_force.push_back(s.pto_force);
  }
}

// docs/model.md §9.
PhysicalBounds regular_wave_bounds(const Config& c) {
  PhysicalBounds b;
  const double rho = c.water.density, g = c.water.gravity;
  const double H = 2.0 * c.wave.amplitude, T = 1.0 / c.wave.frequency;
  const double omega = 2.0 * hydro::pi * c.wave.frequency;
  const double k = wavenumber(omega, g, c.wave.depth);
  double cg = g / (2.0 * omega);  // deep water
  if (c.wave.depth > 0.0 && k * c.wave.depth < 20.0) {
    const double kh = k * c.wave.depth;
    cg = 0.5 * omega / k * (1.0 + 2.0 * kh / std::sinh(2.0 * kh));
  }
  b.energy_flux_w_per_m = rho * g * H * H / 8.0 * cg;  // deep: rho g^2 H^2 T / (32 pi)
  b.wavelength_m = 2.0 * hydro::pi / k;
  b.capture_width_bound_w = b.energy_flux_w_per_m * b.wavelength_m / (2.0 * hydro::pi);
  // The body's volume (docs/model.md §18 for a hull other than the sphere).
  const double volume = c.buoy.shape == hull::Shape::sphere ? hydro::sphere_volume(c.buoy.radius)
                                                            : buoy_hull(c)->total_volume();
  b.budal_bound_w = hydro::pi * rho * g * H * volume / (4.0 * T);
  return b;
}

namespace detail {

void check_buoy_policy(const Config& config) {
  // The relay policies of the prototype (docs/model.md §7) are only modelled on the bench.
  const LoadPolicy p = config.control.policy;
  if (p == LoadPolicy::threshold_upstroke || p == LoadPolicy::always) {
    throw ConfigError(SourceLocation{"control.policy"}, "control.policy",
                      std::string("control.policy = \"") +
                          (p == LoadPolicy::always ? "always" : "threshold_upstroke") +
                          "\" is only available in bench mode (wavebuoy bench)");
  }
}

RunWindow run_window(const Config& config) {
  RunWindow w;
  w.duration = config.sim.duration;
  w.start = config.sim.average_start;
  w.end = config.sim.average_end > 0.0 ? config.sim.average_end : w.duration;
  return w;
}

}  // namespace detail

Result detail::simulate_params(const Config& config, BuoyParams params, const RunOptions& options) {
  check_buoy_policy(config);
  if (options.controller != nullptr) {  // docs/model.md §17.3
    const auto refuse = [](const char* key, const std::string& why) {
      throw ConfigError(SourceLocation{key}, key,
                        "a user-defined controller drives the linear PTO's force: " + why);
    };
    if (config.pto.type != PtoKind::linear) refuse("pto.type", "set pto.type = \"linear\"");
    if (config.control.policy != LoadPolicy::threshold &&
        config.control.policy != LoadPolicy::passive) {
      refuse("control.policy", "it replaces control.policy (leave it at its default)");
    }
    if (config.pto.damping != 0.0 || config.pto.stiffness != 0.0) {
      refuse(config.pto.damping != 0.0 ? "pto.damping" : "pto.stiffness",
             "leave pto.damping and pto.stiffness at 0");
    }
  }
  if (is_chain_policy(config.control.policy) && config.pto.type == PtoKind::chain)
    return simulate_chain_control_params(config, std::move(params), options);
  if (config.pto.chain_stiffness > 0.0)
    return simulate_chain_params(config, std::move(params), options);
  if (cummins_active(config)) {
    const CumminsParams cp = cummins_params(config, params.sea);
    return simulate_cummins_params(config, std::move(params), cp, options);
  }
  BuoySystem sys(std::move(params));
  BuoyState x = sys.initial_state();
  // docs/model.md §6 over the window [ws, we]; the adaptive step is at most a twentieth of a wave.
  const detail::RunWindow w = detail::run_window(config);
  Result result;
  result.series.sink = options.sink;
  const auto obs = detail::run_observed<detail::BuoyIdx>(
      sys, x, config, w.duration, w.start, w.end, 0.05 / config.wave.frequency,
      options.record_timeseries || options.sink != nullptr, result, sx::v);
  detail::finish_summary(config, sys, x, obs.peak_speed(), result.summary);
  return result;
}

Result simulate(const Config& config, const RunOptions& options) {
  detail::check_buoy_policy(config);
  return detail::simulate_params(config, buoy_params(config), options);
}

Result simulate(const Config& config, const Sea& sea, const RunOptions& options) {
  detail::check_buoy_policy(config);
  return detail::simulate_params(config, buoy_params(config, sea), options);
}

}  // namespace wavebuoy
