// Shared by simulate() and run_bench() (private header): the observer of a run over its averaging
// window and the docs/model.md §6 summary computed from it. A System provides mode(), merge_loss(),
// probe(t, x) -> {tension, omega, load} and sample(t, x); its state layout names the indices
// e_abs, q_cw2, q_w2, q_w, q_tension, q_load (Idx).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>

#include <fmt/format.h>

#include "wavebuoy/model/buoy_system.hpp"
#include "wavebuoy/model/integrate.hpp"
#include "wavebuoy/run/simulate.hpp"

namespace wavebuoy::detail {

// Running maximum over the solution points, refined by a parabola through three consecutive
// points of one mode when the middle one is a local maximum (the solution is smooth there). Its
// data are public for the SIMD batch (batch.cpp), which runs the same rule on several lanes.
struct PeakTracker {
  void add(double t, double value, Mode mode) {
    if (n_ > 0 && (t == t2_ || mode != m2_)) n_ = 0;  // an event: the solution may jump
    t0_ = t1_;
    v0_ = v1_;
    t1_ = t2_;
    v1_ = v2_;
    t2_ = t;
    v2_ = value;
    m2_ = mode;
    if (n_ < 3) ++n_;
    if (value > peak_) peak_ = value;
    if (n_ == 3 && v1_ >= v0_ && v1_ >= v2_) peak_ = refined(t0_, t1_, t2_, v0_, v1_, v2_, peak_);
  }
  void reset_history() { n_ = 0; }
  [[nodiscard]] double peak() const { return peak_; }

  // The peak after the refinement through (t0, v0), (t1, v1), (t2, v2), v1 the largest.
  static double refined(double t0, double t1, double t2, double v0, double v1, double v2,
                        double peak) {
    const double h1 = t1 - t0, h2 = t2 - t1;
    if (!(h1 > 0.0 && h2 > 0.0)) return peak;
    const double d1 = (v1 - v0) / h1, d2 = (v2 - v1) / h2;
    const double a = (d2 - d1) / (h1 + h2);
    if (!(a < 0.0)) return peak;
    const double b = d1 - a * (t0 + t1);
    const double tv = -b / (2.0 * a);
    if (tv > t0 && tv < t2) return std::max(peak, v0 + (tv - t0) * (d1 + a * (tv - t1)));
    return peak;
  }

  double t0_ = 0.0, t1_ = 0.0, t2_ = 0.0, v0_ = 0.0, v1_ = 0.0, v2_ = 0.0;
  Mode m2_ = Mode::stuck;
  int n_ = 0;
  double peak_ = -std::numeric_limits<double>::infinity();
};

// What WindowObserver::point updates (public for the SIMD batch, which keeps it for several lanes
// and hands it back and forth around a lane's scalar step).
struct PointTracking {
  PeakTracker tension, rpm;
  double peak_speed = 0.0;
  bool has_last = false;
  double last_t = 0.0;
  Mode interval_mode = Mode::stuck;
  std::array<double, 4> mode_time{};
};

// An observer's extra work at each point of the averaging window (none).
struct NoPointHook {
  template <class State>
  void operator()(double, const State&) {}
};

// Peaks over the averaging window, the time per mode, the state at the window's ends, the time
// series. `speed_index` names the state component whose peak |value| is tracked (or npos); `hook`
// is called at every point in the window (docs/model.md §17: the control outputs' peaks).
template <class System, class State, class Hook = NoPointHook>
class WindowObserver {
 public:
  static constexpr std::size_t npos = static_cast<std::size_t>(-1);
  WindowObserver(const System& sys, double ws, double we, TimeSeries* series,
                 std::size_t speed_index = npos, Hook hook = {})
      : sys_(sys), ws_(ws), we_(we), series_(series), speed_index_(speed_index), hook_(hook) {}

  void point(double t, const State& x) {
    // The interval since the last point was spent in the mode set after it.
    if (tr_.has_last) {
      const double a = std::max(tr_.last_t, ws_), b = std::min(t, we_);
      if (b > a) tr_.mode_time[static_cast<std::size_t>(tr_.interval_mode)] += b - a;
    }
    tr_.has_last = true;
    tr_.last_t = t;
    tr_.interval_mode = sys_.mode();
    if (t < ws_ || t > we_) {
      tr_.tension.reset_history();
      tr_.rpm.reset_history();
      return;
    }
    hook_(t, x);
    const auto p = sys_.probe(t, x);
    tr_.tension.add(t, p.tension, tension_mode());
    tr_.rpm.add(t, to_rpm(p.omega), tr_.interval_mode);
    if (speed_index_ != npos) tr_.peak_speed = std::max(tr_.peak_speed, std::abs(x[speed_index_]));
  }
  void sample(double t, const State& x) {
    if (series_ != nullptr) series_->push(sys_.sample(t, x));
  }
  void mark(std::size_t i, double t, const State& x) {
    (i == 0 ? start_ : end_) = x;
    (i == 0 ? omega_start_ : omega_end_) = sys_.probe(t, x).omega;
    (i == 0 ? loss_start_ : loss_end_) = sys_.merge_loss();
  }

  [[nodiscard]] double mode_time(Mode m) const {
    return tr_.mode_time[static_cast<std::size_t>(m)];
  }
  [[nodiscard]] double merge_loss() const { return loss_end_ - loss_start_; }
  [[nodiscard]] double omega_start() const { return omega_start_; }
  [[nodiscard]] double omega_end() const { return omega_end_; }
  [[nodiscard]] const State& start() const { return start_; }
  [[nodiscard]] const State& end() const { return end_; }
  [[nodiscard]] double peak_tension() const { return tr_.tension.peak(); }
  [[nodiscard]] double peak_rpm() const { return tr_.rpm.peak(); }
  [[nodiscard]] double peak_speed() const { return tr_.peak_speed; }
  [[nodiscard]] double window_start() const { return ws_; }
  [[nodiscard]] double window_end() const { return we_; }
  // The state point() updates.
  [[nodiscard]] PointTracking& tracking() { return tr_; }
  [[nodiscard]] const Hook& hook() const { return hook_; }

 private:
  // The curve the tension's points lie on, for its peak's refinement: the mode, but a chattering
  // fixed-step relay reports the sliding solution's tension (docs/model.md §5.1), so its entry
  // and exit are jumps like the adaptive scheme's sliding events.
  [[nodiscard]] Mode tension_mode() const {
    if constexpr (requires { sys_.chattering(); }) {
      if (sys_.chattering()) return Mode::sliding;
    }
    return tr_.interval_mode;
  }

  const System& sys_;
  double ws_, we_;
  TimeSeries* series_;
  std::size_t speed_index_;
  [[no_unique_address]] Hook hook_;
  PointTracking tr_;
  State start_{}, end_{};
  double loss_start_ = 0.0, loss_end_ = 0.0;
  double omega_start_ = 0.0, omega_end_ = 0.0;
};

// docs/model.md §6 over the window [ws, we]: means, peaks, fractions and the energy balance.
template <class Idx, class System, class State, class Hook>
void fill_window_summary(Summary& s, const WindowObserver<System, State, Hook>& obs,
                         const Drivetrain& d, const Config& config, double ws, double we,
                         const IntegrationStats& stats) {
  const State& a = obs.start();
  const State& b = obs.end();
  auto delta = [&](std::size_t i) { return b[i] - a[i]; };
  const double span = we - ws;
  s.scheme = config.sim.scheme == Scheme::rk4 ? "rk4" : "adaptive";
  s.window_start_s = ws;
  s.window_end_s = we;
  const double cw2 = delta(Idx::q_cw2);
  if (d.circuit) {  // docs/model.md §15: C_gen cw2 is the shaft input, R_L / R of it electrical
    s.generator = GeneratorModel::circuit;
    s.electrical_energy_j = d.back_torque * cw2 * d.load_share;
    s.generator_efficiency = d.load_share;
  } else {
    s.electrical_energy_j = cw2 * rpm_per_rad_s * rpm_per_rad_s / d.power_constant;
    s.generator_efficiency = rpm_per_rad_s * rpm_per_rad_s / (d.power_constant * d.back_torque);
  }
  s.mean_electrical_power_w = s.electrical_energy_j / span;
  s.mean_generator_input_w = d.back_torque * cw2 / span;
  s.absorbed_energy_j = delta(Idx::e_abs);
  s.mean_absorbed_power_w = s.absorbed_energy_j / span;
  s.peak_tension_n = obs.peak_tension();
  s.mean_tension_n = delta(Idx::q_tension) / span;
  s.mean_rpm = to_rpm(delta(Idx::q_w) / span);
  s.peak_rpm = obs.peak_rpm();
  s.coupled_fraction = (obs.mode_time(Mode::coupled) + obs.mode_time(Mode::sliding)) / span;
  s.stuck_fraction = obs.mode_time(Mode::stuck) / span;
  s.sliding_fraction = obs.mode_time(Mode::sliding) / span;
  s.loaded_fraction = delta(Idx::q_load) / span;

  EnergyBalance& e = s.energy;
  e.absorbed_j = s.absorbed_energy_j;
  e.flywheel_delta_j =
      0.5 * d.inertia * (obs.omega_end() * obs.omega_end() - obs.omega_start() * obs.omega_start());
  e.generator_j = d.back_torque * cw2;
  e.friction_j = d.friction * delta(Idx::q_w2);
  e.start_torque_j = d.start_torque * delta(Idx::q_w);
  e.merge_loss_j = obs.merge_loss();
  double out =
      e.flywheel_delta_j + e.generator_j + e.friction_j + e.start_torque_j + e.merge_loss_j;
  if (d.circuit) {  // the generator's share as electrical output + copper loss (§15)
    e.electrical_j = s.electrical_energy_j;
    e.copper_loss_j = d.back_torque * cw2 * (1.0 - d.load_share);
    out = e.flywheel_delta_j + e.electrical_j + e.copper_loss_j + e.friction_j + e.start_torque_j +
          e.merge_loss_j;
  } else {
    e.electrical_j = s.electrical_energy_j;
    e.copper_loss_j = 0.0;
  }
  const double scale = std::max(std::abs(e.absorbed_j), std::abs(out));
  e.residual = scale > 0.0 ? (e.absorbed_j - out) / scale : 0.0;
  s.steps = stats.steps;
  s.rhs_evaluations = stats.rhs_evaluations;
}

// docs/model.md §5: runs `sys` from x over [0, duration] with the configured scheme, observed over
// the averaging window [ws, we] (the time series in result.series if `record`), and fills the
// window summary of result. Returns the observer for what a caller adds to the summary.
template <class Idx, class System, class State, class Hook = NoPointHook>
WindowObserver<System, State, Hook> run_observed(
    System& sys, State& x, const Config& config, double duration, double ws, double we,
    double default_max_step, bool record, Result& result,
    std::size_t speed_index = WindowObserver<System, State>::npos, Hook hook = {}) {
  const std::array<double, 2> marks{ws, we};
  IntegrationOptions opt;
  opt.t0 = 0.0;
  opt.t1 = duration;
  opt.dt = std::min(config.sim.dt, duration);
  opt.rtol = config.sim.rtol;
  opt.atol = config.sim.atol;
  opt.max_step = config.sim.max_step > 0.0 ? config.sim.max_step : default_max_step;
  opt.marks = marks;
  TimeSeries* series = nullptr;
  if (record) {
    opt.output_dt = config.sim.output_dt > 0.0 ? config.sim.output_dt : config.sim.dt;
    const double samples = std::floor(duration / opt.output_dt) + 2.0;
    const double bytes = samples * static_cast<double>(result.series.sample_bytes());
    // (A sink keeps what it keeps: its own budget.)
    if (result.series.sink == nullptr && !(bytes <= TimeSeries::memory_budget_bytes)) {
      const char* key = config.sim.output_dt > 0.0 ? "sim.output_dt" : "sim.dt";
      throw ConfigError(SourceLocation{key}, key,
                        fmt::format("{} = {:g} s over {:g} s gives {:.4g} samples: the time "
                                    "series would need {:.4g} GiB, above its budget of {:g} GiB",
                                    key, opt.output_dt, duration, samples, bytes / (1 << 30),
                                    TimeSeries::memory_budget_bytes / (1 << 30)));
    }
    result.series.reserve(static_cast<std::size_t>(samples));
    series = &result.series;
  }
  WindowObserver<System, State, Hook> obs(sys, ws, we, series, speed_index, std::move(hook));
  IntegrationStats stats;
  try {
    stats = config.sim.scheme == Scheme::rk4 ? integrate_fixed_rk4(sys, x, opt, obs)
                                             : integrate_adaptive_events(sys, x, opt, obs);
  } catch (const boost::numeric::odeint::step_adjustment_error& e) {
    // Odeint's controller found no step size that meets the tolerance.
    throw NumericalError(duration, fmt::format("the adaptive scheme gives up: {}", e.what()));
  }
  fill_window_summary<Idx>(result.summary, obs, sys.params().drive, config, ws, we, stats);
  result.summary.events = sys.event_counts();
  return obs;
}

// The lines every run's text report shares (summary.cpp): the power, energy, tension and speed
// figures, and the events with the step counts.
void append_run_figures(fmt::memory_buffer& out, const Summary& s);
void append_run_events(fmt::memory_buffer& out, const Summary& s);
// docs/model.md §16: the compliant chain's line (its constants and energies).
void append_chain_line(fmt::memory_buffer& out, const Summary& s);

}  // namespace wavebuoy::detail
