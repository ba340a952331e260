// docs/model.md §2 irregular seas: IEC TS 62600-2 spectra, moments, synthesis, measured inputs.
#include "wavebuoy/sea/spectra.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/io/files.hpp"

namespace wavebuoy {

namespace {

constexpr double kPi = std::numbers::pi;

// m_n of a unit-Hs spectrum with fp = 1 by Simpson's rule in u = ln f over [1/5, 50], plus the
// analytic f^-5 tail above 50 (where the JONSWAP peak factor is 1).
double shape_moment(double gamma, int n) {
  const double lo = std::log(0.2), hi = std::log(50.0);
  constexpr int kSteps = 4000;  // even
  const double h = (hi - lo) / kSteps;
  double sum = 0.0;
  for (int i = 0; i <= kSteps; ++i) {
    const double f = std::exp(lo + h * i);
    const double v = jonswap(f, 1.0, 1.0, gamma) * std::pow(f, n + 1);
    sum += v * (i == 0 || i == kSteps ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0));
  }
  const double c = 1.0 - 0.287 * std::log(gamma);
  const double tail = c * 5.0 / 16.0 * std::pow(50.0, n - 4) / (4.0 - n);
  return sum * h / 3.0 + tail;
}

double parse_number(std::string_view s, bool& ok) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  double v = 0.0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  ok = ec == std::errc() && p == s.data() + s.size() && !s.empty() && std::isfinite(v);
  return v;
}

}  // namespace

// Linear interpolation of measured S(f) between the bin centres, 0 outside.
double interpolate(const DiscreteSpectrum& s, double f) {
  if (s.f.empty() || f < s.f.front() || f > s.f.back()) return 0.0;
  const auto it = std::upper_bound(s.f.begin(), s.f.end(), f);
  if (it == s.f.end()) return s.S.back();
  const std::size_t j = static_cast<std::size_t>(it - s.f.begin());
  if (j == 0) return s.S.front();
  const double w = (f - s.f[j - 1]) / (s.f[j] - s.f[j - 1]);
  return s.S[j - 1] + w * (s.S[j] - s.S[j - 1]);
}

// IEC TS 62600-2 (MHKiT pierson_moskowitz_spectrum): S = A f^-5 exp(-B f^-4).
double pierson_moskowitz(double f, double hs, double tp) {
  if (!(f > 0.0)) return 0.0;
  const double fp = 1.0 / tp;
  const double b = 1.25 * std::pow(fp, 4);
  const double f4 = f * f * f * f;
  return 0.25 * b * hs * hs / (f4 * f) * std::exp(-b / f4);
}

// IEC TS 62600-2 (MHKiT jonswap_spectrum), normalisation 1 - 0.287 ln gamma.
double jonswap(double f, double hs, double tp, double gamma) {
  const double pm = pierson_moskowitz(f, hs, tp);
  if (gamma == 1.0 || pm == 0.0) return pm;
  const double fp = 1.0 / tp;
  const double sigma = f <= fp ? 0.07 : 0.09;
  const double r = (f - fp) / (sigma * fp);
  return pm * (1.0 - 0.287 * std::log(gamma)) * std::pow(gamma, std::exp(-0.5 * r * r));
}

double te_over_tp(double gamma) {
  return shape_moment(gamma, -1) / shape_moment(gamma, 0);
}

double tz_over_tp(double gamma) {
  return std::sqrt(shape_moment(gamma, 0) / shape_moment(gamma, 2));
}

// IEC TS 62600-101 moments of a binned spectrum.
SpectralMoments spectral_moments(const DiscreteSpectrum& s) {
  SpectralMoments m;
  double peak = -1.0;
  for (std::size_t i = 0; i < s.f.size(); ++i) {
    const double e = s.S[i] * s.df[i];
    m.m_minus1 += e / s.f[i];
    m.m0 += e;
    m.m1 += e * s.f[i];
    m.m2 += e * s.f[i] * s.f[i];
    if (s.S[i] > peak) {
      peak = s.S[i];
      m.tp = 1.0 / s.f[i];
    }
  }
  m.hm0 = 4.0 * std::sqrt(m.m0);
  m.te = m.m0 > 0.0 ? m.m_minus1 / m.m0 : 0.0;
  m.tz = m.m2 > 0.0 ? std::sqrt(m.m0 / m.m2) : 0.0;
  return m;
}

// docs/model.md §2: c_g = (omega / 2k)(1 + 2kh / sinh 2kh); deep water g / (2 omega).
double group_velocity(double omega, double g, double depth) {
  const double k = wavenumber(omega, g, depth);
  if (depth <= 0.0 || k * depth > 20.0) return 0.5 * g / omega;
  const double kh = k * depth;
  return 0.5 * omega / k * (1.0 + 2.0 * kh / std::sinh(2.0 * kh));
}

// IEC TS 62600-100: J = rho g sum S(f) c_g(f) df.
double energy_flux(const DiscreteSpectrum& s, double rho, double g, double depth) {
  double j = 0.0;
  for (std::size_t i = 0; i < s.f.size(); ++i) {
    j += s.S[i] * s.df[i] * group_velocity(2.0 * kPi * s.f[i], g, depth);
  }
  return rho * g * j;
}

DiscreteSpectrum discretize(const std::function<double(double)>& S, double f_min, double f_max,
                            int n, FrequencyGrid grid) {
  DiscreteSpectrum out;
  const auto count = static_cast<std::size_t>(std::max(n, 1));
  out.f.reserve(count);
  out.df.reserve(count);
  out.S.reserve(count);
  if (grid == FrequencyGrid::fixed) {
    const double df = (f_max - f_min) / static_cast<double>(count);
    for (std::size_t i = 0; i < count; ++i) {
      const double f = f_min + (static_cast<double>(i) + 0.5) * df;
      out.f.push_back(f);
      out.df.push_back(df);
      out.S.push_back(S(f));
    }
    return out;
  }
  // Equal energy: cumulative m0 on a fine trapezoidal grid, inverted by linear interpolation.
  const std::size_t fine = std::max<std::size_t>(20000, 50 * count);
  const double h = (f_max - f_min) / static_cast<double>(fine);
  std::vector<double> cum(fine + 1, 0.0);
  double prev = S(f_min);
  for (std::size_t i = 1; i <= fine; ++i) {
    const double cur = S(f_min + h * static_cast<double>(i));
    cum[i] = cum[i - 1] + 0.5 * h * (prev + cur);
    prev = cur;
  }
  const double m0 = cum.back();
  auto invert = [&](double target) {
    const auto it = std::lower_bound(cum.begin(), cum.end(), target);
    if (it == cum.begin()) return f_min;
    if (it == cum.end()) return f_max;
    const auto j = static_cast<std::size_t>(it - cum.begin());
    const double span = cum[j] - cum[j - 1];
    const double w = span > 0.0 ? (target - cum[j - 1]) / span : 0.0;
    return f_min + h * (static_cast<double>(j - 1) + w);
  };
  if (!(m0 > 0.0)) return out;
  const double share = m0 / static_cast<double>(count);
  double lower = invert(0.0);
  for (std::size_t i = 0; i < count; ++i) {
    const double upper = i + 1 == count ? f_max : invert(share * static_cast<double>(i + 1));
    const double f = invert(share * (static_cast<double>(i) + 0.5));
    const double df = std::max(upper - lower, 1e-12 * f_max);
    out.f.push_back(f);
    out.df.push_back(df);
    out.S.push_back(share / df);  // S df = m0 / n exactly
    lower = upper;
  }
  return out;
}

// Random-phase synthesis (IEC TS 62600-2 / WEC-Sim "random" phases): a_i = sqrt(2 S_i df_i).
std::vector<WaveComponent> random_phase_components(const DiscreteSpectrum& s, std::uint64_t seed,
                                                   double g, double depth) {
  std::mt19937_64 rng(seed);
  std::vector<WaveComponent> out;
  out.reserve(s.f.size());
  for (std::size_t i = 0; i < s.f.size(); ++i) {
    const double phase = 2.0 * kPi * uniform01(rng);  // drawn for every bin: stable per seed
    const double a = std::sqrt(2.0 * s.S[i] * s.df[i]);
    if (!(a > 0.0)) continue;
    const double omega = 2.0 * kPi * s.f[i];
    out.push_back({a, omega, wavenumber(omega, g, depth), phase});
  }
  return out;
}

ElevationRecord parse_elevation_record(const std::string& input, const std::string& origin) {
  const std::string_view text = without_bom(input);
  ElevationRecord r;
  std::vector<int> lines;  // the line of each sample
  std::size_t pos = 0;
  int line_no = 0;
  bool header_allowed = true;
  while (pos <= text.size()) {
    const std::size_t nl = text.find('\n', pos);
    std::string_view line(text.data() + pos, (nl == std::string::npos ? text.size() : nl) - pos);
    pos = nl == std::string::npos ? text.size() + 1 : nl + 1;
    ++line_no;
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.remove_suffix(1);
    if (line.empty() || line.front() == '#') continue;
    std::size_t sep = line.find(',');
    if (sep == std::string_view::npos) sep = line.find_first_of(" \t");
    bool ok1 = false, ok2 = false;
    double t = 0.0, eta = 0.0;
    if (sep != std::string_view::npos) {
      t = parse_number(line.substr(0, sep), ok1);
      eta = parse_number(line.substr(sep + 1), ok2);
    }
    if (!(ok1 && ok2)) {
      if (header_allowed) {
        header_allowed = false;
        continue;
      }
      // The column of the offending cell: the first one, or the one after the separator.
      const int column = ok1 ? static_cast<int>(sep) + 2 : 1;
      throw ConfigError(SourceLocation{origin, line_no, column}, "wave.record_file",
                        fmt::format("expected two numbers 't,eta' (got '{}')", std::string(line)));
    }
    header_allowed = false;
    // An elevation beyond any sea's (a kilometre) is not a measurement: refused here, naming the
    // file, rather than failing the run as a numerical error (1e308 overflowed the synthesis).
    if (!(std::abs(eta) <= kMaxRecordElevationM)) {
      throw ConfigError(SourceLocation{origin, line_no, static_cast<int>(sep) + 2},
                        "wave.record_file",
                        fmt::format("eta = {} m is beyond {} m: not a sea surface elevation", eta,
                                    kMaxRecordElevationM));
    }
    r.t.push_back(t);
    r.eta.push_back(eta);
    lines.push_back(line_no);
  }
  const SourceLocation where{origin};
  if (r.t.size() < 8) {
    throw ConfigError(
        where, "wave.record_file",
        fmt::format("an elevation record needs at least 8 samples (got {})", r.t.size()));
  }
  const std::size_t n = r.t.size();
  const double dt = (r.t.back() - r.t.front()) / static_cast<double>(n - 1);
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    throw ConfigError(SourceLocation{origin, lines.back(), 1}, "wave.record_file",
                      "the times must increase");
  }
  for (std::size_t j = 0; j < n; ++j) {
    const double expected = r.t.front() + dt * static_cast<double>(j);
    if (std::abs(r.t[j] - expected) > 1e-6 * dt + 1e-12 * std::abs(expected)) {
      throw ConfigError(SourceLocation{origin, lines[j], 1}, "wave.record_file",
                        fmt::format("the record must be uniformly sampled: sample {} is at t = {} "
                                    "s, expected {} s (dt = {} s)",
                                    j + 1, r.t[j], expected, dt));
    }
  }
  return r;
}

ElevationRecord read_elevation_record(const std::string& path, const std::string& label) {
  return parse_elevation_record(read_text_input(path, label), path);
}

// Discrete Fourier transform of the record (direct, with an exact cosine table): for 0 < k < N/2,
// eta_j - mean = sum a_k sin(omega_k (t_j - t_0) + phi_k), omega_k = 2 pi k / (N dt).
std::vector<WaveComponent> record_components(const ElevationRecord& r, double g, double depth,
                                             double f_max) {
  const std::size_t n = r.t.size();
  const double dt = (r.t.back() - r.t.front()) / static_cast<double>(n - 1);
  double mean = 0.0;
  for (double e : r.eta) mean += e;
  mean /= static_cast<double>(n);
  std::vector<double> c(n), s(n);
  for (std::size_t m = 0; m < n; ++m) {
    const double th = 2.0 * kPi * static_cast<double>(m) / static_cast<double>(n);
    c[m] = std::cos(th);
    s[m] = std::sin(th);
  }
  std::vector<WaveComponent> out;
  double a_max = 0.0;
  for (std::size_t k = 1; 2 * k <= n; ++k) {
    const double omega = 2.0 * kPi * static_cast<double>(k) / (static_cast<double>(n) * dt);
    if (f_max > 0.0 && omega > 2.0 * kPi * f_max) break;
    double re = 0.0, im = 0.0;  // sum eta cos(theta), sum eta sin(theta)
    std::size_t idx = 0;
    for (std::size_t j = 0; j < n; ++j) {
      const double e = r.eta[j] - mean;
      re += e * c[idx];
      im += e * s[idx];
      idx += k;
      if (idx >= n) idx -= n;
    }
    const double scale = (2 * k == n ? 1.0 : 2.0) / static_cast<double>(n);
    const double A = scale * re, B = scale * im;  // A cos + B sin
    const double a = std::hypot(A, B);
    a_max = std::max(a_max, a);
    out.push_back({a, omega, wavenumber(omega, g, depth), std::atan2(A, B) - omega * r.t.front()});
  }
  std::erase_if(out, [&](const WaveComponent& w) { return !(w.amplitude > 1e-12 * a_max); });
  return out;
}

}  // namespace wavebuoy
