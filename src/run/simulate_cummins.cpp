// docs/model.md §14: one run of the Cummins dynamics, its outputs and the buoy's energy balance
// (a translation unit of its own, so that the paper's runs in simulate.cpp keep the compiler's
// inlining of the integrators as before).
#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "cummins_summary.hpp"
#include "run_window.hpp"
#include "simulate_control.hpp"
#include "simulate_detail.hpp"
#include "wavebuoy/model/integrate.hpp"
#include "wavebuoy/run/inputs.hpp"
#include "wavebuoy/run/simulate.hpp"

namespace wavebuoy {

namespace {

// docs/model.md §14: one run of a Cummins system, its outputs and the buoy's energy balance.
template <std::size_t NX>
Result simulate_cummins(const Config& config, BuoyParams params, const CumminsParams& cp,
                        const RunOptions& options) {
  // docs/model.md §17: the linear PTO under its control policy.
  if (cp.pto == PtoKind::linear)
    return detail::simulate_linear_pto<NX>(config, std::move(params), cp, options);
  BasicBuoySystem<NX> sys(std::move(params), cp);
  auto x = sys.initial_state();
  const detail::RunWindow w = detail::run_window(config);
  Result result;
  result.series.sink = options.sink;
  result.series.cummins = true;
  const auto obs = detail::run_observed<detail::BuoyIdx>(
      sys, x, config, w.duration, w.start, w.end, 0.05 / config.wave.frequency,
      options.record_timeseries || options.sink != nullptr, result, sx::v);
  Summary& s = result.summary;
  detail::fill_cummins_summary(s, sys, cp, obs.start(), obs.end(), w.start, w.end);
  detail::finish_summary(config, sys, x, obs.peak_speed(), s);
  return result;
}

}  // namespace

Result detail::simulate_cummins_params(const Config& config, BuoyParams params,
                                       const CumminsParams& cp, const RunOptions& options) {
  check_buoy_policy(config);
  // docs/model.md §14: the system with room for the realisation's order.
  const std::size_t order = cp.radiation.order();
  if (order == 0) return simulate_cummins<sxc::integrals>(config, std::move(params), cp, options);
  if (order <= 4) {
    return simulate_cummins<sxc::integrals + 4>(config, std::move(params), cp, options);
  }
  if (order <= 8) {
    return simulate_cummins<sxc::integrals + 8>(config, std::move(params), cp, options);
  }
  if (order <= 16) {
    return simulate_cummins<sxc::integrals + 16>(config, std::move(params), cp, options);
  }
  throw ConfigError(
      SourceLocation{"hydro.radiation"}, "hydro.radiation",
      fmt::format("the radiation fit of {} has order {}, above the largest "
                  "supported (16)",
                  config.hydro.bem_file.empty() ? std::string("hulme") : config.hydro.bem_file,
                  order));
}

}  // namespace wavebuoy
