// Irregular seas (docs/model.md §2): the wave spectra of IEC TS 62600-2 (the conventions of MHKiT
// and WEC-Sim), spectral moments, random-phase synthesis of wave components, and components from a
// measured spectrum or a measured elevation record.
#pragma once

#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "wavebuoy/model/waves.hpp"

namespace wavebuoy {

// Frequency grid of the synthesis: fixed = equal spacing; equal_energy = equal m0 per component.
enum class FrequencyGrid { fixed, equal_energy };

// IEC TS 62600-2 Pierson-Moskowitz / Bretschneider spectrum, one-sided, S(f) [m^2/Hz]:
// S = 5/16 Hs^2 fp^4 f^-5 exp(-5/4 (fp/f)^4), fp = 1/Tp.
double pierson_moskowitz(double f, double hs, double tp);
// IEC TS 62600-2 JONSWAP: S_PM (1 - 0.287 ln gamma) gamma^exp(-(f - fp)^2 / (2 sigma^2 fp^2)),
// sigma = 0.07 for f <= fp, 0.09 above.
double jonswap(double f, double hs, double tp, double gamma);

// Te / Tp of the PM (gamma = 1) or JONSWAP (gamma) shape, by quadrature of m-1 / m0.
double te_over_tp(double gamma);
// Tz / Tp = sqrt(m0 / m2) / Tp of the same shapes (NDBC's APD is a zero-crossing period).
double tz_over_tp(double gamma);
// The automatic synthesis band of a spectrum with peak fp: [0.5 fp, 4 fp] (holds > 99 % of m0).
inline double auto_f_min(double fp) {
  return 0.5 * fp;
}
inline double auto_f_max(double fp) {
  return 4.0 * fp;
}

// A spectrum sampled on bins: centre frequency f [Hz], width df [Hz], density S [m^2/Hz].
struct DiscreteSpectrum {
  std::vector<double> f, df, S;
};

// A measured S(f) at f: linear between the bin centres, 0 outside them.
double interpolate(const DiscreteSpectrum& spectrum, double f);

// Spectral moments m_n = sum f^n S df and the derived periods (IEC TS 62600-101 / 62600-100).
struct SpectralMoments {
  double m_minus1 = 0.0, m0 = 0.0, m1 = 0.0, m2 = 0.0;
  double hm0 = 0.0;  // 4 sqrt(m0) [m]
  double te = 0.0;   // m-1 / m0 [s]
  double tp = 0.0;   // 1 / f of the largest S [s]
  double tz = 0.0;   // sqrt(m0 / m2) [s]
};
SpectralMoments spectral_moments(const DiscreteSpectrum& spectrum);

// IEC TS 62600-100 omnidirectional energy flux J = rho g sum S c_g df [W/m], c_g at the depth
// (depth <= 0: deep water, where J = rho g^2 m-1 / (4 pi) = rho g^2 Hm0^2 Te / (64 pi)).
double energy_flux(const DiscreteSpectrum& spectrum, double rho, double g, double depth);
// docs/model.md §2 group velocity c_g = d omega / d k at the depth.
double group_velocity(double omega, double g, double depth);

// A continuous spectrum sampled for synthesis over [f_min, f_max] with n components:
// fixed = n equal bins (centres); equal_energy = n bins of equal m0, each at its median frequency
// (found on a fine quadrature grid).
DiscreteSpectrum discretize(const std::function<double(double)>& S, double f_min, double f_max,
                            int n, FrequencyGrid grid);

// The uniform [0, 1) double of a 64-bit draw: (x >> 11) 2^-53, the same on every platform.
inline double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

// Random-phase synthesis: component i has amplitude sqrt(2 S_i df_i), phase 2 pi u_i with u_i
// the i-th draw of std::mt19937_64(seed), and the wavenumber of its frequency at the depth.
std::vector<WaveComponent> random_phase_components(const DiscreteSpectrum& spectrum,
                                                   std::uint64_t seed, double g, double depth);

// The largest |eta| an elevation record may hold [m] (parse_elevation_record refuses more).
inline constexpr double kMaxRecordElevationM = 1000.0;

// A measured surface-elevation record on a uniform time grid.
struct ElevationRecord {
  std::vector<double> t, eta;
};
// CSV with a header line naming two columns (t, eta) or none, then "t,eta" rows (a UTF-8 BOM is
// skipped). Throws ConfigError (file:line:column) for bad rows, a non-uniform or too short time
// grid, and "LABEL PATH: ..." for a directory or an unreadable file (read_text_input).
ElevationRecord read_elevation_record(const std::string& path, const std::string& label = "");
ElevationRecord parse_elevation_record(const std::string& text, const std::string& origin);

// The record as wave components by its discrete Fourier transform (mean removed): the sum of the
// components reproduces every sample exactly (trigonometric interpolation), so the sea is the
// record, periodic with the record length N dt, and each component gets its own wavenumber for
// the Froude-Krylov force. Components above f_max (> 0) are dropped; zero amplitudes are skipped.
std::vector<WaveComponent> record_components(const ElevationRecord& record, double g, double depth,
                                             double f_max = 0.0);

}  // namespace wavebuoy
