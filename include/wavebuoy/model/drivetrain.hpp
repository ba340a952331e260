// Drivetrain, clutch, generator and load control (docs/model.md §4). Pure functions; the hybrid
// system (buoy_system.hpp) composes them.
#pragma once

#include <cmath>
#include <numbers>

namespace wavebuoy {

// Load relay policy (docs/model.md §4, §7): threshold = RPM >= L; threshold_upstroke = RPM >= L
// while the platform moves up (the prototype's relay, bench mode only); always = load always on.
enum class LoadPolicy { threshold, threshold_upstroke, always };

// Shaft-side constants of the power take-off.
struct Drivetrain {
  double G = 20.0;               // transmission n GR / r [rad/m]: shaft speed per buoy speed
  double inertia = 0.1;          // I [kg m^2]
  double friction = 0.5;         // beta [N m s]
  double back_torque = 6.36;     // C_gen [N m s]
  double start_torque = 5.0;     // T_start [N m]
  double power_constant = 16.6;  // K_P [RPM^2 / W]
};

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

// docs/model.md §4: tau(omega) = (c C_gen + beta) omega + T_start [coupled or omega > 0].
// `turning` is the bracket [coupled or omega > 0]; c in [0, 1] is the load fraction.
inline double shaft_torque(const Drivetrain& d, double omega, double c, bool turning) {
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

// docs/model.md §4, eq. (10): electrical power P_e = c RPM^2 / K_P.
inline double electrical_power(const Drivetrain& d, double c, double omega) {
  const double rpm = to_rpm(omega);
  return c * rpm * rpm / d.power_constant;
}

// docs/model.md §4: generator shaft input c C_gen omega^2.
inline double generator_input_power(const Drivetrain& d, double c, double omega) {
  return c * d.back_torque * omega * omega;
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
