// Drivetrain, clutch, generator and load control (docs/model.md §4). Pure functions; the hybrid
// system (buoy_system.hpp) composes them.
#pragma once

#include <cmath>
#include <limits>
#include <numbers>

#include "wavebuoy/model/types.hpp"

namespace wavebuoy {

// The control policy (docs/model.md §4, §7, §17). The load relay's: threshold = RPM >= L;
// threshold_upstroke = RPM >= L while the platform moves up (the prototype's relay, bench mode
// only); always = load always on (bench only). §17, the buoy's: passive = the linear PTO's
// spring-damper (reactive with pto.stiffness < 0); latch = hold the buoy for control.latch_time
// at each reversal; declutch = no PTO force for control.declutch_time after each reversal; mpc =
// model-predictive control of the linear PTO's force; table = the chain drive's load fraction
// c(RPM) from control.load_table; mppt = the chain drive's threshold found online by
// perturb-and-observe.
enum class LoadPolicy {
  threshold,
  threshold_upstroke,
  always,
  passive,
  latch,
  declutch,
  mpc,
  table,
  mppt
};
// The policy's name as control.policy spells it ("threshold", ..., "mppt").
const char* policy_name(LoadPolicy policy);

// Shaft-side constants of the power take-off.
struct Drivetrain {
  double G = 20.0;               // transmission n GR / r [rad/m]: shaft speed per buoy speed
  double inertia = 0.1;          // I [kg m^2]
  double friction = 0.5;         // beta [N m s]
  double back_torque = 6.36;     // C_gen [N m s]; circuit: k_e^2 / (R_w + R_L), the low-speed one
  double start_torque = 5.0;     // T_start [N m]
  double power_constant = 16.6;  // K_P [RPM^2 / W]; circuit: (60/2 pi)^2 / (C_gen R_L/(R_w+R_L))
  // docs/model.md §15 (last, so that the paper's hot path keeps its layout up to here):
  bool circuit = false;      // generator.model = circuit
  double inv_corner2 = 0.0;  // circuit: 1 / omega_c^2, omega_c = (R_w + R_L) / (p L_w) [s^2]
  double load_share = 1.0;   // circuit: R_L / (R_w + R_L), the generator's efficiency
};

// docs/model.md §15: the generator as a circuit, per equivalent phase (the rectifier and the load
// as one resistance R_L).
struct GeneratorCircuit {
  double ke = 0.0;                  // EMF constant k_e [V s/rad]: EMF = k_e omega
  double pole_pairs = 4.0;          // p: electrical frequency p omega
  double winding_resistance = 0.0;  // R_w [ohm]
  double winding_inductance = 0.0;  // L_w [H]
  double load_resistance = 10.0;    // R_L [ohm]
};

// The circuit at shaft speed omega >= 0 with the load on: I = k_e omega / |Z|,
// |Z| = sqrt((R_w + R_L)^2 + (p omega L_w)^2); P_el = I^2 R_L, P_cu = I^2 R_w, and the torque from
// the power balance tau omega = I^2 (R_w + R_L).
struct GeneratorOperatingPoint {
  double current = 0.0;       // I [A] (rms per equivalent phase)
  double torque = 0.0;        // tau_gen [N m]
  double electrical_w = 0.0;  // P_el [W]
  double copper_w = 0.0;      // P_cu [W]
};
inline GeneratorOperatingPoint operating_point(const GeneratorCircuit& g, double omega) {
  const double R = g.winding_resistance + g.load_resistance;
  const double X = g.pole_pairs * omega * g.winding_inductance;
  GeneratorOperatingPoint op;
  op.current = g.ke * omega / std::sqrt(R * R + X * X);
  const double i2 = op.current * op.current;
  op.electrical_w = i2 * g.load_resistance;
  op.copper_w = i2 * g.winding_resistance;
  op.torque = omega > 0.0 ? i2 * R / omega : g.ke * g.ke / R * omega;
  return op;
}
// Corner speed omega_c = (R_w + R_L) / (p L_w) [rad/s] (infinite for L_w = 0): above it the
// reactance dominates, the current levels off at k_e / (p L_w) and the torque falls as 1/omega.
inline double corner_speed(const GeneratorCircuit& g) {
  const double R = g.winding_resistance + g.load_resistance;
  return g.winding_inductance > 0.0 ? R / (g.pole_pairs * g.winding_inductance)
                                    : std::numeric_limits<double>::infinity();
}

// docs/model.md §15: the circuit from a rated point (electrical output P_r at rpm_r with
// efficiency eta_r = P_el / shaft input = R_L / (R_w + R_L)), the load resistance R_L and pole
// pairs p, and the corner speed (corner_rpm > 0) or else the inductance L_w:
//   R_w = R_L (1 - eta_r) / eta_r,  L_w = (R_w + R_L) / (p omega_c),
//   k_e = (R_w + R_L) / omega_r sqrt(P_r (1 + (omega_r / omega_c)^2) / R_L).
// (The caller checks the ranges: config validation.)
inline GeneratorCircuit circuit_from_rated(double rated_power, double rated_rpm,
                                           double rated_efficiency, double corner_rpm,
                                           double inductance, double pole_pairs,
                                           double load_resistance) {
  GeneratorCircuit g;
  g.pole_pairs = pole_pairs;
  g.load_resistance = load_resistance;
  g.winding_resistance = load_resistance * (1.0 - rated_efficiency) / rated_efficiency;
  const double R = g.winding_resistance + load_resistance;
  g.winding_inductance = corner_rpm > 0.0
                             ? R / (pole_pairs * corner_rpm * (2.0 * std::numbers::pi / 60.0))
                             : inductance;
  const double wr = rated_rpm * (2.0 * std::numbers::pi / 60.0);
  const double x = pole_pairs * wr * g.winding_inductance / R;  // omega_r / omega_c
  g.ke = R / wr * std::sqrt(rated_power * (1.0 + x * x) / load_resistance);
  return g;
}

// The drivetrain's generator constants of a circuit (docs/model.md §15): C_gen = k_e^2 / R,
// 1/omega_c^2, the efficiency R_L / R, and the K_P of eq. (10) that gives the same low-speed power.
inline void set_circuit(Drivetrain& d, const GeneratorCircuit& g) {
  const double R = g.winding_resistance + g.load_resistance;
  const double wc = corner_speed(g);
  d.circuit = true;
  d.back_torque = g.ke * g.ke / R;
  d.inv_corner2 = std::isfinite(wc) ? 1.0 / (wc * wc) : 0.0;
  d.load_share = g.load_resistance / R;
  const double rpm_per_rad = 60.0 / (2.0 * std::numbers::pi);
  d.power_constant = rpm_per_rad * rpm_per_rad / (d.back_torque * d.load_share);
}

// docs/model.md §15: the circuit's torque factor 1 / (1 + (omega / omega_c)^2): the load torque is
// c C_gen omega times it (1 for the paper's law).
inline double circuit_factor(const Drivetrain& d, double omega) {
  return 1.0 / (1.0 + omega * omega * d.inv_corner2);
}

// docs/model.md §4: G = n GR / r.
inline double transmission(double chain_ratio, double gear_ratio, double sprocket_radius) {
  return chain_ratio * gear_ratio / sprocket_radius;
}

inline constexpr double rpm_per_rad_s = 60.0 / (2.0 * std::numbers::pi);
inline double to_rpm(double omega) {
  return omega * rpm_per_rad_s;
}
inline double from_rpm(double rpm) {
  return rpm / rpm_per_rad_s;
}

// docs/model.md §15: the circuit generator's forms of the functions below, out of line (src/model/
// drivetrain.cpp) so that the paper's inlined hot path carries one predictable branch only.
namespace detail {
double circuit_shaft_torque(const Drivetrain& d, double omega, double c, bool turning);
double circuit_sliding_load_fraction(const Drivetrain& d, double F, double omega);
double circuit_electrical_power(const Drivetrain& d, double c, double omega);
double circuit_input_power(const Drivetrain& d, double c, double omega);
double circuit_load_integrand(const Drivetrain& d, double c, double omega);
}  // namespace detail

// docs/model.md §4: tau(omega) = (c C_gen + beta) omega + T_start [coupled or omega > 0].
// `turning` is the bracket [coupled or omega > 0]; c in [0, 1] is the load fraction.
// docs/model.md §15, circuit: c C_gen omega / (1 + (omega / omega_c)^2) in place of c C_gen omega.
inline double shaft_torque(const Drivetrain& d, double omega, double c, bool turning) {
  if (d.circuit) [[unlikely]]
    return detail::circuit_shaft_torque(d, omega, c, turning);
  return (c * d.back_torque + d.friction) * omega + (turning ? d.start_torque : 0.0);
}

// docs/model.md §4, coupled: the buoy and the shaft move as one mass m + I G^2 (in buoy units).
inline double coupled_mass(const Drivetrain& d, double m) {
  return m + d.inertia * d.G * d.G;
}

// docs/model.md §4, coupled: (m + I G^2) z'' = F - G tau, given 1 / (m + I G^2) (the hot path
// multiplies by the reciprocal: a division would sit on the step's critical path).
inline double coupled_acceleration(const Drivetrain& d, double inv_coupled_mass, double F,
                                   double tau) {
  return (F - d.G * tau) * inv_coupled_mass;
}

// docs/model.md §4, coupled: clutch force T - T0 = G (I omega' + tau) = G (I G F + m tau) / (m + I
// G^2), given 1 / (m + I G^2) as coupled_acceleration is.
inline double clutch_force(const Drivetrain& d, double m, double inv_coupled_mass, double F,
                           double tau) {
  return d.G * (d.inertia * d.G * F + m * tau) * inv_coupled_mass;
}

// docs/model.md §4, sliding on RPM = L: the load fraction that makes z'' = 0,
// c* = (F/G - beta omega - T_start) / (C_gen omega).
inline double sliding_load_fraction(const Drivetrain& d, double F, double omega) {
  if (d.circuit) [[unlikely]]
    return detail::circuit_sliding_load_fraction(d, F, omega);
  return (F / d.G - d.friction * omega - d.start_torque) / (d.back_torque * omega);
}

// docs/model.md §4, static friction at rest (z' = 0, omega = 0) under net upward force F.
enum class RestOutcome { stuck, breakaway, fall };
inline RestOutcome rest_rule(const Drivetrain& d, double F) {
  if (F <= 0.0) return RestOutcome::fall;
  if (F > d.G * d.start_torque) return RestOutcome::breakaway;
  return RestOutcome::stuck;
}

// docs/model.md §4: plastic merge when the clutch engages with mismatched speeds.
struct Merge {
  double v = 0.0;      // common buoy speed after the merge
  double omega = 0.0;  // G v
  double work = 0.0;   // work of the chain impulse on the drivetrain (buoy kinetic energy lost)
  double loss = 0.0;   // kinetic energy dissipated by the merge
};
inline Merge plastic_merge(const Drivetrain& d, double m, double v, double omega) {
  const double I = d.inertia, G = d.G;
  Merge r;
  r.v = (m * v + I * G * omega) / (m + I * G * G);
  r.omega = G * r.v;
  r.work = 0.5 * m * (v * v - r.v * r.v);
  r.loss = 0.5 * m * v * v + 0.5 * I * omega * omega - 0.5 * (m + I * G * G) * r.v * r.v;
  return r;
}

// docs/model.md §4, eq. (10): electrical power P_e = c RPM^2 / K_P. Circuit (§15): c I^2 R_L =
// R_L / (R_w + R_L) times the generator's shaft input.
inline double electrical_power(const Drivetrain& d, double c, double omega) {
  if (d.circuit) [[unlikely]]
    return detail::circuit_electrical_power(d, c, omega);
  const double rpm = to_rpm(omega);
  return c * rpm * rpm / d.power_constant;
}

// docs/model.md §4: generator shaft input c C_gen omega^2 (circuit, §15: times the torque factor).
inline double generator_input_power(const Drivetrain& d, double c, double omega) {
  if (d.circuit) [[unlikely]]
    return detail::circuit_input_power(d, c, omega);
  return c * d.back_torque * omega * omega;
}

// docs/model.md §6: the integrand of the state's q_cw2, c omega^2 (circuit, §15: times the torque
// factor, so that C_gen q_cw2 is the generator's shaft input in both laws).
inline double load_integrand(const Drivetrain& d, double c, double omega) {
  if (d.circuit) [[unlikely]]
    return detail::circuit_load_integrand(d, c, omega);
  return c * omega * omega;
}

// docs/model.md §4, load control: relay on at RPM >= on_rpm, off below off_rpm (= on_rpm -
// hysteresis).
struct LoadRelay {
  double on_rpm = 0.0;
  double off_rpm = 0.0;
  [[nodiscard]] bool next(bool on, double rpm) const {
    return on ? !(rpm < off_rpm) : rpm >= on_rpm;
  }
  [[nodiscard]] bool has_hysteresis() const { return off_rpm < on_rpm; }
};

}  // namespace wavebuoy
