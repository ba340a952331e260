// docs/model.md §17.3: a user-defined controller of the linear PTO. It sees what a real controller
// can measure and returns the PTO force, which is held until its next tick (control.dt). The
// library takes it in RunOptions::controller (run/simulate.hpp); the Python package wraps a
// callable in one.
#pragma once

#include <cstdint>

namespace wavebuoy::control {

// What a controller measures at a tick (SI units; z up).
struct Measurement {
  double t = 0.0;
  double z = 0.0;                 // buoy centre above still water [m]
  double z_eq = 0.0;              // its static equilibrium [m]: z - z_eq is the excursion
  double zdot = 0.0;              // [m/s]
  double eta = 0.0;               // wave elevation at the buoy [m]
  double excitation_force = 0.0;  // the linear excitation force (hydro.excitation = linear) [N]
  double radiation_force = 0.0;   // the memory force F_mem [N]
  double pto_force = 0.0;         // the force held since the last tick [N]
  std::uint64_t tick = 0;         // 0 at t = 0
};

// The PTO force F (the force on the buoy is -F: F z' > 0 is power absorbed) for the next
// control.dt. An exception thrown by it ends the run (it propagates out of simulate()).
class Controller {
 public:
  virtual ~Controller() = default;
  virtual double pto_force(const Measurement& m) = 0;
};

}  // namespace wavebuoy::control
