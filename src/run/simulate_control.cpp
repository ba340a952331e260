// docs/model.md §17: one run of the linear PTO under its control policy (passive or reactive,
// latching, declutching, MPC, a user-defined controller): the Cummins system of the model wrapped
// by the policy (control/), its outputs and the control figures.
#include "simulate_control.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "cummins_summary.hpp"
#include "run_window.hpp"
#include "simulate_detail.hpp"
#include "wavebuoy/control/controlled.hpp"
#include "wavebuoy/control/linear.hpp"
#include "wavebuoy/control/mpc_law.hpp"
#include "wavebuoy/model/integrate.hpp"
#include "wavebuoy/run/inputs.hpp"

namespace wavebuoy::detail {

namespace {

// docs/model.md §17: the peaks of the PTO force, its rate, the excursion and the speed over the
// averaging window. The rate is the secant between consecutive points with the same command (a
// command's change is a jump, not a rate); a discrete-time controller's change at a tick counts as
// |delta F| / control.dt.
template <class System>
class ControlPeaks {
 public:
  ControlPeaks(const System* sys, double tick_dt) : sys_(sys), tick_dt_(tick_dt) {}
  template <class State>
  void operator()(double t, const State& x) {
    const System& s = *sys_;
    const PtoCommand cmd = s.pto_command();
    const double f = s.held() ? s.hold_force(t, x) : s.pto_force(x[sx::z], x[sx::v]);
    force_ = std::max(force_, std::abs(f));
    excursion_ = std::max(excursion_, std::abs(x[sx::z] - s.equilibrium_z()));
    speed_ = std::max(speed_, std::abs(x[sx::v]));
    const double cmd_force = s.pto_command_force();
    if (has_last_) {
      const bool same = cmd == last_cmd_ && cmd_force == last_cmd_force_;
      if (same && t > last_t_) {
        rate_ = std::max(rate_, std::abs(f - last_f_) / (t - last_t_));
      } else if (!same && cmd == PtoCommand::force && last_cmd_ == PtoCommand::force &&
                 tick_dt_ > 0.0) {
        rate_ = std::max(rate_, std::abs(cmd_force - last_cmd_force_) / tick_dt_);
      }
    }
    has_last_ = true;
    last_t_ = t;
    last_f_ = f;
    last_cmd_ = cmd;
    last_cmd_force_ = cmd_force;
  }
  void fill(Summary& s) const {
    s.peak_pto_force_n = force_;
    s.peak_pto_force_rate_n_per_s = rate_;
    s.peak_excursion_m = excursion_;
    s.peak_speed_m_per_s = speed_;
  }

 private:
  const System* sys_;
  double tick_dt_;
  double force_ = 0.0, rate_ = 0.0, excursion_ = 0.0, speed_ = 0.0;
  bool has_last_ = false;
  double last_t_ = 0.0, last_f_ = 0.0, last_cmd_force_ = 0.0;
  PtoCommand last_cmd_ = PtoCommand::law;
};

// docs/model.md §17.3: a user's controller as a TickedPolicy's law.
struct UserLaw {
  control::Controller* controller;
  template <class System, class State>
  double force(const System& sys, double t, const State& x, std::uint64_t tick) const {
    control::Measurement m;
    m.t = t;
    m.z = x[sx::z];
    m.z_eq = sys.equilibrium_z();
    m.zdot = x[sx::v];
    m.eta = sys.sample(t, x).eta;
    m.excitation_force = sys.excitation_force(t);
    m.radiation_force = sys.memory_force(x);
    m.pto_force = sys.pto_command_force();
    m.tick = tick;
    const double f = controller->pto_force(m);
    if (!std::isfinite(f)) {
      throw NumericalError(t, fmt::format("the user-defined controller returned a PTO force of {} "
                                          "at t = {:.9g} s (tick {})",
                                          f, t, tick));
    }
    return f;
  }
};

// The tick of a discrete-time controller: control.dt, or `fallback`; the fixed-step scheme needs
// a whole number of steps per tick.
double tick_of(const Config& config, double fallback) {
  const double dt = config.control.dt > 0.0 ? config.control.dt : fallback;
  if (config.sim.scheme == Scheme::rk4) {
    const double steps = dt / config.sim.dt;
    if (std::abs(steps - std::round(steps)) > 1e-9 * steps || std::round(steps) < 1.0) {
      throw ConfigError(SourceLocation{"control.dt"}, "control.dt",
                        fmt::format("the controller's tick {:g} s is not a whole number of "
                                    "fixed steps (sim.dt = {:g} s): the rk4 scheme ticks at the "
                                    "end of a step",
                                    dt, config.sim.dt));
    }
  }
  return dt;
}

// One run of `sys` (the plain system or a Controlled one) with the control peaks, its summary.
template <class System>
Result run_linear(const Config& config, System& sys, const CumminsParams& cp,
                  const RunOptions& options, double tick_dt, bool spring_law) {
  auto x = sys.initial_state();
  const RunWindow w = run_window(config);
  Result result;
  result.series.sink = options.sink;
  result.series.cummins = true;
  const auto obs = run_observed<BuoyIdx>(sys, x, config, w.duration, w.start, w.end,
                                         0.05 / config.wave.frequency,
                                         options.record_timeseries || options.sink != nullptr,
                                         result, sx::v, ControlPeaks<System>(&sys, tick_dt));
  Summary& s = result.summary;
  fill_cummins_summary(s, sys, cp, obs.start(), obs.end(), w.start, w.end, spring_law);
  obs.hook().fill(s);
  finish_summary(config, sys, x, obs.peak_speed(), s);
  return result;
}

const char* policy_label(const Config& config, const RunOptions& options) {
  if (options.controller != nullptr) return "user";
  const LoadPolicy p = config.control.policy;
  return p == LoadPolicy::threshold ? "passive" : policy_name(p);
}

// The largest excess of each MPC bound (0 = no bound) over the run's peaks, and the relative one.
void fill_violations(Summary& s, const ControlConfig& k) {
  ControlDetails& d = s.control_details;
  const auto excess = [](double peak, double bound) {
    return bound > 0.0 ? std::max(0.0, peak - bound) : 0.0;
  };
  d.violation_force_n = excess(s.peak_pto_force_n, k.max_force);
  d.violation_force_rate_n_per_s = excess(s.peak_pto_force_rate_n_per_s, k.max_force_rate);
  d.violation_position_m = excess(s.peak_excursion_m, k.max_position);
  d.violation_velocity_m_per_s = excess(s.peak_speed_m_per_s, k.max_velocity);
  double rel = 0.0;
  if (k.max_force > 0.0) rel = std::max(rel, d.violation_force_n / k.max_force);
  if (k.max_force_rate > 0.0)
    rel = std::max(rel, d.violation_force_rate_n_per_s / k.max_force_rate);
  if (k.max_position > 0.0) rel = std::max(rel, d.violation_position_m / k.max_position);
  if (k.max_velocity > 0.0) rel = std::max(rel, d.violation_velocity_m_per_s / k.max_velocity);
  s.constraint_violation = rel;
}

// docs/model.md §17.4: the MPC's model of the run (its mass m + A_inf, C33, the radiation fit in
// the system's state order) and its options (0 = no bound).
control::MpcModel mpc_model(const Config& config, const CumminsParams& cp, double mass) {
  control::MpcModel m;
  m.mass = mass;
  m.stiffness = hydrostatic_stiffness(config, cp) + cp.pto_stiffness;
  m.radiation = control::in_system_order(cp.radiation);
  return m;
}

control::MpcOptions mpc_options(const ControlConfig& k) {
  control::MpcOptions o;
  const auto bound = [](double b) { return b > 0.0 ? b : control::MpcOptions::inf; };
  o.dt = k.mpc_dt;
  o.horizon = k.horizon;
  o.max_force = bound(k.max_force);
  o.max_force_rate = bound(k.max_force_rate);
  o.max_position = bound(k.max_position);
  o.max_velocity = bound(k.max_velocity);
  return o;
}

}  // namespace

template <std::size_t NX>
Result simulate_linear_pto(const Config& config, BuoyParams params, const CumminsParams& cp,
                           const RunOptions& options) {
  using Base = BasicBuoySystem<NX>;
  Base base(std::move(params), cp);
  Result result;
  const LoadPolicy policy = config.control.policy;
  if (options.controller != nullptr) {
    const double dt = tick_of(config, config.sim.dt);
    control::Controlled sys(std::move(base), control::TickedPolicy(UserLaw{options.controller}, dt,
                                                                   config.sim.duration));
    result = run_linear(config, sys, cp, options, dt, false);
    result.summary.control_details.ticks = sys.policy().ticks();
  } else if (policy == LoadPolicy::latch || policy == LoadPolicy::declutch) {
    const bool latch = policy == LoadPolicy::latch;
    using Kind = control::ReversalPolicy::Kind;
    control::Controlled sys(
        std::move(base),
        control::ReversalPolicy(latch ? Kind::latch : Kind::declutch,
                                latch ? config.control.latch_time : config.control.declutch_time));
    result = run_linear(config, sys, cp, options, 0.0, false);
    result.summary.control_details.reversals = sys.policy().reversals();
  } else if (policy == LoadPolicy::mpc) {
    const double dt = tick_of(config, config.control.mpc_dt);
    control::MpcLaw law(mpc_model(config, cp, base.buoy_mass()), mpc_options(config.control), dt);
    control::Controlled sys(std::move(base),
                            control::TickedPolicy(std::move(law), dt, config.sim.duration));
    result = run_linear(config, sys, cp, options, dt, false);
    ControlDetails& d = result.summary.control_details;
    const control::MpcLaw& l = sys.policy().law();
    d.ticks = sys.policy().ticks();
    d.mpc_solves = l.solves();
    d.mpc_failures = l.failures();
    d.mpc_solve_mean_s = l.solves() > 0 ? l.solve_seconds() / static_cast<double>(l.solves()) : 0.0;
    d.mpc_solve_max_s = l.max_solve_seconds();
  } else {  // passive (reactive with pto.stiffness < 0)
    result = run_linear(config, base, cp, options, 0.0, true);
  }
  result.summary.control_details.policy = policy_label(config, options);
  fill_violations(result.summary, config.control);
  return result;
}

template Result simulate_linear_pto<sxc::integrals>(const Config&, BuoyParams, const CumminsParams&,
                                                    const RunOptions&);
template Result simulate_linear_pto<sxc::integrals + 4>(const Config&, BuoyParams,
                                                        const CumminsParams&, const RunOptions&);
template Result simulate_linear_pto<sxc::integrals + 8>(const Config&, BuoyParams,
                                                        const CumminsParams&, const RunOptions&);
template Result simulate_linear_pto<sxc::integrals + 16>(const Config&, BuoyParams,
                                                         const CumminsParams&, const RunOptions&);

}  // namespace wavebuoy::detail
