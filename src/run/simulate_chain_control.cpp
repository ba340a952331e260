// docs/model.md §17.5: one run of the chain drive under one of its control policies (latch,
// declutch, table, mppt) on the paper's system or a Cummins system with a chain (a translation
// unit of its own, so that the paper's runs in simulate.cpp keep the compiler's inlining).
#include <string>

#include <fmt/format.h>

#include "cummins_summary.hpp"
#include "run_window.hpp"
#include "simulate_detail.hpp"
#include "wavebuoy/control/chain_policy.hpp"
#include "wavebuoy/model/chain_actuated.hpp"
#include "wavebuoy/model/integrate.hpp"
#include "wavebuoy/run/inputs.hpp"
#include "wavebuoy/run/simulate.hpp"

namespace wavebuoy {

namespace {

const char* chain_policy_name(LoadPolicy p) {
  switch (p) {
    case LoadPolicy::latch:
      return "latch";
    case LoadPolicy::declutch:
      return "declutch";
    case LoadPolicy::table:
      return "table";
    default:
      return "mppt";
  }
}

// docs/model.md §17.5's outputs: the time latched and declutched in the window, the latches not
// held, the thresholds of mppt, the peaks; the chain's PTO force is its tension (it only pulls).
template <class System>
void fill_control_summary(Summary& s, const Config& config, const System& sys, double ws,
                          double we) {
  const ChainActuation& a = sys.actuation();
  const double span = we - ws;
  s.control = true;
  ControlDetails& d = s.control_details;
  d.policy = chain_policy_name(config.control.policy);
  d.reversals = a.reversals;
  d.ticks = a.ticks;
  d.latch_failures = a.latch_failures;
  s.latched_fraction = ChainActuation::overlap(a.held, ws, we) / span;
  s.declutched_fraction = ChainActuation::overlap(a.declutched, ws, we) / span;
  const double scheduled =
      ChainActuation::overlap(a.held, ws, we) + ChainActuation::overlap(a.unheld, ws, we);
  d.unheld_fraction = scheduled > 0.0 ? ChainActuation::overlap(a.unheld, ws, we) / scheduled : 0.0;
  d.final_threshold_rpm = config.control.policy == LoadPolicy::mppt && !a.thresholds.empty()
                              ? a.thresholds.back().second
                              : config.control.threshold_rpm;
  // The time average of the threshold over the window (mppt; the threshold otherwise).
  double sum = 0.0;
  for (std::size_t i = 0; i < a.thresholds.size(); ++i) {
    const double t0 = a.thresholds[i].first;
    const double t1 = i + 1 < a.thresholds.size() ? a.thresholds[i + 1].first : we;
    sum += a.thresholds[i].second * std::max(0.0, std::min(t1, we) - std::max(t0, ws));
  }
  d.mean_threshold_rpm = a.thresholds.empty() ? config.control.threshold_rpm : sum / span;
  s.mean_pto_absorbed_power_w = s.mean_absorbed_power_w;
  s.mean_pto_returned_power_w = 0.0;
  s.peak_pto_force_n = s.peak_tension_n;
  s.peak_excursion_m = sys.peak_excursion();
  s.peak_speed_m_per_s = sys.peak_speed();
}

template <std::size_t NX>
Result simulate_actuated(const Config& config, BuoyParams params, const CumminsParams& cp,
                         const RunOptions& options) {
  const ChainPolicy policy(config);
  params.relay = policy.relay(params.relay);
  ChainActuatedSystem<NX> sys(std::move(params), policy.actuators(), cp);
  const detail::RunWindow w = detail::run_window(config);
  sys.set_peak_window(w.start, w.end);
  auto x = sys.initial_state();
  Result result;
  result.series.sink = options.sink;
  result.series.cummins = NX > 0;
  const auto obs = detail::run_observed<detail::BuoyIdx>(
      sys, x, config, w.duration, w.start, w.end, 0.05 / config.wave.frequency,
      options.record_timeseries || options.sink != nullptr, result, sx::v);
  Summary& s = result.summary;
  if constexpr (NX > 0) {
    detail::fill_cummins_summary(s, sys, cp, obs.start(), obs.end(), w.start, w.end);
  }
  fill_control_summary(s, config, sys, w.start, w.end);
  detail::finish_summary(config, sys, x, obs.peak_speed(), s);
  return result;
}

}  // namespace

Result detail::simulate_chain_control_params(const Config& config, BuoyParams params,
                                             const RunOptions& options) {
  check_buoy_policy(config);
  const std::string policy = chain_policy_name(config.control.policy);
  if (config.pto.chain_stiffness > 0.0) {
    throw ConfigError(SourceLocation{"control.policy"}, "control.policy",
                      fmt::format("control.policy = \"{}\" is not available with the compliant "
                                  "chain (pto.chain_stiffness = {:g} N/m, docs/model.md §16): its "
                                  "actuators act on the rigid chain of §4 (set pto.chain_stiffness "
                                  "= 0 or control.policy = \"threshold\")",
                                  policy, config.pto.chain_stiffness));
  }
  if (!cummins_active(config)) {
    return simulate_actuated<0>(config, std::move(params), CumminsParams{}, options);
  }
  const CumminsParams cp = cummins_params(config, params.sea);
  const std::size_t order = cp.radiation.order();
  if (order == 0) return simulate_actuated<sxc::integrals>(config, std::move(params), cp, options);
  if (order <= 4) {
    return simulate_actuated<sxc::integrals + 4>(config, std::move(params), cp, options);
  }
  if (order <= 8) {
    return simulate_actuated<sxc::integrals + 8>(config, std::move(params), cp, options);
  }
  if (order <= 16) {
    return simulate_actuated<sxc::integrals + 16>(config, std::move(params), cp, options);
  }
  throw ConfigError(
      SourceLocation{"hydro.radiation"}, "hydro.radiation",
      fmt::format("the radiation fit has order {}, above the largest supported (16)", order));
}

}  // namespace wavebuoy
