// docs/model.md §14: the modal realisation of the radiation impulse response.
#include "wavebuoy/model/radiation.hpp"

#include <cmath>

namespace wavebuoy {

std::size_t RadiationModel::order() const {
  std::size_t n = 0;
  for (const RadiationMode& m : modes) n += m.omega > 0.0 ? 2 : 1;
  return n;
}

double RadiationModel::kernel(double t) const {
  double k = 0.0;
  for (const RadiationMode& m : modes) {
    const double e = std::exp(m.sigma * t);
    k += m.omega > 0.0 ? e * (m.c1 * std::cos(m.omega * t) + m.c2 * std::sin(m.omega * t))
                       : e * m.c1;
  }
  return k;
}

std::complex<double> RadiationModel::transfer(double omega) const {
  // Real mode: int c1 e^{sigma t} e^{-i w t} dt = c1 / (i w - sigma). Oscillating mode: the kernel
  // is Re{(c1 - i c2) e^{p t}} with p = sigma + i omega, i.e. half of (c1 - i c2) e^{p t} plus its
  // conjugate.
  const std::complex<double> iw(0.0, omega);
  std::complex<double> h = 0.0;
  for (const RadiationMode& m : modes) {
    if (m.omega > 0.0) {
      const std::complex<double> p(m.sigma, m.omega), r(m.c1, -m.c2);
      h += 0.5 * (r / (iw - p) + std::conj(r) / (iw - std::conj(p)));
    } else {
      h += m.c1 / (iw - m.sigma);
    }
  }
  return h;
}

double RadiationModel::added_mass(double omega) const {
  return added_mass_inf + transfer(omega).imag() / omega;
}

double RadiationModel::damping(double omega) const {
  return transfer(omega).real();
}

double RadiationModel::force(const double* x) const {
  double f = 0.0;
  for (const RadiationMode& m : modes) {
    if (m.omega > 0.0) {
      f += m.c1 * x[0] + m.c2 * x[1];
      x += 2;
    } else {
      f += m.c1 * x[0];
      x += 1;
    }
  }
  return f;
}

void RadiationModel::derivative(const double* x, double u, double* dx) const {
  for (const RadiationMode& m : modes) {
    if (m.omega > 0.0) {
      dx[0] = m.sigma * x[0] - m.omega * x[1] + u;
      dx[1] = m.omega * x[0] + m.sigma * x[1];
      x += 2;
      dx += 2;
    } else {
      dx[0] = m.sigma * x[0] + u;
      x += 1;
      dx += 1;
    }
  }
}

}  // namespace wavebuoy
