// docs/model.md §17.2–§17.3: the control policies of the linear PTO, as Policies of Controlled
// (controlled.hpp) over a Cummins system of the model with pto = linear (BasicBuoySystem<NX>,
// whose actuator is set_pto_command).
//   ReversalPolicy: latching (hold the buoy for T_L at each reversal of z') and declutching (no
//     PTO force for T_D after each reversal), switching as events.
//   TickedPolicy<Law>: a discrete-time controller (the MPC, a user's) whose force is computed
//     every control.dt and held in between (zero-order hold).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "wavebuoy/model/buoy_system.hpp"

namespace wavebuoy::control {

// docs/model.md §17.2. Free: the PTO's law (-c z' - k (z - z_eq) on the buoy) until z' changes
// sign; then latch: z' = 0 and held until t + T_L; or declutch: no PTO force until t + T_D (a
// reversal while off does not restart it). At release the next reversal is armed in the
// direction the buoy then moves (the sign of its acceleration when at rest); a buoy at rest with
// no net force (calm water) is armed once |z'| exceeds arm_speed.
class ReversalPolicy {
 public:
  enum class Kind : std::uint8_t { latch, declutch };
  static constexpr int max_guards = 2;
  static constexpr double arm_speed = 1e-9;  // [m/s]

  ReversalPolicy(Kind kind, double duration) : kind_(kind), duration_(duration) {}

  template <class System, class State>
  void start(System& sys, double t, State& x) {
    sys.set_pto_command(PtoCommand::law);
    phase_ = Phase::free;
    dir_ = direction(sys, t, x);
    last_t_ = t;
    last_v_ = x[sx::v];
  }

  template <class System, class State>
  void guards(const System&, const State& x, double t, double* g) const {
    if (phase_ != Phase::free) {
      g[0] = release_t_ - t;
      g[1] = 1.0;
    } else if (dir_ != 0.0) {
      g[0] = dir_ * x[sx::v];
      g[1] = 1.0;
    } else {  // unarmed: wait for motion either way
      g[0] = arm_speed - x[sx::v];
      g[1] = arm_speed + x[sx::v];
    }
  }

  template <class System, class State>
  void handle(int, System& sys, double t, State& x) {
    if (phase_ != Phase::free) {
      release(sys, t, x);
    } else if (dir_ != 0.0) {
      reverse(sys, t, x);
    } else {
      dir_ = x[sx::v] > 0.0 ? 1.0 : -1.0;
    }
  }

  // The fixed-step scheme: the same rules at the step's end, the reversal's time interpolated
  // linearly in z' over the step and the release at the step end nearest its time (so that the
  // step's delay does not accumulate from one latch to the next: first order in dt).
  template <class System, class State>
  void after_fixed_step(System& sys, double t, State& x) {
    const double v = x[sx::v];
    const double h = t - last_t_;
    if (phase_ != Phase::free) {
      if (t >= release_t_ - 0.5 * h - 1e-9 * step_slack(t)) release(sys, t, x);
    } else if (dir_ != 0.0) {
      if (dir_ * v < 0.0) {
        const double tc = last_v_ != v ? t - h * v / (v - last_v_) : t;
        reverse(sys, std::clamp(tc, last_t_, t), x);
      }
    } else if (std::abs(v) > arm_speed) {
      dir_ = v > 0.0 ? 1.0 : -1.0;
    }
    last_t_ = t;
    last_v_ = x[sx::v];
  }

  [[nodiscard]] std::uint64_t reversals() const { return reversals_; }
  // The times of the first max_recorded switchings (reversal, then release), for the tests of
  // their convergence.
  static constexpr std::size_t max_recorded = 4096;
  [[nodiscard]] const std::vector<double>& switch_times() const { return switch_times_; }
  [[nodiscard]] Kind kind() const { return kind_; }

 private:
  enum class Phase : std::uint8_t { free, held, off };

  static double step_slack(double t) { return 1.0 + std::abs(t); }

  // The direction the buoy moves from x: z''s sign, or the sign of its acceleration at rest.
  template <class System, class State>
  static double direction(const System& sys, double t, const State& x) {
    const double v = x[sx::v];
    if (v != 0.0) return v > 0.0 ? 1.0 : -1.0;
    const double f = sys.hold_force(t, x) - sys.pto_force(x[sx::z], 0.0);
    return f > 0.0 ? 1.0 : f < 0.0 ? -1.0 : 0.0;
  }

  void record(double t) {
    if (switch_times_.size() < max_recorded) switch_times_.push_back(t);
  }

  template <class System, class State>
  void reverse(System& sys, double t, State& x) {
    ++reversals_;
    record(t);
    if (!(duration_ > 0.0)) {  // T = 0: the passive law throughout
      dir_ = -dir_;
      return;
    }
    release_t_ = t + duration_;
    if (kind_ == Kind::latch) {
      x[sx::v] = 0.0;
      sys.set_pto_command(PtoCommand::hold);
      phase_ = Phase::held;
    } else {
      sys.set_pto_command(PtoCommand::off);
      phase_ = Phase::off;
    }
  }

  template <class System, class State>
  void release(System& sys, double t, State& x) {
    record(t);
    sys.set_pto_command(PtoCommand::law);
    phase_ = Phase::free;
    dir_ = direction(sys, t, x);
  }

  Kind kind_;
  double duration_;
  Phase phase_ = Phase::free;
  double dir_ = 0.0;
  double release_t_ = 0.0;
  double last_t_ = 0.0, last_v_ = 0.0;  // the fixed-step scheme's last step end
  std::uint64_t reversals_ = 0;
  std::vector<double> switch_times_;
};

// docs/model.md §17.3: a discrete-time controller. Law provides
//   double force(const System& sys, double t, const State& x, std::uint64_t tick);
// called at t = k dt (k = 0, 1, ...); its force is held until the next tick. The adaptive scheme
// stops at each tick (a time guard); the fixed-step scheme ticks at the step that lands on it
// (control.dt a multiple of sim.dt).
template <class Law>
class TickedPolicy {
 public:
  static constexpr int max_guards = 1;

  // `t_end`: the run's end, where no tick is due (the adaptive scheme stops there first).
  TickedPolicy(Law law, double dt, double t_end = std::numeric_limits<double>::infinity())
      : law_(std::move(law)), dt_(dt), t_end_(t_end) {}

  template <class System, class State>
  void start(System& sys, double t, State& x) {
    ticks_ = 0;
    tick(sys, t, x);
  }
  template <class System, class State>
  void guards(const System&, const State&, double t, double* g) const {
    g[0] = next_t_ - t;
  }
  template <class System, class State>
  void handle(int, System& sys, double t, State& x) {
    tick(sys, t, x);
  }
  template <class System, class State>
  void after_fixed_step(System& sys, double t, State& x) {
    if (t >= next_t_ - 1e-9 * dt_ && t < t_end_ - 1e-9 * dt_) tick(sys, t, x);
  }

  [[nodiscard]] std::uint64_t ticks() const { return ticks_; }
  [[nodiscard]] const Law& law() const { return law_; }
  [[nodiscard]] Law& law() { return law_; }
  [[nodiscard]] double dt() const { return dt_; }

 private:
  template <class System, class State>
  void tick(System& sys, double t, const State& x) {
    const double f = law_.force(static_cast<const System&>(sys), t, x, ticks_);
    sys.set_pto_command(PtoCommand::force, f);
    ++ticks_;
    next_t_ = static_cast<double>(ticks_) * dt_;
  }

  Law law_;
  double dt_;
  double t_end_;
  double next_t_ = 0.0;
  std::uint64_t ticks_ = 0;
};

}  // namespace wavebuoy::control
