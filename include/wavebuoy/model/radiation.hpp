// Radiation in heave (docs/model.md §14): the Cummins equation's infinite-frequency added mass
// A_inf and a state-space realisation, in real modal form, of the radiation impulse response K(t),
// so that the memory force int_0^t K(t - s) z'(s) ds is a sum of a few continuous states.
#pragma once

#include <complex>
#include <cstddef>
#include <vector>

namespace wavebuoy {

// One mode of the realisation, driven by the heave velocity u = z'. sigma < 0.
//   omega == 0: one state,  x' = sigma x + u;                     force c1 x;
//               kernel c1 e^{sigma t}.
//   omega > 0:  two states, x1' = sigma x1 - omega x2 + u,
//                           x2' = omega x1 + sigma x2;            force c1 x1 + c2 x2;
//               kernel e^{sigma t} (c1 cos(omega t) + c2 sin(omega t)).
struct RadiationMode {
  double sigma = 0.0;  // decay rate [1/s], < 0
  double omega = 0.0;  // oscillation [rad/s], >= 0
  double c1 = 0.0;     // [N/m per state unit]
  double c2 = 0.0;
};

// The radiation of a heaving body: A_inf [kg] and the modes of K(t) [N/m].
struct RadiationModel {
  double added_mass_inf = 0.0;
  std::vector<RadiationMode> modes;

  // Number of continuous states (1 per real mode, 2 per oscillating one).
  [[nodiscard]] std::size_t order() const;
  [[nodiscard]] bool empty() const { return modes.empty() && added_mass_inf == 0.0; }
  // K(t) of the realisation, t >= 0.
  [[nodiscard]] double kernel(double t) const;
  // int_0^inf K(t) e^{-i omega t} dt = B(omega) + i omega (A(omega) - A_inf).
  [[nodiscard]] std::complex<double> transfer(double omega) const;
  // The realisation's A(omega) [kg] and B(omega) [kg/s].
  [[nodiscard]] double added_mass(double omega) const;
  [[nodiscard]] double damping(double omega) const;
  // The memory force sum c x over the states x[0 .. order()), and their derivatives for u = z'
  // (dx may alias nothing; both hold order() entries).
  [[nodiscard]] double force(const double* x) const;
  void derivative(const double* x, double u, double* dx) const;
};

}  // namespace wavebuoy
