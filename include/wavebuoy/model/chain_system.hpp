// The buoy + drivetrain with a compliant chain (docs/model.md §16): the chain between the buoy and
// the sprocket is a spring-damper of stiffness k_c and damping c_c, its stretch a state. A system
// of its own (not a mode of BuoySystem), so that the paper's rigid hot path is untouched; it takes
// the buoy's forces (docs/model.md §3) from a BuoySystem it holds.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

#include "wavebuoy/model/buoy_system.hpp"
#include "wavebuoy/model/drivetrain.hpp"
#include "wavebuoy/model/types.hpp"

namespace wavebuoy {

// docs/model.md §16: the chain's constants (chain side; the shaft side is k_c / G^2, c_c / G^2).
// docs/model.md §16: a free chain's stretch relaxes with time constant c_c / k_c. Below this one
// the relaxation is taken as instantaneous (as without damping): an explicit scheme would need
// steps of about c_c / k_c to follow it (light damping: c_c <= 1 N s/m on k_c = 4.8e5 N/m is
// 2 us, and the adaptive scheme ran out of its step budget), while its effect on the run is of
// the order of c_c / k_c against the wave's period.
inline constexpr double kInstantRelaxationS = 1e-4;

struct ChainParams {
  double stiffness = 0.0;  // k_c [N/m], > 0
  double damping = 0.0;    // c_c [N s/m], >= 0
  // Whether the free chain gives its stretch up at once (c_c / k_c < kInstantRelaxationS, c_c = 0
  // included); else it relaxes through the damper, integrated.
  [[nodiscard]] bool relaxes_at_once() const {
    return !(damping >= kInstantRelaxationS * stiffness);
  }
};

// The state: the components of sx (so that the window summary reads them as for the rigid chain),
// then the stretch and the integral of the chain damper's loss.
namespace scx {
enum : std::size_t {
  stretch = sx::count,  // delta = buoy displacement - the sprocket's chain travel [m]
  e_damp,               // int c_c delta'^2 dt [J]
  count
};
}  // namespace scx

class ChainBuoySystem : public DiscreteState {
 public:
  using State = std::array<double, scx::count>;
  static constexpr int max_guards = 3;
  using Guards = std::array<double, max_guards>;

  // Throws std::invalid_argument unless k_c > 0 and c_c >= 0.
  ChainBuoySystem(BuoyParams params, ChainParams chain);

  [[nodiscard]] const BuoyParams& params() const { return base_.params(); }
  [[nodiscard]] const ChainParams& chain() const { return chain_; }
  [[nodiscard]] double equilibrium_z() const { return base_.equilibrium_z(); }
  [[nodiscard]] bool shaft_stopped() const { return shaft_stopped_; }

  // docs/model.md §16: at static equilibrium, at rest, the chain unstretched, stuck.
  [[nodiscard]] State initial_state();

  // docs/model.md §16: the chain force beyond T0 in the current mode, k_c delta + c_c delta' (0
  // while free), and the stretch rate delta'.
  [[nodiscard]] double chain_force(const State& x) const;
  [[nodiscard]] double stretch_rate(const State& x) const;

  void operator()(const State& x, State& dxdt, double t) const;
  int guards(const State& x, double t, Guards& g) const;
  void handle(int guard, double t, State& x);
  void after_fixed_step(double t, State& x);
  void prepare_fixed_step(double t, double h) const { base_.prepare_fixed_step(t, h); }
  void prepare_step(double t) const { base_.prepare_step(t); }
  void check(double t, const State& x) const;

  [[nodiscard]] Probe probe(double t, const State& x) const;
  [[nodiscard]] Sample sample(double t, const State& x) const;

 private:
  // The shaft speed the sprocket is held to: omega, or omega_L while sliding, 0 while stuck.
  [[nodiscard]] double shaft_speed(const State& x) const;
  // k_c delta + c_c (z' - omega / G): the chain force if the sprocket turned with the shaft at
  // omega (the engaged modes; the free mode's engagement guard is its negative).
  [[nodiscard]] double engaged_force(const State& x, double omega) const {
    return chain_.stiffness * x[scx::stretch] + chain_.damping * (x[sx::v] - omega * inv_G_);
  }
  [[nodiscard]] double sliding_fraction(const State& x) const {
    return sliding_load_fraction(d_, chain_force(x), omega_L_);
  }
  // docs/model.md §16: the clutch opens; a chain without damping gives its stretch up at once.
  void release_chain(State& x);
  void stop_shaft(State& x);
  [[nodiscard]] bool relay_active() const { return relay_.on_rpm > 0.0; }

  BuoySystem base_;  // the forces of §3 (and the wave's caches)
  ChainParams chain_;
  Drivetrain d_;
  LoadRelay relay_;
  double T0_ = 0.0;
  double inv_m_ = 0.0, inv_inertia_ = 0.0, inv_G_ = 0.0;
  double omega_L_ = 0.0;
  double rest_tolerance_ = 0.0;
  bool shaft_stopped_ = true;
};

}  // namespace wavebuoy
