// The reference of the radiation tests (docs/model.md §14): a heave decay with the radiation memory
// as a direct convolution, independent of the state-space realisation and of the integrators,
//   M z'' = -C z - int_0^t K(t - s) z'(s) ds,   z(0) = z0, z'(0) = 0,
// by Heun's method at step h, the memory integral by the trapezoidal rule over the whole history.
#pragma once

#include <cstddef>
#include <vector>

namespace wavebuoy::testing {

// K holds K(i h) for i = 0 .. n + 1 at least; returns z(i h), i = 0 .. n.
inline std::vector<double> convolution_decay(const std::vector<double>& K, double M, double C,
                                             double z0, double h, std::size_t n) {
  std::vector<double> z(n + 1), v(n + 1);
  z[0] = z0;
  v[0] = 0.0;
  // int_0^{t_j} K(t_j - s) v(s) ds with v known on 0..j.
  const auto memory = [&](std::size_t j, double vj) {
    if (j == 0) return 0.0;
    double sum = 0.5 * (K[j] * v[0] + K[0] * vj);
    for (std::size_t k = 1; k < j; ++k) sum += K[j - k] * v[k];
    return h * sum;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const double a0 = (-C * z[i] - memory(i, v[i])) / M;
    const double zp = z[i] + h * v[i], vp = v[i] + h * a0;
    const double a1 = (-C * zp - memory(i + 1, vp)) / M;
    z[i + 1] = z[i] + 0.5 * h * (v[i] + vp);
    v[i + 1] = v[i] + 0.5 * h * (a0 + a1);
  }
  return z;
}

}  // namespace wavebuoy::testing
