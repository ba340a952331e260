// The prototype bench (docs/model.md §7) with a compliant chain (docs/model.md §16): the chain
// between the platform's prescribed travel and the sprocket is a spring-damper, its stretch a
// state; the shaft speed is a state in every mode (the platform no longer prescribes it).
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

#include "wavebuoy/model/bench_system.hpp"
#include "wavebuoy/model/chain_system.hpp"

namespace wavebuoy {

// The state: the components of bx, then the stretch and the chain damper's loss.
namespace cbx {
enum : std::size_t {
  stretch = bx::count,  // delta = the platform's chain travel in the stroke - the sprocket's [m]
  e_damp,               // int c_c delta'^2 dt [J]
  count
};
}  // namespace cbx

class ChainBenchSystem : public DiscreteState {
 public:
  using State = std::array<double, cbx::count>;
  static constexpr int max_guards = 4;
  using Guards = std::array<double, max_guards>;

  // Throws std::invalid_argument unless k_c > 0 and c_c >= 0.
  ChainBenchSystem(const BenchParams& params, ChainParams chain);

  [[nodiscard]] const BenchParams& params() const { return p_; }
  [[nodiscard]] const ChainParams& chain() const { return chain_; }

  // At t = 0: the chain unstretched, the shaft at rest; the platform starts at full speed and the
  // first settle lets the chain catch the shaft (held by static friction until it breaks away).
  [[nodiscard]] State initial_state();

  [[nodiscard]] double platform_v(double t) const { return av_ * std::cos(omega_p_ * t); }
  // The platform's chain speed in the held stroke, stroke z'(t) (the drive is inactive on the
  // down-stroke of the single rectifier: 0).
  [[nodiscard]] double drive_travel_rate(double t) const {
    return drive_active() ? stroke_ * platform_v(t) : 0.0;
  }
  // docs/model.md §16: the chain force beyond T0 (0 while free).
  [[nodiscard]] double chain_force(double t, const State& x) const;

  void operator()(const State& x, State& dxdt, double t) const;
  int guards(const State& x, double t, Guards& g) const;
  void handle(int guard, double t, State& x);
  void after_fixed_step(double t, State& x);
  void check(double t, const State& x) const;

  [[nodiscard]] Probe probe(double t, const State& x) const;
  [[nodiscard]] Sample sample(double t, const State& x) const;

 private:
  [[nodiscard]] bool drive_active() const { return p_.both || stroke_ > 0.0; }
  [[nodiscard]] double shaft_speed(const State& x) const;
  [[nodiscard]] double stretch_rate(double t, const State& x) const;
  [[nodiscard]] double engaged_force(double t, const State& x, double omega) const {
    return chain_.stiffness * x[cbx::stretch] +
           chain_.damping * (drive_travel_rate(t) - omega * inv_G_);
  }
  [[nodiscard]] bool relay_dynamic() const;
  [[nodiscard]] bool relay_next(double rpm) const;
  void release_chain(State& x);
  void take_stroke(State& x);  // free: the chain of the platform's new stroke takes over
  void stop_shaft(State& x);

  BenchParams p_;
  ChainParams chain_;
  double omega_p_ = 0.0, av_ = 0.0;
  double inv_inertia_ = 0.0, inv_G_ = 0.0, omega_L_ = 0.0, rest_tolerance_ = 0.0;
  bool stopped_ = true;
  double stroke_ = 1.0;     // the stroke whose chain drives (held while engaged)
  double direction_ = 1.0;  // sign of the platform's z' (flipped at each reversal)
};

}  // namespace wavebuoy
