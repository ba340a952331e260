// docs/model.md §14: the heave BEM database: dispatch on the file's format, the common
// post-processing (sorting, K(t) from B, A_inf as BEMIO computes it), excitation look-up and
// rescaling.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <numeric>

#include "bem_detail.hpp"

namespace wavebuoy {
namespace bem_detail {

void fail(const std::string& file, const std::string& message) {
  throw ConfigError(SourceLocation{file, 0, 0}, "", message);
}

std::vector<double> kernel_from_damping(const std::vector<double>& omega,
                                        const std::vector<double>& damping,
                                        const std::vector<double>& t) {
  std::vector<double> k(t.size(), 0.0);
  const std::size_t n = std::min(omega.size(), damping.size());
  for (std::size_t it = 0; it < t.size(); ++it) {
    const double tt = t[it];
    double sum = 0.0;
    for (std::size_t i = 0; i + 1 < n; ++i) {
      const double a = omega[i], b = omega[i + 1], ba = damping[i], bb = damping[i + 1];
      const double h = b - a;
      if (h <= 0.0) continue;
      if (tt * h < 1e-2) {
        // Simpson on the segment: exact for the linear B times the cosine to O((h t)^4).
        const double m = 0.5 * (a + b);
        sum += h / 6.0 *
               (ba * std::cos(a * tt) + 2.0 * (ba + bb) * std::cos(m * tt) + bb * std::cos(b * tt));
      } else {
        const double s = (bb - ba) / h;
        sum += (bb * std::sin(b * tt) - ba * std::sin(a * tt)) / tt +
               s * (std::cos(b * tt) - std::cos(a * tt)) / (tt * tt);
      }
    }
    k[it] = 2.0 / std::numbers::pi * sum;
  }
  return k;
}

std::vector<double> default_irf_grid(const std::vector<double>& omega,
                                     const std::vector<double>& damping) {
  std::vector<double> t;
  if (omega.size() < 2) return t;
  const double wmax = omega.back();
  double dw_max = 0.0;
  for (std::size_t i = 0; i + 1 < omega.size(); ++i)
    dw_max = std::max(dw_max, omega[i + 1] - omega[i]);
  const double dt = std::numbers::pi / (8.0 * wmax);
  const double t_alias = std::min(100.0, std::numbers::pi / dw_max);
  // A coarse look at the decay on the longest admissible span.
  std::vector<double> probe;
  for (double x = 0.0; x <= t_alias; x += 4.0 * dt) probe.push_back(x);
  const std::vector<double> kp = kernel_from_damping(omega, damping, probe);
  double peak = 0.0;
  for (double v : kp) peak = std::max(peak, std::abs(v));
  double last = probe.empty() ? 0.0 : probe.back();
  for (std::size_t i = kp.size(); i-- > 0;)
    if (std::abs(kp[i]) > 1e-3 * peak) {
      last = probe[i];
      break;
    }
  const double t_end = std::min(t_alias, 1.5 * last + 10.0 * dt);
  const auto n = static_cast<std::size_t>(std::floor(t_end / dt)) + 1;
  t.resize(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = static_cast<double>(i) * dt;
  return t;
}

void finish(HeaveDatabase& db) {
  const std::size_t n = db.omega.size();
  std::vector<std::size_t> idx;
  // Entries without finite A and B are dropped (Capytaine writes NaN where a frequency failed).
  std::size_t dropped = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(std::isfinite(db.omega[i]) && db.omega[i] > 0.0)) continue;
    if (i < db.added_mass.size() && i < db.damping.size() &&
        !(std::isfinite(db.added_mass[i]) && std::isfinite(db.damping[i]))) {
      ++dropped;
      continue;
    }
    idx.push_back(i);
  }
  if (dropped > 0)
    db.note += (db.note.empty() ? "" : "; ") + std::to_string(dropped) +
               " frequencies without finite A, B dropped";
  std::stable_sort(idx.begin(), idx.end(),
                   [&](std::size_t a, std::size_t b) { return db.omega[a] < db.omega[b]; });
  auto pick = [&](std::vector<double>& v) {
    if (v.size() != n) return;
    std::vector<double> out;
    out.reserve(idx.size());
    for (std::size_t i : idx) out.push_back(v[i]);
    v = std::move(out);
  };
  auto pick_c = [&](std::vector<std::vector<std::complex<double>>>& x) {
    for (auto& row : x) {
      if (row.size() != n) continue;
      std::vector<std::complex<double>> out;
      out.reserve(idx.size());
      for (std::size_t i : idx) out.push_back(row[i]);
      row = std::move(out);
    }
  };
  pick(db.added_mass);
  pick(db.damping);
  pick_c(db.excitation);
  pick_c(db.froude_krylov);
  pick_c(db.diffraction);
  pick(db.omega);
  if (db.omega.size() < 2) fail(db.source, "fewer than 2 finite positive frequencies");
  for (std::size_t i = 0; i + 1 < db.omega.size(); ++i)
    if (db.omega[i + 1] == db.omega[i])
      fail(db.source, "frequency " + std::to_string(db.omega[i]) + " rad/s appears twice");
  if (db.irf_k.empty()) {
    db.irf_t = default_irf_grid(db.omega, db.damping);
    db.irf_k = kernel_from_damping(db.omega, db.damping, db.irf_t);
    db.irf_computed = true;
  }
  if (!std::isfinite(db.added_mass_inf)) {
    db.added_mass_inf = infinite_frequency_added_mass(db);
    db.added_mass_inf_computed = true;
  }
}

}  // namespace bem_detail

HeaveDatabase read_bem_file(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) bem_detail::fail(path, "cannot open: no such file");
  if (fs::is_directory(path, ec)) bem_detail::fail(path, "is a directory, not a BEM database");
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".h5" || ext == ".hdf5") return bem_detail::read_h5(path);
  if (ext == ".nc") return bem_detail::read_nc(path);
  if (ext == ".out") return bem_detail::read_wamit(path);
  bem_detail::fail(path, "unknown BEM database format '" + ext +
                             "' (expected .h5 (WEC-Sim BEMIO), .nc (Capytaine) or .out (WAMIT))");
}

std::vector<double> impulse_response(const HeaveDatabase& db, double dt, double t_end) {
  std::vector<double> t;
  if (!(dt > 0.0) || !(t_end >= 0.0)) return t;
  const auto n = static_cast<std::size_t>(std::floor(t_end / dt + 1e-9)) + 1;
  t.resize(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = static_cast<double>(i) * dt;
  return bem_detail::kernel_from_damping(db.omega, db.damping, t);
}

double infinite_frequency_added_mass(const HeaveDatabase& db) {
  // BEMIO radiationIRF.m: for every frequency of the (uniform) grid,
  //   A_inf(w) = A(w) + (1/w) int_0^t_end K(t) sin(w t) dt   (trapezoid in t),
  // and A_inf is the mean over the frequencies.
  std::vector<double> t = db.irf_t, k = db.irf_k;
  if (k.empty()) {
    t = bem_detail::default_irf_grid(db.omega, db.damping);
    k = bem_detail::kernel_from_damping(db.omega, db.damping, t);
  }
  const std::size_t n = std::min(db.omega.size(), db.added_mass.size());
  if (n == 0 || t.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double w = db.omega[i];
    double integral = 0.0;
    for (std::size_t j = 0; j + 1 < t.size(); ++j)
      integral +=
          0.5 * (t[j + 1] - t[j]) * (k[j] * std::sin(w * t[j]) + k[j + 1] * std::sin(w * t[j + 1]));
    sum += db.added_mass[i] + integral / w;
  }
  return sum / static_cast<double>(n);
}

std::complex<double> HeaveDatabase::excitation_at(Excitation kind, double w, double heading) const {
  const auto& x = kind == Excitation::total           ? excitation
                  : kind == Excitation::froude_krylov ? froude_krylov
                                                      : diffraction;
  const char* name = kind == Excitation::total           ? "excitation"
                     : kind == Excitation::froude_krylov ? "Froude-Krylov excitation"
                                                         : "scattering excitation";
  if (x.empty()) bem_detail::fail(source, std::string("no ") + name + " in the database");
  if (omega.empty() || !(w >= omega.front() && w <= omega.back()))
    bem_detail::fail(source, "omega = " + std::to_string(w) +
                                 " rad/s is outside the database's range [" +
                                 std::to_string(omega.empty() ? 0.0 : omega.front()) + ", " +
                                 std::to_string(omega.empty() ? 0.0 : omega.back()) + "] rad/s");
  std::size_t ih = 0;
  for (std::size_t i = 1; i < headings.size() && i < x.size(); ++i) {
    auto dist = [&](double h) {
      return std::abs(std::remainder(h - heading, 2.0 * std::numbers::pi));
    };
    if (dist(headings[i]) < dist(headings[ih])) ih = i;
  }
  const auto& row = x[ih];
  if (row.size() != omega.size()) bem_detail::fail(source, std::string("bad ") + name + " size");
  const auto hi =
      static_cast<std::size_t>(std::upper_bound(omega.begin(), omega.end(), w) - omega.begin());
  if (hi >= omega.size()) return row.back();
  const std::size_t lo = hi - 1;
  const double f = (w - omega[lo]) / (omega[hi] - omega[lo]);
  const double m = (1.0 - f) * std::abs(row[lo]) + f * std::abs(row[hi]);
  const double p0 = std::arg(row[lo]);
  double p1 = std::arg(row[hi]);
  p1 = p0 + std::remainder(p1 - p0, 2.0 * std::numbers::pi);
  return std::polar(m, (1.0 - f) * p0 + f * p1);
}

HeaveDatabase HeaveDatabase::rescaled(double new_rho, double new_g) const {
  HeaveDatabase d = *this;
  const double sr = new_rho / rho, sx = new_rho * new_g / (rho * g);
  for (double& v : d.added_mass) v *= sr;
  for (double& v : d.damping) v *= sr;
  for (double& v : d.irf_k) v *= sr;
  d.added_mass_inf *= sr;
  d.stiffness *= sx;
  for (auto* x : {&d.excitation, &d.froude_krylov, &d.diffraction})
    for (auto& row : *x)
      for (auto& v : row) v *= sx;
  d.rho = new_rho;
  d.g = new_g;
  return d;
}

}  // namespace wavebuoy
