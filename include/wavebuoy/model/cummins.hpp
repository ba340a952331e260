// The options of the Cummins dynamics in heave (docs/model.md §14): radiation (A_inf and the
// memory states), the hydrostatics and excitation variants, the linear PTO and the initial state.
// Plain data, derived from a configuration by run/inputs (cummins_params); the hybrid system
// (buoy_system.hpp, BasicBuoySystem<NX> with NX > 0) uses them.
#pragma once

#include <cstdint>
#include <vector>

#include "wavebuoy/model/radiation.hpp"

namespace wavebuoy {

// docs/model.md §14: the restoring force. nonlinear = eq. (4) on the instantaneous surface (the
// paper's); linear = -C33 (z - z_eq) in place of the still-water buoyancy (the wave's part of the
// nonlinear buoyancy is kept with Froude-Krylov excitation).
enum class Hydrostatics : std::uint8_t { nonlinear, linear };
// docs/model.md §14: the wave force. froude_krylov = §3 (the paper's); froude_krylov_diffraction =
// §3 plus the linear scattering force of a BEM database; linear = the BEM database's total
// excitation, with the hydrostatics on the still-water surface.
enum class ExcitationModel : std::uint8_t { froude_krylov, froude_krylov_diffraction, linear };
// docs/model.md §14: chain = the mechanical PTO of §4 (the paper's); linear = a spring-damper to
// the sea bed about the static equilibrium; none = a free body. With linear and none there is no
// chain: no T0, no clutch, no shaft.
enum class PtoKind : std::uint8_t { chain, linear, none };

// docs/model.md §17.1: the linear PTO's actuator, set by a controller (control/): law = the
// spring-damper of pto.damping and pto.stiffness; force = a commanded force, held until the next
// command; off = no force (declutched); hold = the buoy held at rest (latched: z' = 0, the PTO
// takes whatever force holds it).
enum class PtoCommand : std::uint8_t { law, force, off, hold };

struct CumminsParams {
  RadiationModel radiation;  // empty: no radiation (A_inf = 0, no memory states)
  Hydrostatics hydrostatics = Hydrostatics::nonlinear;
  double stiffness = 0.0;  // C33 [N/m] (linear hydrostatics)
  ExcitationModel excitation = ExcitationModel::froude_krylov;
  // Per sea component (Sea::components order): |X(omega_i)| [N/m] and arg X(omega_i) [rad] of the
  // linear force (linear: the total excitation; froude_krylov_diffraction: the scattering part),
  // in the database's convention eta = a cos(omega t) -> F = a |X| cos(omega t + arg X).
  std::vector<double> excitation_modulus, excitation_phase;
  PtoKind pto = PtoKind::chain;
  double pto_damping = 0.0;    // c [N s/m]
  double pto_stiffness = 0.0;  // k [N/m], about the static equilibrium (< 0: reactive)
  // docs/model.md §17.1: the linear PTO's conversion efficiency eta, both ways (electrical power
  // eta P+ - P- / eta).
  double pto_efficiency = 1.0;
  bool has_initial_z = false;  // false: start at the static equilibrium
  double initial_z = 0.0;      // [m]
  double initial_zdot = 0.0;   // [m/s]
};

}  // namespace wavebuoy
