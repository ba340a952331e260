// docs/model.md §2: waves.
#include "wavebuoy/model/waves.hpp"

#include <cmath>
#include <numbers>

namespace wavebuoy {

// docs/model.md §2: solve omega^2 = g k tanh(k h) by Newton from the deep-water guess.
double wavenumber(double omega, double g, double depth) {
  const double k_deep = deep_water_wavenumber(omega, g);
  if (depth <= 0.0 || k_deep * depth > 20.0) return k_deep;  // tanh(20) = 1 - 8e-18
  // Start from Eckart's approximation, then Newton on f(k) = g k tanh(kh) - omega^2.
  const double w2 = omega * omega;
  double k = w2 / (g * std::sqrt(std::tanh(w2 * depth / g)));
  for (int i = 0; i < 50; ++i) {
    const double th = std::tanh(k * depth);
    const double f = g * k * th - w2;
    const double df = g * th + g * k * depth * (1.0 - th * th);
    const double step = f / df;
    k -= step;
    if (std::abs(step) <= 1e-15 * k) break;
  }
  return k;
}

Sea Sea::regular(double amplitude, double frequency, double phase, double g, double depth,
                 double ramp_duration) {
  Sea sea;
  const double omega = 2.0 * std::numbers::pi * frequency;
  sea.components.push_back({amplitude, omega, wavenumber(omega, g, depth), phase});
  sea.ramp.duration = ramp_duration;
  sea.depth = depth;
  return sea;
}

}  // namespace wavebuoy
