// The prototype bench (docs/model.md §7) as a hybrid system for integrate.hpp: the drivetrain of §4
// on a platform moving z(t) = a sin(2 pi f t) with the chain fixed to the floor. The platform
// motion is prescribed, so the only dynamic state is the shaft speed (plus the integrals of §6).
//
// Drive speed of the chain at the shaft: u(t) = G |z'| (rectifier "both": two reversed one-way
// clutches) or G max(z', 0) ("single": up-stroke only). Modes (wavebuoy::Mode):
//   coupled: omega = u (prescribed), clutch torque I u' + tau(omega) >= 0, T = T0 + G (I u' + tau);
//   free:    I omega' = -tau(omega) while omega > 0, at rest once it reaches 0; T = T0.
// Switching instants (events of the adaptive scheme): engage (u reaches omega from below), release
// (clutch torque falls to 0), the platform reversing (z' = 0, the kink of u), shaft stop, load
// relay on/off. The stroke sign is held as discrete state so that u is smooth between events.
//
// With a tension record instead (BenchOptions::tension_input), the chain pulls the shaft with the
// torque (T(t) - T0)/G while T > T0: coupled I omega' = (T - T0)/G - tau(omega); free otherwise;
// a shaft at rest breaks away when (T - T0)/G exceeds T_start. T(t) is piecewise linear and every
// sample time of the record is an event of the adaptive scheme (the segment is discrete state).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "wavebuoy/model/buoy_system.hpp"
#include "wavebuoy/model/drivetrain.hpp"

namespace wavebuoy {

// A measured cable-tension record T(t) [N] that drives the shaft instead of the platform motion
// (the paper's simulation-vs-prototype comparison): the chain pulls the shaft while T > T0.
struct TensionRecord {
  std::vector<double> t, tension;
};

// Continuous state of the bench (docs/model.md §6 integrals as extra components).
namespace bx {
enum : std::size_t {
  w,          // shaft speed omega [rad/s]
  e_abs,      // int (T - T0) u / G dt (+ impulsive work of the chain at merges) [J]
  q_cw2,      // int c omega^2 dt
  q_w2,       // int omega^2 dt
  q_w,        // int omega dt
  q_tension,  // int T dt
  q_load,     // int c dt
  count
};
}  // namespace bx
using BenchState = std::array<double, bx::count>;

struct BenchParams {
  double amplitude = 0.10;  // a [m]
  double frequency = 0.3;   // f [Hz]
  double T0 = 100.0;        // spool tension [N]
  bool both = true;         // rectifier "both"
  LoadPolicy policy = LoadPolicy::threshold;
  Drivetrain drive;
  LoadRelay relay;

  // (bench_params() in run/inputs.hpp derives them from a configuration.)
};

class BenchSystem : public DiscreteState {
 public:
  using State = BenchState;
  static constexpr int max_guards = 4;
  using Guards = std::array<double, max_guards>;

  // `record` (optional, not owned) drives the shaft by the cable tension instead of the platform.
  explicit BenchSystem(const BenchParams& params, const TensionRecord* record = nullptr);

  [[nodiscard]] const BenchParams& params() const { return p_; }
  [[nodiscard]] bool shaft_stopped() const { return stopped_; }

  // At t = 0: shaft at rest, free; the first settle engages it (the platform starts at full speed:
  // a plastic merge whose impulsive work is counted as absorbed).
  [[nodiscard]] State initial_state();

  // Platform motion (docs/model.md §7).
  [[nodiscard]] double platform_z(double t) const { return p_.amplitude * std::sin(omega_p_ * t); }
  [[nodiscard]] double platform_v(double t) const { return av_ * std::cos(omega_p_ * t); }
  [[nodiscard]] double platform_a(double t) const { return -aa_ * std::sin(omega_p_ * t); }
  // Drive speed u and its rate in the current (held) stroke.
  [[nodiscard]] double drive_speed(double t) const {
    // (clamped: a time a rounding error past the reversal must not give a negative speed)
    return drive_active() ? std::max(0.0, p_.drive.G * stroke_ * platform_v(t)) : 0.0;
  }
  [[nodiscard]] double drive_rate(double t) const {
    return drive_active() ? p_.drive.G * stroke_ * platform_a(t) : 0.0;
  }
  // Cable tension of the record at t (held segment; linear, constant before the first sample).
  [[nodiscard]] double record_tension(double t) const;

  void operator()(const State& x, State& dxdt, double t) const;
  int guards(const State& x, double t, Guards& g) const;
  void handle(int guard, double t, State& x);
  void after_fixed_step(double t, State& x);
  void check(double t, const State& x) const {
    const bool ok = std::abs(x[bx::w]) <= 1e6 && std::abs(x[bx::e_abs]) <= 1e300 &&
                    std::abs(x[bx::q_tension]) <= 1e300;
    if (!ok) fail_check(t, x);
  }

  [[nodiscard]] Probe probe(double t, const State& x) const;
  [[nodiscard]] Sample sample(double t, const State& x) const;

 private:
  [[nodiscard]] bool drive_active() const { return p_.both || stroke_ > 0.0; }
  [[nodiscard]] double omega_of(const State& x) const { return stopped_ ? 0.0 : x[bx::w]; }
  // Shaft speed: u(t) while coupled to the platform (prescribed), else the state.
  [[nodiscard]] double omega_now(double t, const State& x) const {
    return mode_ == Mode::coupled && record_ == nullptr ? drive_speed(t) : omega_of(x);
  }
  [[nodiscard]] double load_c() const { return load_ ? 1.0 : 0.0; }
  // "Up-stroke" for the threshold_upstroke policy: z' > 0, or the chain pulling (tension input).
  [[nodiscard]] bool upstroke() const {
    return record_ != nullptr ? mode_ == Mode::coupled : stroke_ > 0.0;
  }
  [[nodiscard]] bool relay_dynamic() const {
    switch (p_.policy) {
      case LoadPolicy::threshold:
        return p_.relay.on_rpm > 0.0;
      case LoadPolicy::threshold_upstroke:
        return p_.relay.on_rpm > 0.0 && upstroke();
      case LoadPolicy::always:
        break;
      default:  // docs/model.md §17's policies are refused on the bench (validate_bench)
        break;
    }
    return false;
  }
  [[nodiscard]] bool relay_next(double rpm) const;
  void redecide_load(double t, const State& x);
  // Speed jump of the shaft to u by the chain impulse (infinitely stiff platform): the chain does
  // the work I u (u - omega); the kinetic energy I (u - omega)^2 / 2 is lost.
  void snap_to(double u, State& x);
  void stop_shaft(State& x);
  void engage_at(double t, State& x);  // platform mode: omega -> u, coupled if the clutch pulls
  [[nodiscard]] double clutch_torque(double t, double omega) const {
    return p_.drive.inertia * drive_rate(t) +
           shaft_torque(p_.drive, omega, load_c(), true);  // platform mode
  }
  void handle_record(int guard, double t, State& x);
  void after_fixed_step_record(double t, State& x);
  void advance_segment(double t);
  [[nodiscard]] double segment_guard(double t) const;
  [[noreturn]] void fail_check(double t, const State& x) const;

  BenchParams p_;
  const TensionRecord* record_ = nullptr;
  double omega_p_ = 0.0;  // 2 pi f
  double av_ = 0.0;       // a 2 pi f
  double aa_ = 0.0;       // a (2 pi f)^2
  double inv_inertia_ = 0.0;
  bool stopped_ = true;
  double stroke_ = 1.0;         // sign of z' in the current segment
  std::size_t segment_ = 0;     // tension input: samples segment_, segment_ + 1
  bool before_record_ = false;  // tension input: t before the first sample
};

}  // namespace wavebuoy
