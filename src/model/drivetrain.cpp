// docs/model.md §15: the circuit generator's torque, sliding load fraction, powers and load
// integrand (the paper's forms are inline in drivetrain.hpp).
#include "wavebuoy/model/drivetrain.hpp"

namespace wavebuoy::detail {

double circuit_shaft_torque(const Drivetrain& d, double omega, double c, bool turning) {
  return (c * d.back_torque * circuit_factor(d, omega) + d.friction) * omega +
         (turning ? d.start_torque : 0.0);
}

double circuit_sliding_load_fraction(const Drivetrain& d, double F, double omega) {
  return (F / d.G - d.friction * omega - d.start_torque) /
         (d.back_torque * circuit_factor(d, omega) * omega);
}

double circuit_electrical_power(const Drivetrain& d, double c, double omega) {
  return c * d.back_torque * circuit_factor(d, omega) * omega * omega * d.load_share;
}

double circuit_input_power(const Drivetrain& d, double c, double omega) {
  return c * d.back_torque * circuit_factor(d, omega) * omega * omega;
}

double circuit_load_integrand(const Drivetrain& d, double c, double omega) {
  return c * circuit_factor(d, omega) * omega * omega;
}

}  // namespace wavebuoy::detail

namespace wavebuoy {

const char* policy_name(LoadPolicy policy) {
  switch (policy) {
    case LoadPolicy::threshold:
      return "threshold";
    case LoadPolicy::threshold_upstroke:
      return "threshold_upstroke";
    case LoadPolicy::always:
      return "always";
    case LoadPolicy::passive:
      return "passive";
    case LoadPolicy::latch:
      return "latch";
    case LoadPolicy::declutch:
      return "declutch";
    case LoadPolicy::mpc:
      return "mpc";
    case LoadPolicy::table:
      return "table";
    case LoadPolicy::mppt:
      return "mppt";
  }
  return "threshold";
}

}  // namespace wavebuoy
