// Integrators for hybrid systems (docs/model.md §5), independent of the physics. A System provides
//   void operator()(const State& x, State& dxdt, double t) const;   // RHS, discrete state held
//   int guards(const State& x, double t, Guards& g) const;          // stay valid while g_i >= 0
//   void handle(int i, double t, State& x);                         // switching rule for guard i
//   void after_fixed_step(double t, State& x);                      // fixed-step re-decision
//   void check(double t, const State& x) const;                     // throws on runaway
//   void prepare_fixed_step(double t, double h) const;              // optional, before a step
//   void prepare_step(double t) const;                    // optional, before an adaptive step
// An Observer provides
//   void point(double t, const State& x);   // every accepted point, both sides of every event
//   void sample(double t, const State& x);  // the uniform output grid (if output_dt > 0)
//   void mark(std::size_t i, double t, const State& x);  // at each requested mark time
// Both schemes use Boost.Odeint steppers: runge_kutta4_classic (the paper's; or the same formula
// on local arrays for a System with local_rk4_stages, see integrate_fixed_rk4) and the
// dense-output Dormand-Prince 5(4) with switching instants located on the dense output.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <tuple>
#include <utility>

#include <fmt/format.h>

#include <boost/numeric/odeint/stepper/controlled_runge_kutta.hpp>
#include <boost/numeric/odeint/stepper/dense_output_runge_kutta.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta4_classic.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_dopri5.hpp>
#include <boost/numeric/odeint/util/odeint_error.hpp>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/model/types.hpp"

namespace wavebuoy {

struct IntegrationOptions {
  double t0 = 0.0;
  double t1 = 60.0;
  double dt = 0.02;    // fixed step (rk4)
  double rtol = 1e-6;  // adaptive
  double atol = 1e-8;
  double max_step = 0.25;         // adaptive
  double output_dt = 0.0;         // 0 = no uniform samples
  std::span<const double> marks;  // sorted times in [t0, t1] reported through Observer::mark
  std::size_t max_events = 10'000'000;
  // Adaptive: the step budget. 0 derives it from the run: the steps of an average step of a
  // thousandth of max_step over [t0, t1], plus a million (about 200 times what the runs of the
  // test suite take), at most kStepBudget (types.hpp); more steps, or a step below 64 ulp of the
  // run's largest time, is a failure.
  std::size_t max_steps = 0;
};

struct IntegrationStats {
  std::size_t steps = 0;
  std::size_t rhs_evaluations = 0;
  std::size_t events = 0;
};

namespace detail {

// Illinois (modified regula falsi) on a bracket with g(a) >= 0 > g(b). Returns a time just past
// the root (g < 0 there) within `tol` of it.
template <class G>
double locate_crossing(G&& g, double a, double ga, double b, double gb, double tol) {
  int side = 0;
  for (int it = 0; it < 200 && b - a > tol; ++it) {
    double c = (ga * b - gb * a) / (ga - gb);
    if (!(c > a && c < b)) c = 0.5 * (a + b);
    // keep the iterate away from the ends so that the bracket shrinks on both sides
    const double guard = 0.01 * (b - a);
    c = std::clamp(c, a + std::min(guard, tol * 0.5), b - std::min(guard, tol * 0.5));
    const double gc = g(c);
    if (gc < 0.0) {
      b = c;
      gb = gc;
      if (side == -1) ga *= 0.5;
      side = -1;
    } else {
      a = c;
      ga = gc;
      if (side == 1) gb *= 0.5;
      side = 1;
    }
  }
  return b;
}

// Handles every guard that is already negative at (t, x), as switching instants at t.
template <class System, class State, class Observer>
void settle(System& sys, double t, State& x, Observer& obs, IntegrationStats& stats,
            const IntegrationOptions& opt) {
  typename System::Guards g{};
  for (int round = 0;; ++round) {
    const int n = sys.guards(x, t, g);
    int fired = -1;
    for (int i = 0; i < n; ++i) {
      if (g[static_cast<std::size_t>(i)] < 0.0) {
        fired = i;
        break;
      }
    }
    if (fired < 0) return;
    if (round >= 16 || stats.events >= opt.max_events) {
      sys.check(t, x);
      throw NumericalError(t, "the switching logic does not settle at t = " + std::to_string(t) +
                                  " s (chattering between modes)");
    }
    sys.handle(fired, t, x);
    ++stats.events;
    obs.point(t, x);
  }
}

// Step-size control of the adaptive scheme: a PI controller (Hairer, Norsett & Wanner, Solving
// ODEs I, sect. II.4, as in their DOPRI5 code: safety 0.9, beta = 0.04, the step within [1/5, 10]
// of the last, no growth right after a rejection) in Boost.Odeint's step-adjuster interface.
// Odeint's default only grows the step when the error is below 1/2 and so rejects more steps;
// over six test cases this needs 8.5 % fewer right-hand sides at the same accuracy. The exponent
// alpha = 1/5 (the order of the error estimate + 1) measured better here than Hairer's 0.17.
class PiStepAdjuster {
 public:
  using time_type = double;
  using value_type = double;
  explicit PiStepAdjuster(double max_dt = 0.0) : max_dt_(max_dt) {}

  // The step of error `err` > 1 is rejected: shrink (by at most 5), no growth on the next success.
  double decrease_step(double dt, double err, int /*error_order*/) {
    rejected_ = true;
    return limit(dt * std::max(0.2, safety * std::exp(-alpha * std::log(err))));
  }
  // Accepted with err <= 1: h_new = h * safety * err^-alpha * err_prev^beta, within [1/5, 10]
  // (one log and one exp per step: the log of the error is kept for the next).
  double increase_step(double dt, double err, int /*stepper_order*/) {
    const double log_err = std::log(err);
    double factor =
        std::clamp(safety * std::exp(beta * log_err_prev_ - alpha * log_err), 0.2, 10.0);
    if (rejected_) factor = std::min(factor, 1.0);
    rejected_ = false;
    log_err_prev_ = std::max(log_err, log_err_floor);
    return limit(dt * factor);
  }
  [[nodiscard]] bool check_step_size_limit(double dt) const {
    return max_dt_ == 0.0 || std::abs(dt) <= max_dt_;
  }
  [[nodiscard]] double get_max_dt() const { return max_dt_; }

 private:
  static constexpr double safety = 0.9, beta = 0.04, alpha = 0.2;
  [[nodiscard]] double limit(double dt) const { return max_dt_ > 0.0 ? std::min(dt, max_dt_) : dt; }
  double max_dt_;
  static constexpr double log_err_floor = -9.210340371976182;  // log(1e-4), Hairer's floor
  double log_err_prev_ = log_err_floor;                        // and his err_prev of the start
  bool rejected_ = false;
};

// The adaptive scheme's failure to make progress (out of the stepping loop's way).
[[noreturn, gnu::cold, gnu::noinline]] inline void give_up(double t, double h, std::size_t steps,
                                                           const char* why) {
  throw NumericalError(t, fmt::format("the adaptive scheme gives up at t = {:.9g} s: {} (step "
                                      "size {:.3g} s after {} steps)",
                                      t, why, h, steps));
}

}  // namespace detail

// docs/model.md §5, the paper's scheme: explicit RK4 at fixed dt, discrete state held through the
// four stages and re-decided after each step. Marks are reported at the first step point at or
// after each mark time.
namespace detail {

// The fixed-step grid of docs/model.md §5: n steps of dt from t0, the last one landing on t1 (the
// nominal step; the grid t0 + i dt only rounds differently).
struct FixedGrid {
  explicit FixedGrid(const IntegrationOptions& o)
      : n(checked_steps(o)),
        t0(o.t0),
        t1(o.t1),
        dt(o.dt),
        every(o.output_dt > 0.0 ? std::max<std::size_t>(
                                      1, static_cast<std::size_t>(std::llround(o.output_dt / o.dt)))
                                : 0) {}
  // (t1 - t0) / dt, within the step budget (ConfigError naming sim.dt otherwise).
  static std::size_t checked_steps(const IntegrationOptions& o) {
    const double steps = (o.t1 - o.t0) / o.dt;
    if (!(steps <= kStepBudget)) {
      throw ConfigError(SourceLocation{"sim.dt"}, "sim.dt",
                        fmt::format("{:.3g} steps ({} s at dt = {} s) exceed the step budget "
                                    "of {:.0e} steps",
                                    steps, o.t1 - o.t0, o.dt, kStepBudget));
    }
    return static_cast<std::size_t>(std::llround(steps));
  }
  [[nodiscard]] double t_prev(std::size_t i) const { return t0 + static_cast<double>(i - 1) * dt; }
  [[nodiscard]] double t(std::size_t i) const {
    return (i == n) ? t1 : t0 + static_cast<double>(i) * dt;
  }
  [[nodiscard]] double h(std::size_t i) const { return (i == n) ? t(i) - t_prev(i) : dt; }
  std::size_t n;
  double t0, t1, dt;
  std::size_t every;  // a uniform sample every `every` steps (0: none)
};

// Marks are reported at the first step point at or after each mark time.
class MarkCursor {
 public:
  explicit MarkCursor(const IntegrationOptions& o) : marks_(o.marks), slack_(1e-9 * o.dt) {}
  // Whether report(t, ...) would report a mark.
  [[nodiscard]] bool due(double t) const {
    return next_ < marks_.size() && marks_[next_] <= t + slack_;
  }
  // The next mark's time (+infinity when none is left) and the slack of due(t), which is
  // next_mark() <= t + slack().
  [[nodiscard]] double next_mark() const {
    return next_ < marks_.size() ? marks_[next_] : std::numeric_limits<double>::infinity();
  }
  [[nodiscard]] double slack() const { return slack_; }
  template <class State, class Observer>
  void report(double t, const State& x, Observer& obs) {
    while (next_ < marks_.size() && marks_[next_] <= t + slack_) {
      obs.mark(next_, t, x);
      ++next_;
    }
  }

 private:
  std::span<const double> marks_;
  double slack_;
  std::size_t next_ = 0;
};

// What follows each fixed step: the re-decision of the discrete state, the runaway check, the
// observer's point, sample and marks.
template <class System, class State, class Observer>
void after_fixed_step(System& sys, State& x, const FixedGrid& grid, std::size_t i, double t,
                      Observer& obs, MarkCursor& marks, IntegrationStats& stats) {
  sys.after_fixed_step(t, x);
  sys.check(t, x);
  ++stats.steps;
  obs.point(t, x);
  if (grid.every && i % grid.every == 0) obs.sample(t, x);
  marks.report(t, x, obs);
}

// A stage's right-hand side: the System's forced-inline variant if it has one (rhs_inline).
template <class System, class State>
[[gnu::always_inline]] inline void stage_rhs(const System& sys, const State& x, State& dxdt,
                                             double t) {
  if constexpr (requires { sys.rhs_inline(x, dxdt, t); }) {
    sys.rhs_inline(x, dxdt, t);
  } else {
    sys(x, dxdt, t);
  }
}

// docs/model.md §5: one step of the classic RK4 on local arrays, with the operations of Odeint's
// runge_kutta4_classic and its default algebra in the same order (so the same bits): k1 at (x, t),
// k2 at x + (dt/2) k1, k3 at x + (dt/2) k2 (both at t + dt/2), k4 at x + dt k3 (t + dt), and
// x + dt/6 k1 + dt/3 k2 + dt/3 k3 + dt/6 k4. The stage states and derivatives live in this
// function's frame, next to each other, instead of in a stepper object (for the systems that ask
// for it: see integrate_fixed_rk4).
template <class System, class State>
[[gnu::always_inline]] inline void rk4_classic_step_local(const System& sys, State& x, double t,
                                                          double dt) {
  constexpr std::size_t n = std::tuple_size_v<State>;
  alignas(64) State k1, k2, k3, k4, y;
  stage_rhs(sys, x, k1, t);
  const double dh = dt / 2.0;
  const double th = t + dh;
  for (std::size_t i = 0; i < n; ++i) y[i] = 1.0 * x[i] + dh * k1[i];
  stage_rhs(sys, y, k2, th);
  for (std::size_t i = 0; i < n; ++i) y[i] = 1.0 * x[i] + dh * k2[i];
  stage_rhs(sys, y, k3, th);
  for (std::size_t i = 0; i < n; ++i) y[i] = 1.0 * x[i] + dt * k3[i];
  stage_rhs(sys, y, k4, t + dt);
  const double dt6 = dt / 6.0;
  const double dt3 = dt / 3.0;
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = 1.0 * x[i] + dt6 * k1[i] + dt3 * k2[i] + dt3 * k3[i] + dt6 * k4[i];
  }
}

}  // namespace detail

// docs/model.md §5, the paper's scheme: explicit RK4 at fixed dt, discrete state held through the
// four stages and re-decided after each step. Marks are reported at the first step point at or
// after each mark time. A System with `static constexpr bool local_rk4_stages = true` is stepped
// by detail::rk4_classic_step_local (the same bits as Odeint's stepper); the others by Odeint's
// runge_kutta4_classic.
template <class System, class State, class Observer>
IntegrationStats integrate_fixed_rk4(System& sys, State& x, const IntegrationOptions& opt,
                                     Observer& obs) {
  namespace odeint = boost::numeric::odeint;
  // The classic form: x + (dt/2) k1, x + (dt/2) k2, x + dt k3 and x + dt/6 k1 + dt/3 k2 + dt/3 k3
  // + dt/6 k4, stage times t, t + dt/2, t + dt (no zero-weighted terms, unlike runge_kutta4).
  odeint::runge_kutta4_classic<State> stepper;
  IntegrationStats stats;
  const auto rhs = [&sys](const State& s, State& d, double t) { sys(s, d, t); };
  constexpr bool local_stages = [] {
    if constexpr (requires { System::local_rk4_stages; }) {
      return static_cast<bool>(System::local_rk4_stages);
    } else {
      return false;
    }
  }();
  const detail::FixedGrid grid(opt);
  detail::MarkCursor marks(opt);
  obs.point(opt.t0, x);
  if (grid.every) obs.sample(opt.t0, x);
  marks.report(opt.t0, x, obs);
  for (std::size_t i = 1; i <= grid.n; ++i) {
    const double t_prev = grid.t_prev(i), t = grid.t(i), h = grid.h(i);
    if constexpr (requires { sys.prepare_fixed_step(t_prev, h); }) {
      sys.prepare_fixed_step(t_prev, h);
    }
    if constexpr (local_stages) {
      detail::rk4_classic_step_local(sys, x, t_prev, h);
    } else {
      stepper.do_step(rhs, x, t_prev, h);
    }
    detail::after_fixed_step(sys, x, grid, i, t, obs, marks, stats);
  }
  stats.rhs_evaluations = 4 * stats.steps;
  return stats;
}

// docs/model.md §5, the accurate scheme: adaptive Dormand-Prince 5(4) with dense output; every
// switching instant is located as a root of the guard functions on the dense output, the
// discrete state is switched there and the stepper restarted.
template <class System, class State, class Observer>
IntegrationStats integrate_adaptive_events(System& sys, State& x, const IntegrationOptions& opt,
                                           Observer& obs) {
  namespace odeint = boost::numeric::odeint;
  using Dopri = odeint::runge_kutta_dopri5<State>;
  using Checker = odeint::default_error_checker<double, typename Dopri::algebra_type,
                                                typename Dopri::operations_type>;
  using Controlled = odeint::controlled_runge_kutta<Dopri, Checker, detail::PiStepAdjuster>;
  odeint::dense_output_runge_kutta<Controlled> stepper(
      Controlled(Checker(opt.atol, opt.rtol), detail::PiStepAdjuster(opt.max_step), Dopri()));
  IntegrationStats stats;
  std::size_t rhs_calls = 0;
  const auto rhs = [&sys, &rhs_calls](const State& s, State& d, double t) {
    ++rhs_calls;
    sys(s, d, t);
  };
  const double t_end = opt.t1;
  const double time_tol = 4.0 * std::numeric_limits<double>::epsilon() *
                          std::max({1.0, std::abs(opt.t0), std::abs(t_end)});
  double next_sample = opt.t0;
  std::size_t sample_index = 0;
  std::size_t next_mark = 0;
  State tmp{};

  // Uniform samples and marks in (from, to] from the dense output of the current step
  // (or exactly at `to` from `x_to`).
  auto emit_until = [&](double to, const State& x_to, bool inclusive) {
    if (opt.output_dt > 0.0) {
      while (next_sample < to || (inclusive && next_sample <= to)) {
        if (next_sample >= to) {
          obs.sample(next_sample, x_to);
        } else {
          stepper.calc_state(next_sample, tmp);
          obs.sample(next_sample, tmp);
        }
        ++sample_index;
        next_sample = opt.t0 + static_cast<double>(sample_index) * opt.output_dt;
        if (next_sample > t_end + time_tol) break;
      }
    }
    while (next_mark < opt.marks.size() &&
           (opt.marks[next_mark] < to || (inclusive && opt.marks[next_mark] <= to))) {
      const double tm = opt.marks[next_mark];
      if (tm >= to) {
        obs.mark(next_mark, tm, x_to);
      } else {
        stepper.calc_state(tm, tmp);
        obs.mark(next_mark, tm, tmp);
      }
      ++next_mark;
    }
  };

  double t = opt.t0;
  detail::settle(sys, t, x, obs, stats, opt);
  obs.point(t, x);
  if (opt.output_dt > 0.0) {
    obs.sample(t, x);
    sample_index = 1;
    next_sample = opt.t0 + opt.output_dt;
  }
  while (next_mark < opt.marks.size() && opt.marks[next_mark] <= t) {
    obs.mark(next_mark, t, x);
    ++next_mark;
  }
  double h = std::min(opt.max_step, 1e-3 * std::max(1.0, t_end - opt.t0));
  stepper.initialize(x, t, h);
  typename System::Guards g{};
  typename System::Guards g0{};
  int n0 = sys.guards(x, t, g0);

  // Bounded time: a step budget and a step-size floor (both checked once per step).
  const double span = t_end - opt.t0;
  const std::size_t max_steps =
      opt.max_steps > 0 ? opt.max_steps
                        : static_cast<std::size_t>(std::min(
                              1e6 + 1e3 * span / std::min(opt.max_step, span), kStepBudget));
  const double h_floor = 16.0 * time_tol;

  while (t < t_end) {
    if constexpr (requires { sys.prepare_step(t); }) sys.prepare_step(t);
    const auto [ta, tb] = stepper.do_step(rhs);
    if (++stats.steps > max_steps || tb - ta < h_floor) [[unlikely]] {
      detail::give_up(
          t, tb - ta, stats.steps,
          stats.steps > max_steps ? "the step budget is exhausted" : "the step size underflows");
    }
    const State& xb = stepper.current_state();
    sys.check(tb, xb);
    const int n = sys.guards(xb, tb, g);
    // Earliest crossing among the guards that went negative in this step.
    int fired = -1;
    double t_event = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) {
      const auto iu = static_cast<std::size_t>(i);
      if (!(g[iu] < 0.0)) continue;
      const double ga = (i < n0) ? std::max(g0[iu], 0.0) : 0.0;
      auto gi = [&](double tc) {
        stepper.calc_state(tc, tmp);
        typename System::Guards gg{};
        sys.guards(tmp, tc, gg);
        return gg[iu];
      };
      const double te =
          detail::locate_crossing(gi, ta, ga, tb, g[iu], time_tol * 8.0 + 1e-13 * (tb - ta));
      if (te < t_event) {
        t_event = te;
        fired = i;
      }
    }
    if (fired >= 0 && t_event <= t_end) {
      stepper.calc_state(t_event, x);
      emit_until(t_event, x, false);
      obs.point(t_event, x);
      sys.handle(fired, t_event, x);
      ++stats.events;
      if (stats.events > opt.max_events) {
        throw NumericalError(t_event,
                             "too many switching events (" + std::to_string(stats.events) + ")");
      }
      obs.point(t_event, x);
      detail::settle(sys, t_event, x, obs, stats, opt);
      sys.check(t_event, x);
      t = t_event;
      if (t >= t_end) {
        emit_until(t_end, x, true);
        break;
      }
      stepper.initialize(x, t, std::max(stepper.current_time_step(), 1e-9));
      n0 = sys.guards(x, t, g0);
      continue;
    }
    if (tb >= t_end) {
      stepper.calc_state(t_end, x);
      emit_until(t_end, x, true);
      obs.point(t_end, x);
      t = t_end;
      break;
    }
    emit_until(tb, xb, false);
    obs.point(tb, xb);
    t = tb;
    std::copy(g.begin(), g.end(), g0.begin());
    n0 = n;
  }
  stats.rhs_evaluations = rhs_calls;
  return stats;
}

}  // namespace wavebuoy
