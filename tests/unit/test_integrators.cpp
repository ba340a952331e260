// Unit tests of the generic hybrid-system integrators (integrate.hpp, docs/model.md §5) on small
// systems with known solutions: root location, fixed-step RK4 order and bookkeeping, adaptive
// Dormand-Prince with events (bouncing ball, shaft spin-down with a stop event), tolerance
// convergence and the failure modes (check() throwing, a guard that never settles).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/model/integrate.hpp"

namespace wavebuoy {
namespace {

using State2 = std::array<double, 2>;
using State1 = std::array<double, 1>;

// Records everything the integrators report.
template <class State>
struct Recorder {
  std::vector<std::pair<double, State>> points, samples, marks;
  std::vector<std::size_t> mark_index;
  void point(double t, const State& x) { points.emplace_back(t, x); }
  void sample(double t, const State& x) { samples.emplace_back(t, x); }
  void mark(std::size_t i, double t, const State& x) {
    mark_index.push_back(i);
    marks.emplace_back(t, x);
  }
  // Indices i with points[i - 1].t == points[i].t (the two sides of an event).
  [[nodiscard]] std::vector<std::size_t> event_pairs() const {
    std::vector<std::size_t> r;
    for (std::size_t i = 1; i < points.size(); ++i) {
      if (points[i].first == points[i - 1].first) r.push_back(i);
    }
    return r;
  }
};

// ---------------------------------------------------------------------------------------------
// detail::locate_crossing

TEST(IntegratorRoot, LocateCrossingSmoothFunctions) {
  struct Case {
    double (*g)(double);
    double a, b, root;
  };
  const std::vector<Case> cases{
      {[](double t) { return std::cos(t); }, 0.0, 2.0, std::numbers::pi / 2.0},
      {[](double t) { return 2.0 - t * t * t; }, 0.0, 3.0, std::cbrt(2.0)},
      {[](double t) { return std::exp(-t) - 0.5; }, 0.0, 5.0, std::numbers::ln2},
      {[](double t) { return 1.0 - std::pow(t, 10); }, 0.0, 2.0, 1.0},  // flat, then steep
      {[](double t) { return std::tanh(50.0 * (0.3 - t)); }, 0.0, 1.0, 0.3},
      {[](double t) { return 1e-8 * (7.25 - t); }, 7.0, 7.5, 7.25},  // tiny guard values
      {[](double t) { return 100.0 + 3.0 - t; }, 100.0, 104.0, 103.0},
  };
  for (const double tol : {1e-6, 1e-10, 1e-13}) {
    for (const Case& c : cases) {
      int calls = 0;
      auto g = [&](double t) {
        ++calls;
        return c.g(t);
      };
      const double tol_here = tol * std::max(1.0, std::abs(c.root));
      const double t = detail::locate_crossing(g, c.a, c.g(c.a), c.b, c.g(c.b), tol_here);
      EXPECT_LT(c.g(t), 0.0) << "root " << c.root << " tol " << tol;
      EXPECT_GE(t, c.root - 4e-16 * std::abs(c.root)) << "root " << c.root << " tol " << tol;
      EXPECT_LE(t - c.root, tol_here) << "root " << c.root << " tol " << tol;
      EXPECT_LE(calls, 200);
    }
  }
}

TEST(IntegratorRoot, LocateCrossingWithZeroAtTheLeftEnd) {
  // The integrator passes g(a) = max(g0, 0): a guard that is exactly 0 at the start of the step.
  auto g = [](double t) { return 0.4 - t; };
  const double t = detail::locate_crossing(g, 0.4, 0.0, 1.0, g(1.0), 1e-12);
  EXPECT_LT(g(t), 0.0);
  EXPECT_LE(t - 0.4, 1e-12);
  // And a guard that starts at 0, rises and comes back down (a ball thrown up from the floor).
  auto ball = [](double tt) { return tt * (1.0 - tt); };
  const double tb = detail::locate_crossing(ball, 0.0, 0.0, 1.5, ball(1.5), 1e-12);
  EXPECT_LT(ball(tb), 0.0);
  EXPECT_NEAR(tb, 1.0, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Small systems.

// x'' = -w^2 x, no guards.
struct Oscillator {
  using State = State2;
  using Guards = std::array<double, 1>;
  double w = 2.0;
  int after_steps = 0;
  void operator()(const State& x, State& d, double /*t*/) const {
    d[0] = x[1];
    d[1] = -w * w * x[0];
  }
  int guards(const State& /*x*/, double /*t*/, Guards& /*g*/) const { return 0; }
  void handle(int /*i*/, double /*t*/, State& /*x*/) {}
  void after_fixed_step(double /*t*/, State& /*x*/) { ++after_steps; }
  void check(double /*t*/, const State& /*x*/) const {}
  // Exact solution from x(0) = 1, x'(0) = 0.
  [[nodiscard]] State exact(double t) const { return {std::cos(w * t), -w * std::sin(w * t)}; }
};

// z'' = -g - c z' (c = 0: free fall), guard z >= 0, bounce z' -> -e z' at the floor.
struct BouncingBall {
  using State = State2;
  using Guards = std::array<double, 1>;
  double g = 9.81, e = 0.8, c = 0.0;
  int bounces = 0;
  void operator()(const State& x, State& d, double /*t*/) const {
    d[0] = x[1];
    d[1] = -g - c * x[1];
  }
  int guards(const State& x, double /*t*/, Guards& gg) const {
    gg[0] = x[0];
    return 1;
  }
  void handle(int i, double /*t*/, State& x) {
    EXPECT_EQ(i, 0);
    EXPECT_LE(x[0], 0.0);  // just past the root
    x[0] = 0.0;
    x[1] = -e * x[1];
    ++bounces;
  }
  void after_fixed_step(double /*t*/, State& x) {
    if (x[0] < 0.0 && x[1] < 0.0) handle(0, 0.0, x);
  }
  void check(double /*t*/, const State& /*x*/) const {}
};

// Analytic bouncing ball without drag, dropped from rest at height h.
struct BallSolution {
  double g = 9.81, e = 0.8, h = 1.0;
  std::vector<double> t;   // impact times t_1, t_2, ...
  std::vector<double> up;  // speed just after impact n: e^n v_1
  BallSolution(double g_, double e_, double h_, double t_end) : g(g_), e(e_), h(h_) {
    const double v1 = std::sqrt(2.0 * g * h);
    double tn = std::sqrt(2.0 * h / g);
    double speed = v1;
    while (tn <= t_end) {
      t.push_back(tn);
      speed *= e;
      up.push_back(speed);
      tn += 2.0 * speed / g;  // t_{n+1} = t_n + 2 e^n v_1 / g
    }
  }
  [[nodiscard]] State2 at(double tt) const {
    if (t.empty() || tt < t[0]) return {h - 0.5 * g * tt * tt, -g * tt};
    std::size_t n = 0;
    while (n + 1 < t.size() && t[n + 1] <= tt) ++n;
    const double s = tt - t[n];
    return {up[n] * s - 0.5 * g * s * s, up[n] - g * s};
  }
};

// Free shaft: I w' = -(b w + T_s) until w = 0, then at rest (guard: w >= 0 while turning).
struct ShaftSpinDown {
  using State = State1;
  using Guards = std::array<double, 2>;
  double I = 0.1, b = 0.5 + 6.36, Ts = 5.0;
  bool stopped = false;
  int stops = 0;
  void operator()(const State& x, State& d, double /*t*/) const {
    d[0] = stopped ? 0.0 : -(b * x[0] + Ts) / I;
  }
  int guards(const State& x, double /*t*/, Guards& g) const {
    g[0] = stopped ? 1.0 : x[0];
    g[1] = 1.0;  // an inactive second guard
    return 2;
  }
  void handle(int i, double /*t*/, State& x) {
    EXPECT_EQ(i, 0);
    x[0] = 0.0;
    stopped = true;
    ++stops;
  }
  void after_fixed_step(double /*t*/, State& x) {
    if (!stopped && x[0] <= 0.0) handle(0, 0.0, x);
  }
  void check(double /*t*/, const State& /*x*/) const {}
  [[nodiscard]] double stop_time(double w0) const { return I / b * std::log(1.0 + b * w0 / Ts); }
  [[nodiscard]] double exact(double w0, double t) const {
    if (t >= stop_time(w0)) return 0.0;
    return (w0 + Ts / b) * std::exp(-b / I * t) - Ts / b;
  }
};

// ---------------------------------------------------------------------------------------------
// integrate_fixed_rk4

double rk4_error(double dt, double t1) {
  Oscillator sys;
  State2 x{1.0, 0.0};
  IntegrationOptions opt;
  opt.t0 = 0.0;
  opt.t1 = t1;
  opt.dt = dt;
  Recorder<State2> obs;
  integrate_fixed_rk4(sys, x, opt, obs);
  const State2 ex = sys.exact(t1);
  return std::hypot(x[0] - ex[0], (x[1] - ex[1]) / sys.w);
}

TEST(IntegratorRk4, FourthOrderConvergence) {
  const double e1 = rk4_error(0.04, 8.0);
  const double e2 = rk4_error(0.02, 8.0);
  const double e3 = rk4_error(0.01, 8.0);
  EXPECT_LT(e1, 1e-3);
  EXPECT_NEAR(e1 / e2, 16.0, 1.0);
  EXPECT_NEAR(e2 / e3, 16.0, 0.5);
  // Amplitude error of RK4 on the oscillator per step: |R(i w dt)| = 1 - (w dt)^6 / 144 + ...
  // and phase error (w dt)^5 / 120 per step: the error at t is about t w (w dt)^4 / 120.
  const double predicted = 8.0 * 2.0 * std::pow(2.0 * 0.01, 4) / 120.0;
  EXPECT_NEAR(e3 / predicted, 1.0, 0.05);
}

// A nonlinear system of 16 components (x_i' = sin(x_{i+1} t) - x_i^2 / (1 + i)), stepped with the
// local RK4 stages (local_rk4_stages) or with Odeint's runge_kutta4_classic.
template <bool Local>
struct Nonlinear16 {
  using State = std::array<double, 16>;
  using Guards = std::array<double, 1>;
  static constexpr bool local_rk4_stages = Local;
  void operator()(const State& x, State& d, double t) const {
    for (std::size_t i = 0; i < x.size(); ++i) {
      d[i] = std::sin(x[(i + 1) % x.size()] * t) - x[i] * x[i] / (1.0 + static_cast<double>(i));
    }
  }
  int guards(const State& /*x*/, double /*t*/, Guards& /*g*/) const { return 0; }
  void handle(int /*i*/, double /*t*/, State& /*x*/) {}
  void after_fixed_step(double /*t*/, State& /*x*/) {}
  void check(double /*t*/, const State& /*x*/) const {}
};

// docs/model.md §5: the local RK4 stages (the Cummins systems' fixed-step loop) give the bits of
// Odeint's runge_kutta4_classic, on every point, with a last step shorter than dt.
TEST(IntegratorRk4, LocalStagesGiveOdeintsBits) {
  using State = Nonlinear16<true>::State;
  State x0{};
  for (std::size_t i = 0; i < x0.size(); ++i) x0[i] = 0.1 + 0.37 * static_cast<double>(i);
  IntegrationOptions opt;
  opt.t1 = 3.01;
  opt.dt = 0.02;
  Nonlinear16<true> local;
  Nonlinear16<false> odeint;
  State xl = x0, xo = x0;
  Recorder<State> rl, ro;
  integrate_fixed_rk4(local, xl, opt, rl);
  integrate_fixed_rk4(odeint, xo, opt, ro);
  ASSERT_EQ(rl.points.size(), ro.points.size());
  ASSERT_GT(rl.points.size(), 150U);
  for (std::size_t k = 0; k < rl.points.size(); ++k) {
    EXPECT_EQ(rl.points[k].first, ro.points[k].first) << k;
    for (std::size_t i = 0; i < x0.size(); ++i) {
      EXPECT_EQ(rl.points[k].second[i], ro.points[k].second[i]) << k << " " << i;
    }
  }
  EXPECT_NE(xl, x0);
}

TEST(IntegratorRk4, StepCountSamplesAndMarks) {
  Oscillator sys;
  State2 x{1.0, 0.0};
  const std::array<double, 5> marks{0.0, 0.333, 1.0, 2.0049, 3.0};
  IntegrationOptions opt;
  opt.t0 = 0.0;
  opt.t1 = 3.0;
  opt.dt = 0.01;
  opt.output_dt = 0.1;
  opt.marks = marks;
  Recorder<State2> obs;
  const IntegrationStats stats = integrate_fixed_rk4(sys, x, opt, obs);
  EXPECT_EQ(stats.steps, 300u);
  EXPECT_EQ(stats.rhs_evaluations, 1200u);
  EXPECT_EQ(stats.events, 0u);
  EXPECT_EQ(sys.after_steps, 300);
  // Every step point, starting with t0 and ending exactly at t1.
  ASSERT_EQ(obs.points.size(), 301u);
  EXPECT_EQ(obs.points.front().first, 0.0);
  EXPECT_EQ(obs.points.back().first, 3.0);
  for (std::size_t i = 0; i < obs.points.size(); ++i) {
    EXPECT_NEAR(obs.points[i].first, 0.01 * static_cast<double>(i), 1e-13);
  }
  // Samples every output_dt = 10 steps, with the state of that step.
  ASSERT_EQ(obs.samples.size(), 31u);
  for (std::size_t k = 0; k < obs.samples.size(); ++k) {
    EXPECT_NEAR(obs.samples[k].first, 0.1 * static_cast<double>(k), 1e-13);
    EXPECT_EQ(obs.samples[k].second, obs.points[10 * k].second);
    const State2 ex = sys.exact(obs.samples[k].first);
    EXPECT_NEAR(obs.samples[k].second[0], ex[0], 1e-8);
  }
  // Marks at the first step point at or after each mark time, in order.
  ASSERT_EQ(obs.marks.size(), marks.size());
  const std::array<double, 5> at{0.0, 0.34, 1.0, 2.01, 3.0};
  for (std::size_t i = 0; i < marks.size(); ++i) {
    EXPECT_EQ(obs.mark_index[i], i);
    EXPECT_NEAR(obs.marks[i].first, at[i], 1e-12) << i;
    const auto step = static_cast<std::size_t>(std::llround(at[i] / 0.01));
    EXPECT_EQ(obs.marks[i].second, obs.points[step].second) << i;
  }
  EXPECT_EQ(x, obs.points.back().second);
}

TEST(IntegratorRk4, EndsExactlyAtT1WhenDtDoesNotDivide) {
  Oscillator sys;
  State2 x{1.0, 0.0};
  IntegrationOptions opt;
  opt.t0 = 0.5;
  opt.t1 = 1.234;
  opt.dt = 0.01;
  Recorder<State2> obs;
  const IntegrationStats stats = integrate_fixed_rk4(sys, x, opt, obs);
  EXPECT_EQ(stats.steps, 73u);  // llround(73.4)
  EXPECT_EQ(obs.points.front().first, 0.5);
  EXPECT_EQ(obs.points.back().first, 1.234);
  const State2 ex0 = sys.exact(0.5), ex1 = sys.exact(1.234);
  // The oscillator is autonomous: compare with the exact flow over 0.734 s from (1, 0).
  const State2 ex = sys.exact(0.734);
  EXPECT_NEAR(x[0], ex[0], 1e-8);
  EXPECT_NEAR(x[1], ex[1], 1e-8);
  EXPECT_GT(std::abs(ex1[0] - ex0[0]), 0.1);  // the run did move
}

TEST(IntegratorRk4, ShaftStopsAtTheFirstStepPastTheRoot) {
  ShaftSpinDown sys;
  const double w0 = 30.0;
  State1 x{w0};
  IntegrationOptions opt;
  opt.t0 = 0.0;
  opt.t1 = 0.1;
  opt.dt = 1e-3;
  Recorder<State1> obs;
  integrate_fixed_rk4(sys, x, opt, obs);
  EXPECT_EQ(sys.stops, 1);
  const double ts = sys.stop_time(w0);
  for (const auto& [t, xs] : obs.points) {
    if (t < ts - 1e-3) {
      EXPECT_GT(xs[0], 0.0) << t;
    }
    if (t >= ts + 1e-3) {
      EXPECT_EQ(xs[0], 0.0) << t;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// integrate_adaptive_events: bouncing ball.

TEST(IntegratorAdaptive, BouncingBallEventTimes) {
  const double h = 1.0, t_end = 3.0;
  BouncingBall sys;
  State2 x{h, 0.0};
  IntegrationOptions opt;
  opt.t0 = 0.0;
  opt.t1 = t_end;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  opt.max_step = 0.1;
  Recorder<State2> obs;
  const IntegrationStats stats = integrate_adaptive_events(sys, x, opt, obs);
  const BallSolution exact(sys.g, sys.e, h, t_end);
  ASSERT_EQ(exact.t.size(), 6u);
  EXPECT_EQ(stats.events, exact.t.size());
  EXPECT_EQ(static_cast<std::size_t>(sys.bounces), exact.t.size());
  const std::vector<std::size_t> pairs = obs.event_pairs();
  ASSERT_EQ(pairs.size(), exact.t.size());
  const double v1 = std::sqrt(2.0 * sys.g * h);
  for (std::size_t n = 0; n < pairs.size(); ++n) {
    const auto& before = obs.points[pairs[n] - 1];
    const auto& after = obs.points[pairs[n]];
    EXPECT_NEAR(after.first, exact.t[n], 1e-9) << "bounce " << n + 1;
    // Both sides of the event at the same t: falling before, rising with e times the speed after.
    const double impact = std::pow(sys.e, static_cast<double>(n)) * v1;
    EXPECT_NEAR(before.second[1], -impact, 1e-9 * v1) << n;
    EXPECT_NEAR(before.second[0], 0.0, 1e-9) << n;
    EXPECT_LE(before.second[0], 0.0) << n;
    EXPECT_EQ(after.second[0], 0.0) << n;
    EXPECT_NEAR(after.second[1], sys.e * impact, 1e-9 * v1) << n;
    // Energy after n bounces: e^{2n} g h (per unit mass).
    const double energy = 0.5 * after.second[1] * after.second[1] + sys.g * after.second[0];
    EXPECT_NEAR(energy / (sys.g * h), std::pow(sys.e, 2.0 * static_cast<double>(n + 1)), 1e-9) << n;
  }
  // Time runs forward through every point, and the run ends at t1.
  for (std::size_t i = 1; i < obs.points.size(); ++i) {
    EXPECT_GE(obs.points[i].first, obs.points[i - 1].first);
  }
  EXPECT_EQ(obs.points.back().first, t_end);
  const State2 end = exact.at(t_end);
  EXPECT_NEAR(x[0], end[0], 1e-9);
  EXPECT_NEAR(x[1], end[1], 1e-9);
  // Off-event points are on the analytic trajectory.
  for (const auto& [t, xs] : obs.points) {
    EXPECT_NEAR(xs[0], exact.at(t)[0], 1e-8) << t;
  }
}

TEST(IntegratorAdaptive, UniformSamplesAndMarksAreInterpolated) {
  const double h = 1.0, t_end = 3.0;
  BouncingBall sys;
  State2 x{h, 0.0};
  const BallSolution exact(sys.g, sys.e, h, t_end);
  // Marks: arbitrary times, one a hair after the first bounce, and t1.
  const std::array<double, 6> marks{0.0, 0.123, exact.t[0] + 1e-6, 1.7777, 2.5, t_end};
  IntegrationOptions opt;
  opt.t0 = 0.0;
  opt.t1 = t_end;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  opt.max_step = 0.25;  // several samples fall inside one step: they come from the dense output
  opt.output_dt = 0.01;
  opt.marks = marks;
  Recorder<State2> obs;
  integrate_adaptive_events(sys, x, opt, obs);
  // Samples at exactly k * output_dt, k = 0 .. 300.
  ASSERT_EQ(obs.samples.size(), 301u);
  for (std::size_t k = 0; k < obs.samples.size(); ++k) {
    const double tk = opt.t0 + static_cast<double>(k) * opt.output_dt;
    EXPECT_EQ(obs.samples[k].first, tk) << k;
    const State2 ex = exact.at(tk);
    EXPECT_NEAR(obs.samples[k].second[0], ex[0], 1e-9) << "t = " << tk;
    EXPECT_NEAR(obs.samples[k].second[1], ex[1], 1e-8) << "t = " << tk;
  }
  // Marks at the requested times, in order, with the interpolated state.
  ASSERT_EQ(obs.marks.size(), marks.size());
  for (std::size_t i = 0; i < marks.size(); ++i) {
    EXPECT_EQ(obs.mark_index[i], i);
    EXPECT_EQ(obs.marks[i].first, marks[i]) << i;
    const State2 ex = exact.at(marks[i]);
    EXPECT_NEAR(obs.marks[i].second[0], ex[0], 1e-9) << "mark " << i;
    EXPECT_NEAR(obs.marks[i].second[1], ex[1], 1e-8) << "mark " << i;
  }
  // The mark just after the first bounce sees the rebound.
  EXPECT_GT(obs.marks[2].second[1], 0.0);
}

// First impact time of the ball with linear drag, by Newton on the closed form.
double drag_ball_impact(double g, double c, double h) {
  // z(t) = h - g t / c + g (1 - e^{-ct}) / c^2, from rest.
  auto z = [&](double t) { return h - g * t / c - g * std::expm1(-c * t) / (c * c); };
  auto dz = [&](double t) { return -g / c + g * std::exp(-c * t) / c; };
  double t = std::sqrt(2.0 * h / g);
  for (int i = 0; i < 50; ++i) t -= z(t) / dz(t);
  return t;
}

TEST(IntegratorAdaptive, ConvergesAsTolerancesShrink) {
  // Non-polynomial dynamics (linear drag), so the error is set by the tolerances.
  const double h = 2.0, c = 0.7, g = 9.81;
  const double t_hit = drag_ball_impact(g, c, h);
  ASSERT_GT(t_hit, std::sqrt(2.0 * h / g));
  std::vector<double> time_errors, state_errors;
  for (double tol : {1e-5, 1e-8, 1e-11}) {
    BouncingBall sys;
    sys.c = c;
    State2 x{h, 0.0};
    IntegrationOptions opt;
    opt.t0 = 0.0;
    opt.t1 = t_hit + 0.05;  // just after the first bounce
    opt.rtol = tol;
    opt.atol = tol;
    opt.max_step = 1.0;
    Recorder<State2> obs;
    integrate_adaptive_events(sys, x, opt, obs);
    const auto pairs = obs.event_pairs();
    ASSERT_EQ(pairs.size(), 1u) << tol;
    time_errors.push_back(std::abs(obs.points[pairs[0]].first - t_hit));
    // The pre-impact speed: -(g/c)(1 - e^{-c t}).
    const double v_hit = -g / c * (-std::expm1(-c * t_hit));
    state_errors.push_back(std::abs(obs.points[pairs[0] - 1].second[1] - v_hit));
  }
  EXPECT_LT(time_errors[2], 1e-9);
  EXPECT_LT(state_errors[2], 1e-9);
  EXPECT_LT(time_errors[1], 1e-6);
  EXPECT_LT(time_errors[2], time_errors[1]);
  EXPECT_LT(time_errors[1], time_errors[0]);
  EXPECT_LT(state_errors[2], state_errors[1]);
  EXPECT_LT(state_errors[1], state_errors[0]);
}

TEST(IntegratorAdaptive, OscillatorWithoutEventsConverges) {
  double prev = std::numeric_limits<double>::infinity();
  for (double tol : {1e-6, 1e-9, 1e-12}) {
    Oscillator sys;
    State2 x{1.0, 0.0};
    IntegrationOptions opt;
    opt.t0 = 0.0;
    opt.t1 = 10.0;
    opt.rtol = tol;
    opt.atol = tol;
    Recorder<State2> obs;
    const IntegrationStats stats = integrate_adaptive_events(sys, x, opt, obs);
    EXPECT_EQ(stats.events, 0u);
    EXPECT_GT(stats.rhs_evaluations, stats.steps);
    const State2 ex = sys.exact(10.0);
    const double err = std::hypot(x[0] - ex[0], (x[1] - ex[1]) / sys.w);
    EXPECT_LT(err, 1e4 * tol) << tol;
    EXPECT_LT(err, prev / 10.0) << tol;
    prev = err;
  }
}

// ---------------------------------------------------------------------------------------------
// Shaft spin-down with a stop event (docs/model.md §4 free shaft).

TEST(IntegratorAdaptive, ShaftSpinDownStopEvent) {
  ShaftSpinDown sys;
  const double w0 = 30.0;
  const double ts = sys.stop_time(w0);
  State1 x{w0};
  const std::array<double, 6> marks{0.001, 0.01, 0.025, 0.05, 0.0545, 0.09};
  IntegrationOptions opt;
  opt.t0 = 0.0;
  opt.t1 = 0.1;
  opt.rtol = 1e-12;
  opt.atol = 1e-12;
  opt.max_step = 0.01;
  opt.output_dt = 0.002;
  opt.marks = marks;
  Recorder<State1> obs;
  const IntegrationStats stats = integrate_adaptive_events(sys, x, opt, obs);
  EXPECT_EQ(stats.events, 1u);
  EXPECT_EQ(sys.stops, 1);
  const auto pairs = obs.event_pairs();
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_NEAR(obs.points[pairs[0]].first, ts, 1e-9);
  EXPECT_LE(obs.points[pairs[0] - 1].second[0], 0.0);
  EXPECT_GT(obs.points[pairs[0] - 1].second[0], -1e-8);
  EXPECT_EQ(obs.points[pairs[0]].second[0], 0.0);
  for (const auto& [t, xs] : obs.points) {
    if (t != obs.points[pairs[0]].first) {
      EXPECT_NEAR(xs[0], sys.exact(w0, t), 1e-8) << t;
    }
  }
  ASSERT_EQ(obs.samples.size(), 51u);
  for (const auto& [t, xs] : obs.samples) EXPECT_NEAR(xs[0], sys.exact(w0, t), 1e-8) << t;
  ASSERT_EQ(obs.marks.size(), marks.size());
  for (std::size_t i = 0; i < marks.size(); ++i) {
    EXPECT_EQ(obs.marks[i].first, marks[i]);
    EXPECT_NEAR(obs.marks[i].second[0], sys.exact(w0, marks[i]), 1e-8) << marks[i];
  }
  EXPECT_EQ(x[0], 0.0);
}

TEST(IntegratorAdaptive, ShaftSpinDownManyInitialSpeeds) {
  for (double w0 : {0.5, 3.0, 30.0, 150.0}) {
    ShaftSpinDown sys;
    State1 x{w0};
    IntegrationOptions opt;
    opt.t0 = 0.0;
    opt.t1 = 0.3;
    opt.rtol = 1e-12;
    opt.atol = 1e-12;
    Recorder<State1> obs;
    integrate_adaptive_events(sys, x, opt, obs);
    const auto pairs = obs.event_pairs();
    ASSERT_EQ(pairs.size(), 1u) << w0;
    EXPECT_NEAR(obs.points[pairs[0]].first, sys.stop_time(w0), 1e-9) << w0;
  }
}

// ---------------------------------------------------------------------------------------------
// Failure modes.

// x' = x^2 blows up at t = 1 / x0; check() throws beyond |x| > 1e6.
struct BlowUp {
  using State = State1;
  using Guards = std::array<double, 1>;
  void operator()(const State& x, State& d, double /*t*/) const { d[0] = x[0] * x[0]; }
  int guards(const State& /*x*/, double /*t*/, Guards& /*g*/) const { return 0; }
  void handle(int /*i*/, double /*t*/, State& /*x*/) {}
  void after_fixed_step(double /*t*/, State& /*x*/) {}
  void check(double t, const State& x) const {
    if (!std::isfinite(x[0]) || std::abs(x[0]) > 1e6) throw NumericalError(t, "runaway");
  }
};

TEST(IntegratorFailure, CheckThrowsOnRunaway) {
  {
    BlowUp sys;
    State1 x{1.0};  // blows up at t = 1
    IntegrationOptions opt;
    opt.t0 = 0.0;
    opt.t1 = 2.0;
    Recorder<State1> obs;
    try {
      integrate_adaptive_events(sys, x, opt, obs);
      ADD_FAILURE() << "no NumericalError";
    } catch (const NumericalError& e) {
      EXPECT_GT(e.time(), 0.99);
      EXPECT_LE(e.time(), 1.0 + 1e-6);
    }
  }
  {
    BlowUp sys;
    State1 x{1.0};
    IntegrationOptions opt;
    opt.t0 = 0.0;
    opt.t1 = 2.0;
    opt.dt = 1e-3;
    Recorder<State1> obs;
    try {
      integrate_fixed_rk4(sys, x, opt, obs);
      ADD_FAILURE() << "no NumericalError";
    } catch (const NumericalError& e) {
      EXPECT_GT(e.time(), 0.99);
      EXPECT_LE(e.time(), 1.01);
    }
  }
}

// A guard whose handler does nothing: the switching logic cannot settle.
struct Stubborn {
  using State = State1;
  using Guards = std::array<double, 1>;
  double t_switch = 0.5;
  int handled = 0;
  void operator()(const State& /*x*/, State& d, double /*t*/) const { d[0] = 1.0; }
  int guards(const State& x, double /*t*/, Guards& g) const {
    g[0] = t_switch - x[0];  // x = t: goes negative at t_switch
    return 1;
  }
  void handle(int /*i*/, double /*t*/, State& /*x*/) { ++handled; }
  void after_fixed_step(double /*t*/, State& /*x*/) {}
  void check(double /*t*/, const State& /*x*/) const {}
};

TEST(IntegratorFailure, GuardThatNeverSettlesThrows) {
  {  // During the run.
    Stubborn sys;
    State1 x{0.0};
    IntegrationOptions opt;
    opt.t0 = 0.0;
    opt.t1 = 1.0;
    Recorder<State1> obs;
    try {
      integrate_adaptive_events(sys, x, opt, obs);
      ADD_FAILURE() << "no NumericalError";
    } catch (const NumericalError& e) {
      EXPECT_NEAR(e.time(), 0.5, 1e-9);
    }
    EXPECT_GE(sys.handled, 2);
    EXPECT_LE(sys.handled, 100);  // bounded, not an endless loop
  }
  {  // Already violated at t0: settle() before the first step.
    Stubborn sys;
    sys.t_switch = -1.0;
    State1 x{0.0};
    IntegrationOptions opt;
    opt.t0 = 0.0;
    opt.t1 = 1.0;
    Recorder<State1> obs;
    EXPECT_THROW(integrate_adaptive_events(sys, x, opt, obs), NumericalError);
    EXPECT_GE(sys.handled, 1);
    EXPECT_LE(sys.handled, 100);
  }
}

TEST(IntegratorFailure, TooManyEventsThrows) {
  BouncingBall sys;
  State2 x{1.0, 0.0};
  IntegrationOptions opt;
  opt.t0 = 0.0;
  opt.t1 = 3.0;
  opt.max_events = 3;  // the ball bounces 6 times before t = 3
  Recorder<State2> obs;
  EXPECT_THROW(integrate_adaptive_events(sys, x, opt, obs), NumericalError);
  EXPECT_LE(sys.bounces, 4);
  EXPECT_GE(sys.bounces, 3);
}

}  // namespace
}  // namespace wavebuoy
