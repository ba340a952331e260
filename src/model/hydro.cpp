// docs/model.md §3: sphere hydrostatics and Froude-Krylov force (the parts that are not inline).
#include "wavebuoy/model/hydro.hpp"

#include <array>
#include <cmath>
#include <stdexcept>

#include "sea_simd.hpp"

namespace wavebuoy::hydro {

double expm1_large(double x) {
  return sea_simd::expm1(x);
}

namespace {
// 16-point Gauss-Legendre nodes/weights on [-1, 1] (positive half; symmetric).
constexpr std::array<double, 8> kGlNodes = {
    0.0950125098376374, 0.2816035507792589, 0.4580167776572274, 0.6178762444026438,
    0.7554044083550030, 0.8656312023878318, 0.9445750230732326, 0.9894009349916499};
constexpr std::array<double, 8> kGlWeights = {
    0.1894506104550685, 0.1826034150449236, 0.1691565193950025, 0.1495959888165767,
    0.1246289712555339, 0.0951585116824928, 0.0622535239386479, 0.0271524594117541};
}  // namespace

// docs/model.md §3 with the finite-depth pressure profile of §2.
double froude_krylov_finite(double rho, double g, double R, double z, double eta_i, double eta,
                            double k, double depth) {
  const double zb = z - R;
  const double zt = std::min(eta, z + R);
  if (zt <= zb) return 0.0;
  const double half = 0.5 * (zt - zb);
  const double mid = 0.5 * (zt + zb);
  // cosh(k(u + h)) / cosh(k h) - 1 = (expm1(ku) + q expm1(-ku)) / (1 + q), q = e^{-2kh},
  // u = z' - eta: no overflow in deep water and no cancellation for small k.
  const double q = std::exp(-2.0 * k * depth);
  const double inv_den = 1.0 / (1.0 + q);
  auto integrand = [&](double zp) {
    const double ku = k * (zp - eta);
    return (std::expm1(ku) + q * std::expm1(-ku)) * inv_den * (zp - z);
  };
  double sum = 0.0;
  for (std::size_t i = 0; i < kGlNodes.size(); ++i) {
    const double dx = half * kGlNodes[i];
    sum += kGlWeights[i] * (integrand(mid - dx) + integrand(mid + dx));
  }
  return -2.0 * pi * rho * g * eta_i * half * sum;
}

// docs/model.md §5: bisection then Newton on V(s) = (m g + T0) / (rho g), z = -s.
double equilibrium_height(double rho, double g, double R, double m, double T0) {
  const double target = (m * g + T0) / (rho * g);
  if (!(target > 0.0) || target >= sphere_volume(R)) {
    throw std::domain_error(
        "the buoy cannot float: weight + spool tension exceed the buoyancy "
        "of the fully submerged sphere");
  }
  double lo = -R, hi = R;  // V(s) increases monotonically in s
  for (int i = 0; i < 200 && hi - lo > 1e-15 * R; ++i) {
    const double s = 0.5 * (lo + hi);
    (submerged_volume(R, s) < target ? lo : hi) = s;
  }
  double s = 0.5 * (lo + hi);
  for (int i = 0; i < 3; ++i) {  // polish: dV/ds = pi (R^2 - s^2)
    const double dv = pi * (R * R - s * s);
    if (dv <= 0.0) break;
    s -= (submerged_volume(R, s) - target) / dv;
  }
  return -s;
}

}  // namespace wavebuoy::hydro
