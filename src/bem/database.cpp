// docs/model.md §14: the heave BEM database: dispatch on the file's format, the common
// post-processing (sorting, K(t) from B, A_inf as BEMIO computes it), excitation look-up and
// rescaling.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <numeric>

#include "bem_detail.hpp"

namespace wavebuoy {
namespace bem_detail {

void fail(const std::string& file, const std::string& message) {
  throw ConfigError(SourceLocation{file, 0, 0}, "", message);
}

std::size_t choose_body(HeaveDatabase& db, std::size_t asked, std::size_t count,
                        const std::vector<std::string>& names) {
  auto label = [&](std::size_t b) {
    return b - 1 < names.size() && !names[b - 1].empty()
               ? std::to_string(b) + " '" + names[b - 1] + "'"
               : std::to_string(b);
  };
  std::string list;
  for (std::size_t b = 1; b <= count; ++b) list += (b > 1 ? ", " : "") + label(b);
  if (count == 0) fail(db.source, "no body in the file");
  if (asked > count)
    throw ConfigError(SourceLocation{db.source, 0, 0}, "hydro.bem_body",
                      "hydro.bem_body = " + std::to_string(asked) + ", but the file holds " +
                          std::to_string(count) + (count == 1 ? " body" : " bodies") + " (" + list +
                          "): give hydro.bem_body (wavebuoy hydro --body) from 1 to " +
                          std::to_string(count));
  const std::size_t b = asked == 0 ? 1 : asked;
  db.body = b;
  db.bodies = count;
  db.body_name = b - 1 < names.size() ? names[b - 1] : std::string();
  if (count > 1) {
    db.note += (db.note.empty() ? "" : "; ") + std::string("multi-body file (") +
               std::to_string(count) + " bodies: " + list + "): body " + label(b) + " taken" +
               (asked == 0 ? " (the default; choose another with hydro.bem_body = N)"
                           : " (hydro.bem_body = " + std::to_string(asked) + ")");
  }
  return b;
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

namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

bool finite_c(const std::complex<double>& x) {
  return std::isfinite(x.real()) && std::isfinite(x.imag());
}

}  // namespace

// docs/model.md §14.2, "Checks on reading". `warnings` (if not null) receives the oddities that
// are accepted.
void check_arrays(const HeaveDatabase& db, std::vector<std::string>* warnings) {
  const std::string& f = db.source;
  if (!(std::isfinite(db.rho) && db.rho > 0.0) || !(std::isfinite(db.g) && db.g > 0.0))
    fail(f, "rho = " + num(db.rho) + " kg/m^3, g = " + num(db.g) +
                " m/s^2: both must be positive (a truncated or damaged file?)");
  const std::size_t n = db.omega.size();
  if (db.added_mass.size() != n || db.damping.size() != n)
    fail(f, "omega, A(omega) and B(omega) have different lengths (" + std::to_string(n) + ", " +
                std::to_string(db.added_mass.size()) + ", " + std::to_string(db.damping.size()) +
                ")");
  if (n < BemLimits::min_frequencies)
    fail(f, std::to_string(n) + " frequencies: at least " +
                std::to_string(BemLimits::min_frequencies) +
                " are needed to resolve B(omega) and K(t) (a truncated file?)");
  if (n > BemLimits::max_frequencies)
    fail(f, std::to_string(n) + " frequencies: more than the " +
                std::to_string(BemLimits::max_frequencies) + " accepted");
  for (std::size_t i = 0; i < n; ++i) {
    const double w = db.omega[i];
    if (!(std::isfinite(w) && w > 0.0))
      fail(f,
           "omega[" + std::to_string(i) + "] = " + num(w) + " rad/s: must be finite and positive");
    if (w > BemLimits::max_omega)
      fail(f, "omega = " + num(w) + " rad/s (period " + num(2.0 * std::numbers::pi / w) +
                  " s) is above " + num(BemLimits::max_omega) + " rad/s: not a wave frequency");
    if (i > 0 && !(w > db.omega[i - 1]))
      fail(f, "omega is not increasing: " + num(db.omega[i - 1]) + " then " + num(w) + " rad/s");
    if (!std::isfinite(db.added_mass[i]) || !std::isfinite(db.damping[i]))
      fail(f, "A = " + num(db.added_mass[i]) + " kg, B = " + num(db.damping[i]) +
                  " kg/s at omega = " + num(w) + " rad/s: must be finite");
  }
  // B: dissipative (B >= 0), up to the irregular-frequency wiggles of a panel method.
  double bmax = 0.0, bmin = 0.0, w_bmin = 0.0, amax = 0.0;
  std::size_t negatives = 0;
  for (std::size_t i = 0; i < n; ++i) {
    bmax = std::max(bmax, db.damping[i]);
    amax = std::max(amax, std::abs(db.added_mass[i]));
    if (db.damping[i] < 0.0) ++negatives;
    if (db.damping[i] < bmin) {
      bmin = db.damping[i];
      w_bmin = db.omega[i];
    }
  }
  if (!(bmax > 0.0)) fail(f, "B(omega) is nowhere positive: no radiation damping");
  if (bmin < -BemLimits::negative_damping * bmax)
    fail(f, "B(omega) = " + num(bmin) + " kg/s at omega = " + num(w_bmin) + " rad/s is " +
                num(-100.0 * bmin / bmax) + " % of max B = " + num(bmax) +
                " kg/s below zero (accepted: " + num(100.0 * BemLimits::negative_damping) +
                " %): a negative radiation damping feeds energy into the body");
  if (negatives > 0 && warnings)
    warnings->push_back("B(omega) < 0 at " + std::to_string(negatives) + " frequencies (min " +
                        num(bmin) + " kg/s = " + num(100.0 * bmin / bmax) +
                        " % of max B, at omega = " + num(w_bmin) +
                        " rad/s): irregular frequencies of the BEM run?");
  if (db.damping.back() > BemLimits::damping_at_omega_max * bmax)
    fail(f, "B(omega_max = " + num(db.omega.back()) + " rad/s) = " + num(db.damping.back()) +
                " kg/s is still " + num(100.0 * db.damping.back() / bmax) +
                " % of max B: the frequency range stops before B has decayed past its peak "
                "(more than " +
                num(100.0 * BemLimits::damping_at_omega_max) + " % is refused; a truncated file?)");
  // K(t).
  if (db.irf_t.size() != db.irf_k.size())
    fail(f, "K(t): " + std::to_string(db.irf_t.size()) + " times but " +
                std::to_string(db.irf_k.size()) + " values");
  if (db.irf_t.size() > BemLimits::max_kernel_samples)
    fail(f, "K(t): " + std::to_string(db.irf_t.size()) + " samples, more than the " +
                std::to_string(BemLimits::max_kernel_samples) + " accepted");
  for (std::size_t i = 0; i < db.irf_t.size(); ++i) {
    if (!std::isfinite(db.irf_t[i]) || !std::isfinite(db.irf_k[i]))
      fail(f, "K(t = " + num(db.irf_t[i]) + " s) = " + num(db.irf_k[i]) +
                  " N/m: times and values must be finite");
    if (i == 0 && db.irf_t[0] < 0.0) fail(f, "K(t): t starts below 0 (" + num(db.irf_t[0]) + " s)");
    if (i > 0 && !(db.irf_t[i] > db.irf_t[i - 1]))
      fail(f, "K(t): t is not increasing (" + num(db.irf_t[i - 1]) + " then " + num(db.irf_t[i]) +
                  " s)");
  }
  if (!db.irf_k.empty()) {
    // K(t) = 2/pi int B cos(omega t) d omega: K(0) = 2/pi int B d omega, and |K(t)| <= 2/pi int
    // |B| d omega, which the tolerated negative B keeps below 2 K(0). K(0) of the file against
    // the B of the file (trapezoid; K from B agrees exactly, BEMIO's K(0) of sphere.h5 to 2e-6,
    // Hulme's with its tail to 1.1 %).
    double integral = 0.0, kmax = 0.0;
    for (std::size_t i = 0; i + 1 < n; ++i)
      integral += 0.5 * (db.omega[i + 1] - db.omega[i]) * (db.damping[i] + db.damping[i + 1]);
    const double k_b = 2.0 / std::numbers::pi * integral, k0 = db.irf_k.front();
    for (double k : db.irf_k) kmax = std::max(kmax, std::abs(k));
    if (!(k0 > 0.0))
      fail(f, "K(0) = " + num(k0) +
                  " N/m: must be positive (K(0) = 2/pi int B d omega of a dissipative body)");
    if (!(k0 >= 0.5 * k_b && k0 <= 2.0 * k_b))
      fail(f, "K(0) = " + num(k0) + " N/m, but 2/pi int B d omega = " + num(k_b) +
                  " N/m: K(t) and B(omega) are not one body's (accepted: a factor 2)");
    if (kmax > 2.0 * k0)
      fail(f, "max |K(t)| = " + num(kmax) + " N/m is more than twice K(0) = " + num(k0) +
                  " N/m: not the impulse response of a radiating body");
  }
  // A_inf: the kinetic energy of the fluid, positive; of the order of A(omega).
  {
    const double ai = db.added_mass_inf;
    if (!(std::isfinite(ai) && ai > 0.0))
      fail(f, "A_inf = " + num(ai) + " kg: must be finite and positive");
    if (ai > BemLimits::added_mass_inf_factor * amax)
      fail(f, "A_inf = " + num(ai) + " kg is more than " + num(BemLimits::added_mass_inf_factor) +
                  " times max |A(omega)| = " + num(amax) + " kg");
  }
  if (!std::isnan(db.stiffness) && !(std::isfinite(db.stiffness) && db.stiffness > 0.0))
    fail(f, "C33 = " + num(db.stiffness) +
                " N/m: the heave stiffness rho g A_wp of a floating body must be positive");
  if (!std::isnan(db.volume) && !(std::isfinite(db.volume) && db.volume > 0.0))
    fail(f, "displaced volume = " + num(db.volume) + " m^3: must be positive");
  for (const auto* x : {&db.excitation, &db.froude_krylov, &db.diffraction}) {
    const char* name = x == &db.excitation      ? "excitation"
                       : x == &db.froude_krylov ? "Froude-Krylov excitation"
                                                : "scattering excitation";
    for (const auto& row : *x) {
      if (row.size() != n) fail(f, std::string(name) + ": not one value per frequency");
      for (std::size_t i = 0; i < n; ++i)
        if (!finite_c(row[i]))
          fail(f, std::string(name) + " at omega = " + num(db.omega[i]) + " rad/s is not finite");
    }
  }
  if (!db.excitation.empty() && db.headings.size() != db.excitation.size())
    fail(f, "excitation: " + std::to_string(db.excitation.size()) + " headings but " +
                std::to_string(db.headings.size()) + " heading values");
  for (double h : db.headings)
    if (!std::isfinite(h)) fail(f, "a wave heading is not finite");
}

void check_kernel_work(const HeaveDatabase& db) {
  const std::size_t m = db.omega.size();
  if (m < 2) return;
  double dw_max = 0.0;
  for (std::size_t i = 0; i + 1 < m; ++i) dw_max = std::max(dw_max, db.omega[i + 1] - db.omega[i]);
  const double dt = std::numbers::pi / (8.0 * db.omega.back());
  const double t_alias = std::min(100.0, std::numbers::pi / dw_max);
  const double samples = t_alias / dt + 1.0, work = samples * static_cast<double>(m);
  if (!(samples <= static_cast<double>(BemLimits::max_kernel_samples)))
    fail(db.source, "K(t) from B(omega) on this frequency grid (" + std::to_string(m) +
                        " frequencies up to " + num(db.omega.back()) + " rad/s, spaced up to " +
                        num(dw_max) + " rad/s) needs up to " + num(samples) +
                        " time samples, more than the " +
                        std::to_string(BemLimits::max_kernel_samples) + " accepted");
  if (!(work <= BemLimits::max_kernel_work))
    fail(db.source, "K(t) from B(omega) on this frequency grid (" + std::to_string(m) +
                        " frequencies up to " + num(db.omega.back()) + " rad/s) needs " +
                        num(work) + " operations, above the budget of " +
                        num(BemLimits::max_kernel_work));
}

void finish(HeaveDatabase& db) {
  const std::size_t n = db.omega.size();
  if (!(std::isfinite(db.rho) && db.rho > 0.0) || !(std::isfinite(db.g) && db.g > 0.0))
    fail(db.source, "rho = " + num(db.rho) + " kg/m^3, g = " + num(db.g) +
                        " m/s^2: both must be positive (a truncated or damaged file?)");
  std::vector<std::size_t> idx;
  // omega = 0 and omega = inf are the limits (A(0), A_inf), not kept in the arrays; a NaN or
  // negative frequency is an error. A frequency where both A and B are NaN is one where the BEM
  // solve failed (Capytaine writes NaN there): dropped, with a note. Any other non-finite value
  // is refused by check_arrays.
  std::size_t dropped = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double w = db.omega[i];
    if (std::isnan(w) || w < 0.0)
      fail(db.source, "frequency " + num(w) + " rad/s: must be a positive number");
    if (w == 0.0 || std::isinf(w)) continue;
    if (i < db.added_mass.size() && i < db.damping.size() && std::isnan(db.added_mass[i]) &&
        std::isnan(db.damping[i])) {
      ++dropped;
      continue;
    }
    idx.push_back(i);
  }
  if (dropped > 0)
    db.note += (db.note.empty() ? "" : "; ") + std::to_string(dropped) +
               " frequencies without A, B (NaN: failed BEM solves) dropped";
  std::stable_sort(idx.begin(), idx.end(),
                   [&](std::size_t a, std::size_t b) { return db.omega[a] < db.omega[b]; });
  for (std::size_t i = 0; i + 1 < idx.size(); ++i)
    if (db.omega[idx[i + 1]] == db.omega[idx[i]])
      fail(db.source, "frequency " + num(db.omega[idx[i]]) + " rad/s appears twice");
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
  // The checks that K(t) and A_inf need before they are computed.
  const std::size_t m = db.omega.size();
  if (m < BemLimits::min_frequencies || m > BemLimits::max_frequencies ||
      db.added_mass.size() != m || db.damping.size() != m || db.omega.back() > BemLimits::max_omega)
    check_arrays(db, nullptr);  // throws the message
  for (std::size_t i = 0; i < m; ++i)
    if (!std::isfinite(db.added_mass[i]) || !std::isfinite(db.damping[i]))
      check_arrays(db, nullptr);
  if (db.irf_k.empty()) {
    check_kernel_work(db);
    db.irf_t = default_irf_grid(db.omega, db.damping);
    db.irf_k = kernel_from_damping(db.omega, db.damping, db.irf_t);
    db.irf_computed = true;
  }
  if (!std::isfinite(db.added_mass_inf)) {
    if (!std::isnan(db.added_mass_inf))
      fail(db.source, "A_inf = " + num(db.added_mass_inf) + " kg: must be finite and positive");
    db.added_mass_inf = infinite_frequency_added_mass(db);
    db.added_mass_inf_computed = true;
  }
  check_arrays(db, &db.warnings);
}

}  // namespace bem_detail

void check_database(HeaveDatabase& db) {
  std::vector<std::string> w;
  bem_detail::check_arrays(db, &w);
  for (auto& x : w)
    if (std::find(db.warnings.begin(), db.warnings.end(), x) == db.warnings.end())
      db.warnings.push_back(std::move(x));
}

HeaveDatabase read_bem_file(const std::string& path, std::size_t body) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) bem_detail::fail(path, "cannot open: no such file");
  if (fs::is_directory(path, ec)) bem_detail::fail(path, "is a directory, not a BEM database");
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".h5" || ext == ".hdf5") return bem_detail::read_h5(path, body);
  if (ext == ".nc") return bem_detail::read_nc(path, body);
  if (ext == ".out") return bem_detail::read_wamit(path, body);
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
