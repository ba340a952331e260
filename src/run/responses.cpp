// docs/model.md §19.4: the responses of a run for the extremes and fatigue studies.
#include "wavebuoy/run/responses.hpp"

#include <cmath>
#include <utility>

#include "wavebuoy/model/drivetrain.hpp"

namespace wavebuoy {

std::string_view response_name(Response r) {
  switch (r) {
    case Response::tension:
      return "tension_n";
    case Response::rpm:
      return "rpm";
    case Response::torque:
      return "torque_nm";
    case Response::excursion:
      return "excursion_m";
    case Response::speed:
      return "speed_m_s";
  }
  return "?";
}

double shaft_torque(const Config& config, double tension) {
  if (config.pto.type != PtoKind::chain) return 0.0;
  const double g =
      transmission(config.pto.chain_ratio, config.pto.gear_ratio, config.pto.sprocket_radius);
  return (tension - config.pto.spool_tension) / g;
}

ResponseSeries response_series(const Config& config, const TimeSeries& s, double z_eq) {
  ResponseSeries r;
  r.t = s.t;
  const std::size_t n = s.size();
  for (auto& v : r.x) v.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    r.x[0][i] = s.tension[i];
    r.x[1][i] = s.rpm[i];
    r.x[2][i] = shaft_torque(config, s.tension[i]);
    r.x[3][i] = std::abs(s.z[i] - z_eq);
    r.x[4][i] = std::abs(s.zdot[i]);
  }
  return r;
}

ResponseCollector::ResponseCollector(const Config& config, std::size_t expected)
    : config_(&config) {
  r_.t.reserve(expected);
  for (auto& v : r_.x) v.reserve(expected);
}

void ResponseCollector::push(const Sample& s) {
  // z and z' as sampled until finish() knows z_eq (the torque is filled there too).
  r_.t.push_back(s.t);
  r_.x[0].push_back(s.tension);
  r_.x[1].push_back(s.rpm);
  r_.x[3].push_back(s.z);
  r_.x[4].push_back(s.v);
}

ResponseSeries ResponseCollector::finish(double z_eq) {
  const std::size_t n = r_.t.size();
  r_.x[2].resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    r_.x[2][i] = shaft_torque(*config_, r_.x[0][i]);
    r_.x[3][i] = std::abs(r_.x[3][i] - z_eq);
    r_.x[4][i] = std::abs(r_.x[4][i]);
  }
  return std::move(r_);
}

ResponseSeries run_responses(const Config& config) {
  const double out = config.sim.output_dt > 0.0 ? config.sim.output_dt : config.sim.dt;
  ResponseCollector collect(config, static_cast<std::size_t>(config.sim.duration / out) + 2);
  RunOptions options;
  options.sink = &collect;
  const Result result = simulate(config, options);
  return collect.finish(result.summary.z_equilibrium_m);
}

}  // namespace wavebuoy
