// docs/model.md §17.5: the chain drive's actuators on the hybrid system of §4–§6 (and of §14 with a
// chain): the generator's load fraction c as a continuous law c(RPM), a sprocket brake on the
// buoy's side of the one-way clutches (the flywheel keeps turning), a clutch inhibit, and the
// relay's threshold L held between the ticks of a discrete-time controller. The model knows the
// actuators and the instants they act at (the buoy's reversal at the start of its upstroke, the
// brake's release and the inhibit's end as time guards, the controller's ticks); the policies that
// set them are in the control layer (include/wavebuoy/control/chain_policy.hpp).
//
// ChainActuatedSystem derives from BasicBuoySystem and replaces the members the integrators call
// (right-hand side, guards, switching rules, fixed-step re-decision, probe, sample) only for the
// runs of these policies: the paper's runs use BasicBuoySystem unchanged.
#pragma once

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "wavebuoy/model/buoy_system.hpp"

namespace wavebuoy {

// docs/model.md §17.5: the load fraction c(RPM) in [0, 1], linear between the rows, constant beyond
// them (rpm strictly increasing, at least one row; the control layer's reader checks it).
struct LoadTable {
  std::vector<double> rpm, load;
  [[nodiscard]] bool empty() const { return rpm.empty(); }
  [[nodiscard]] double operator()(double r) const {
    if (r <= rpm.front()) return load.front();
    if (r >= rpm.back()) return load.back();
    const auto hi =
        static_cast<std::size_t>(std::upper_bound(rpm.begin(), rpm.end(), r) - rpm.begin());
    const std::size_t lo = hi - 1;
    const double s = (r - rpm[lo]) / (rpm[hi] - rpm[lo]);
    return load[lo] + s * (load[hi] - load[lo]);
  }
};

// What a discrete-time controller of the chain drive measures at a tick: the time, the buoy's
// height and speed, the shaft speed, the threshold in force, and the electrical energy delivered
// since t = 0 (a meter's reading: docs/model.md §6's P_e integrated with the motion).
struct ChainMeasurement {
  double t = 0.0, z = 0.0, v = 0.0, omega = 0.0;
  double threshold_rpm = 0.0;
  double electrical_energy_j = 0.0;
};

// A discrete-time controller of the relay's threshold: called every period() (a time guard of
// the adaptive scheme; the fixed-step scheme at the first step point at or after it), it returns
// the threshold L [RPM] held until the next tick (zero-order hold).
class ChainTickController {
 public:
  virtual ~ChainTickController() = default;
  [[nodiscard]] virtual double period() const = 0;
  virtual double tick(const ChainMeasurement& m) = 0;
};

// docs/model.md §17.5: the actuators a policy sets. latch_time > 0: the brake holds the buoy for
// that long from each reversal; declutch_time > 0: the clutch is inhibited for that long from each
// reversal; a table: c = table(RPM) in place of the relay; a controller: the relay's threshold
// from its ticks (not owned; it outlives the system).
struct ChainActuators {
  LoadTable table;
  double latch_time = 0.0;
  double declutch_time = 0.0;
  ChainTickController* controller = nullptr;
};

// What the actuators did in a run: the reversals that started a latch or a declutch, the latches
// the brake could not hold, the ticks, and the intervals (start, end) held, declutched and lost
// to a failed latch (the rest of its T_L), and the threshold from each tick on (t, L).
struct ChainActuation {
  std::uint64_t reversals = 0, latch_failures = 0, ticks = 0;
  std::vector<std::pair<double, double>> held, declutched, unheld;
  std::vector<std::pair<double, double>> thresholds;
  // The total length of `intervals` inside [a, b].
  static double overlap(const std::vector<std::pair<double, double>>& intervals, double a,
                        double b) {
    double sum = 0.0;
    for (const auto& [s, e] : intervals) sum += std::max(0.0, std::min(e, b) - std::max(s, a));
    return sum;
  }
};

// docs/model.md §6: the electrical energy of the generator integral q_cw2 = int c omega^2 dt (eq.
// 10; the circuit of §15: R_L / (R_w + R_L) of the shaft input C_gen q_cw2).
inline double electrical_energy(const Drivetrain& d, double q_cw2) {
  return d.circuit ? d.back_torque * q_cw2 * d.load_share
                   : q_cw2 * rpm_per_rad_s * rpm_per_rad_s / d.power_constant;
}

// docs/model.md §17.5: the hybrid system with the chain drive's actuators. The held buoy is
// reported as Mode::stuck (at rest; the shaft may turn), the declutched one as Mode::free.
// Instantiated for NX = 0 and the Cummins systems' 3, 7, 11, 19 (src/model/chain_actuated.cpp).
template <std::size_t NX>
class ChainActuatedSystem : public BasicBuoySystem<NX> {
  using Base = BasicBuoySystem<NX>;

 public:
  using State = typename Base::State;
  static constexpr int max_guards = 5;
  using Guards = std::array<double, max_guards>;
  static constexpr bool local_rk4_stages = Base::local_rk4_stages;

  ChainActuatedSystem(BuoyParams params, ChainActuators actuators,
                      const CumminsParams& options = {});

  [[nodiscard]] State initial_state();
  void operator()(const State& x, State& dxdt, double t) const;
  void rhs_inline(const State& x, State& dxdt, double t) const { (*this)(x, dxdt, t); }
  int guards(const State& x, double t, Guards& g) const;
  void handle(int guard, double t, State& x);
  void after_fixed_step(double t, State& x);
  [[nodiscard]] Probe probe(double t, const State& x) const;
  [[nodiscard]] Sample sample(double t, const State& x) const;

  [[nodiscard]] const ChainActuators& actuators() const { return act_; }
  [[nodiscard]] const ChainActuation& actuation() const { return rec_; }
  [[nodiscard]] bool held() const { return held_; }
  [[nodiscard]] bool declutched() const { return inhibit_; }
  // Peaks of |z - z_eq| and |z'| over the step points inside [start, end] (set before the run).
  void set_peak_window(double start, double end) {
    peak_start_ = start;
    peak_end_ = end;
  }
  [[nodiscard]] double peak_excursion() const { return peak_excursion_; }
  [[nodiscard]] double peak_speed() const { return peak_speed_; }

 private:
  // The load fraction at shaft speed omega: the table's, or the relay's 0/1.
  [[nodiscard]] double load_at(double omega) const {
    return table_ ? act_.table(to_rpm(omega)) : (this->load_ ? 1.0 : 0.0);
  }
  [[nodiscard]] bool reversal_policy() const {
    return act_.latch_time > 0.0 || act_.declutch_time > 0.0;
  }
  // The rope is taut while T = T0 + F >= 0 at rest (the brake holds both ways; the chain only
  // pulls).
  [[nodiscard]] double taut_guard(double t, const State& x) const {
    return this->total_force_at_rest(t, x) + this->p_.T0;
  }
  [[nodiscard]] double relay_guard(const State& x) const;
  [[nodiscard]] double table_clutch_force(double t, const State& x) const;
  void set_direction(double t, const State& x);
  void reversal(double t, State& x);
  void release(double t, State& x);
  void fail_latch(double t, State& x);
  void end_inhibit(double t, State& x);
  void shaft_stop(State& x);
  void tick(double t, State& x);
  void base_handle(int guard, double t, State& x);
  void track_peaks(double t, const State& x) const;

  ChainActuators act_;
  bool table_ = false;
  bool held_ = false, inhibit_ = false;
  bool falling_ = false;  // free: z' < 0 (or at rest about to fall)
  bool armed_ = true;     // a downstroke since the last reversal: the next upstroke is one
  double release_t_ = 0.0, inhibit_t_ = 0.0, next_tick_ = 0.0;
  double hysteresis_ = 0.0;
  ChainActuation rec_;
  double peak_start_ = 0.0, peak_end_ = 0.0;
  mutable double peak_excursion_ = 0.0, peak_speed_ = 0.0;
};

}  // namespace wavebuoy
