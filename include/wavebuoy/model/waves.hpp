// Incident waves at the buoy (docs/model.md §2): regular wave, finite-depth dispersion, start-up
// ramp, and sums of components (the same machinery serves irregular seas).
#pragma once

#include <cmath>
#include <numbers>
#include <vector>

namespace wavebuoy {

// docs/model.md §2: deep water k = omega^2 / g.
inline double deep_water_wavenumber(double omega, double g) {
  return omega * omega / g;
}

// docs/model.md §2: finite depth, omega^2 = g k tanh(k h); depth <= 0 means deep water.
double wavenumber(double omega, double g, double depth);

// One linear component eta_i(t) = a sin(omega t + phase), wavenumber k.
struct WaveComponent {
  double amplitude = 0.0;  // [m]
  double omega = 0.0;      // [rad/s]
  double k = 0.0;          // [1/m]
  double phase = 0.0;      // [rad]
};

// docs/model.md §2: ramp R(t) = 1/2 (1 - cos(pi t / t_ramp)) for t < t_ramp, 1 after; t_ramp <= 0:
// off.
struct Ramp {
  double duration = 0.0;
  [[nodiscard]] double value(double t) const {
    if (duration <= 0.0 || t >= duration) return 1.0;
    if (t <= 0.0) return 0.0;
    return 0.5 * (1.0 - std::cos(std::numbers::pi * t / duration));
  }
  [[nodiscard]] double rate(double t) const {
    if (duration <= 0.0 || t >= duration || t <= 0.0) return 0.0;
    return 0.5 * std::numbers::pi / duration * std::sin(std::numbers::pi * t / duration);
  }
};

// The sea at the buoy: a sum of components times a ramp. depth <= 0: deep water.
struct Sea {
  std::vector<WaveComponent> components;
  Ramp ramp;
  double depth = 0.0;

  // The paper's regular wave eta = A sin(2 pi F t + phase).
  static Sea regular(double amplitude, double frequency, double phase, double g, double depth,
                     double ramp_duration);

  // Elevation and its rate at time t (ramp included).
  struct Kinematics {
    double eta = 0.0;
    double eta_dot = 0.0;
  };
  [[nodiscard]] Kinematics at(double t) const {
    double eta = 0.0, rate = 0.0;
    for (const auto& c : components) {
      const double ph = c.omega * t + c.phase;
      eta += c.amplitude * std::sin(ph);
      rate += c.amplitude * c.omega * std::cos(ph);
    }
    const double r = ramp.value(t);
    return {r * eta, r * rate + ramp.rate(t) * eta};
  }
};

namespace detail {
// sin(d) and cos(d) for |d| <= 1/2 by their Taylor series to d^15 and d^16 (truncation below
// 5e-20 relative), in Estrin's scheme (docs/model.md §2: the wave within an adaptive step is a
// rotation of its phase at the step's start by d).
struct SinCos {
  double s, c;
};
inline SinCos small_angle_sincos(double d) {
  const double y = d * d, y2 = y * y, y4 = y2 * y2;
  constexpr double s1 = -1.0 / 6.0, s2 = 1.0 / 120.0, s3 = -1.0 / 5040.0, s4 = 1.0 / 362880.0,
                   s5 = -1.0 / 39916800.0, s6 = 1.0 / 6227020800.0, s7 = -1.0 / 1307674368000.0;
  constexpr double c1 = -1.0 / 2.0, c2 = 1.0 / 24.0, c3 = -1.0 / 720.0, c4 = 1.0 / 40320.0,
                   c5 = -1.0 / 3628800.0, c6 = 1.0 / 479001600.0, c7 = -1.0 / 87178291200.0,
                   c8 = 1.0 / 20922789888000.0;
  const double ps =
      ((1.0 + s1 * y) + y2 * (s2 + s3 * y)) + y4 * ((s4 + s5 * y) + y2 * (s6 + s7 * y));
  const double pc =
      ((1.0 + c1 * y) + y2 * (c2 + c3 * y)) + y4 * (((c4 + c5 * y) + y2 * (c6 + c7 * y)) + y4 * c8);
  return {d * ps, pc};
}
}  // namespace detail

}  // namespace wavebuoy
