// The MPC case of WEC-Sim's Controls suite on the IEA OES Task 10 sphere (tests/data/bem/
// sphere.out, m = 261 800 kg): the MPC's linear model from the database and its radiation fit,
// the suite's bounds, and a JONSWAP Hs 2.5 m, Tp 8 s excitation history synthesised from the
// database's X(omega) with seeded random phases. Shared by tests/unit/test_mpc.cpp and
// bench/bench_mpc.cpp.
#pragma once

#include <cmath>
#include <complex>
#include <cstdint>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "wavebuoy/bem/database.hpp"
#include "wavebuoy/control/mpc.hpp"
#include "wavebuoy/sea/spectra.hpp"

namespace wavebuoy::testing {

struct SphereMpcCase {
  HeaveDatabase db;
  RadiationFit fit;
  control::MpcModel model;
};

inline SphereMpcCase sphere_mpc_case(const std::string& data_dir) {
  constexpr double kMass = 261800.0;
  SphereMpcCase c;
  c.db = read_bem_file(data_dir + "/bem/sphere.out");
  c.fit = fit_radiation(c.db);
  c.model.mass = kMass + c.fit.model.added_mass_inf;
  c.model.stiffness = c.db.stiffness;
  c.model.radiation = c.fit.model;
  return c;
}

// WEC-Sim's MPC case: 15 s horizon, 0.5 s steps, 2e6 N, 1.5e6 N/s, 4 m, 3 m/s.
inline control::MpcOptions wecsim_mpc_options() {
  control::MpcOptions o;
  o.dt = 0.5;
  o.horizon = 15.0;
  o.max_force = 2e6;
  o.max_force_rate = 1.5e6;
  o.max_position = 4.0;
  o.max_velocity = 3.0;
  return o;
}

// F_e(t) of a JONSWAP sea (gamma 3.3) from `components` equally spaced frequencies over
// [0.5 fp, 4 fp] clipped to the database's range, random phases from `seed`.
struct ExcitationHistory {
  std::vector<double> omega, amplitude, phase;  // F_e = sum amplitude cos(omega t + phase)
  [[nodiscard]] double operator()(double t) const {
    double f = 0.0;
    for (std::size_t i = 0; i < omega.size(); ++i)
      f += amplitude[i] * std::cos(omega[i] * t + phase[i]);
    return f;
  }
};

inline ExcitationHistory jonswap_excitation(const HeaveDatabase& db, double hs, double tp,
                                            std::size_t components, std::uint32_t seed) {
  ExcitationHistory h;
  const double fp = 1.0 / tp, two_pi = 2.0 * std::numbers::pi;
  const double f_lo = std::max(0.5 * fp, db.omega.front() / two_pi);
  const double f_hi = std::min(4.0 * fp, db.omega.back() / two_pi);
  const double df = (f_hi - f_lo) / static_cast<double>(components);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, two_pi);
  for (std::size_t i = 0; i < components; ++i) {
    const double f = f_lo + (static_cast<double>(i) + 0.5) * df, w = two_pi * f;
    const double a = std::sqrt(2.0 * jonswap(f, hs, tp, 3.3) * df);
    const std::complex<double> x = db.excitation_at(HeaveDatabase::Excitation::total, w);
    h.omega.push_back(w);
    h.amplitude.push_back(a * std::abs(x));
    h.phase.push_back(std::arg(x) + uni(rng));
  }
  return h;
}

}  // namespace wavebuoy::testing
