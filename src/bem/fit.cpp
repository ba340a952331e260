// docs/model.md §14.3: the state-space identification of K(t): Kung's Hankel-SVD realisation
// (ERA) for the poles, linear least squares for the residues.
#include <Eigen/Dense>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>

#include "bem_detail.hpp"

namespace wavebuoy {
namespace {

struct Pole {
  double sigma, omega;
};

// K on a uniform grid (the database's when it is uniform, else resampled linearly).
void uniform_kernel(const HeaveDatabase& db, std::vector<double>& t, std::vector<double>& k) {
  t = db.irf_t;
  k = db.irf_k;
  if (t.empty()) {
    t = bem_detail::default_irf_grid(db.omega, db.damping);
    k = bem_detail::kernel_from_damping(db.omega, db.damping, t);
  }
  if (t.size() != k.size() || t.size() < 8)
    bem_detail::fail(db.source, "radiation impulse response: fewer than 8 samples");
  const std::size_t n = t.size();
  const double dt = (t.back() - t.front()) / static_cast<double>(n - 1);
  bool uniform = dt > 0.0;
  for (std::size_t i = 0; i < n && uniform; ++i)
    uniform = std::abs(t[i] - (t.front() + static_cast<double>(i) * dt)) <= 1e-6 * dt;
  if (!uniform) {
    std::vector<double> tu(n), ku(n);
    std::size_t j = 0;
    for (std::size_t i = 0; i < n; ++i) {
      tu[i] = t.front() + static_cast<double>(i) * dt;
      while (j + 2 < n && t[j + 1] < tu[i]) ++j;
      const double f = (tu[i] - t[j]) / (t[j + 1] - t[j]);
      ku[i] = (1.0 - f) * k[j] + f * k[j + 1];
    }
    t = std::move(tu);
    k = std::move(ku);
  }
}

RadiationModel residues(const std::vector<Pole>& poles, const std::vector<double>& t,
                        const std::vector<double>& k) {
  std::size_t cols = 0;
  for (const Pole& p : poles) cols += p.omega > 0.0 ? 2 : 1;
  Eigen::MatrixXd phi(static_cast<Eigen::Index>(t.size()), static_cast<Eigen::Index>(cols));
  Eigen::VectorXd rhs(static_cast<Eigen::Index>(t.size()));
  for (std::size_t i = 0; i < t.size(); ++i) {
    Eigen::Index c = 0;
    const auto r = static_cast<Eigen::Index>(i);
    for (const Pole& p : poles) {
      const double e = std::exp(p.sigma * t[i]);
      if (p.omega > 0.0) {
        phi(r, c++) = e * std::cos(p.omega * t[i]);
        phi(r, c++) = e * std::sin(p.omega * t[i]);
      } else {
        phi(r, c++) = e;
      }
    }
    rhs(r) = k[i];
  }
  const Eigen::VectorXd x = phi.colPivHouseholderQr().solve(rhs);
  RadiationModel m;
  Eigen::Index c = 0;
  for (const Pole& p : poles) {
    RadiationMode mode;
    mode.sigma = p.sigma;
    mode.omega = p.omega;
    mode.c1 = x(c++);
    if (p.omega > 0.0) mode.c2 = x(c++);
    m.modes.push_back(mode);
  }
  return m;
}

}  // namespace

void frequency_errors(const HeaveDatabase& db, const RadiationModel& model, double& damping_error,
                      double& added_mass_error) {
  double bmax = 0.0, eb = 0.0, ea = 0.0;
  for (std::size_t i = 0; i < db.omega.size(); ++i) {
    bmax = std::max(bmax, std::abs(db.damping[i]));
    eb = std::max(eb, std::abs(model.damping(db.omega[i]) - db.damping[i]));
    ea = std::max(ea, std::abs(model.added_mass(db.omega[i]) - db.added_mass[i]));
  }
  damping_error = bmax > 0.0 ? eb / bmax : eb;
  added_mass_error = std::abs(db.added_mass_inf) > 0.0 ? ea / std::abs(db.added_mass_inf) : ea;
}

namespace {

// min over omega of B_fit(omega) / max B on [0, 4 omega_max] (2001 points) and the database's
// grid: B_fit < 0 somewhere means the realisation feeds energy into the body.
double min_damping_relative(const HeaveDatabase& db, const RadiationModel& model) {
  double bmax = 0.0;
  for (double b : db.damping) bmax = std::max(bmax, b);
  double lo = std::numeric_limits<double>::infinity();
  const double top = 4.0 * db.omega.back();
  for (int i = 0; i <= 2000; ++i) lo = std::min(lo, model.damping(top * i / 2000.0));
  for (double w : db.omega) lo = std::min(lo, model.damping(w));
  return bmax > 0.0 ? lo / bmax : lo;
}

bool finite_model(const RadiationModel& m) {
  for (const RadiationMode& x : m.modes)
    if (!std::isfinite(x.sigma) || !std::isfinite(x.omega) || !std::isfinite(x.c1) ||
        !std::isfinite(x.c2))
      return false;
  return std::isfinite(m.added_mass_inf);
}

}  // namespace

RadiationFit fit_radiation(const HeaveDatabase& db, const RadiationFitOptions& options) {
  // docs/model.md §14.5: the input is checked as a database is on reading (a hand-built one
  // too); then K(t) from B is bounded in work.
  bem_detail::check_arrays(db, nullptr);
  if (db.irf_k.empty()) bem_detail::check_kernel_work(db);
  if (!(options.max_kernel_error >= 0.0) || !(options.min_r2 <= 1.0) || options.max_order == 0)
    bem_detail::fail(db.source, "radiation fit: criteria out of range");
  std::vector<double> t, k;
  uniform_kernel(db, t, k);
  for (double v : k)
    if (!std::isfinite(v))
      bem_detail::fail(db.source, "radiation impulse response K(t): not finite");
  const std::size_t n = t.size();
  const double dt = t[1] - t[0];
  // Decimate to at most 400 samples for the Hankel matrix (its SVD is O(n^3)); the residues use
  // every sample.
  const std::size_t stride = std::max<std::size_t>(1, (n + 399) / 400);
  std::vector<double> h;
  for (std::size_t i = 0; i < n; i += stride) h.push_back(k[i]);
  const double dth = dt * static_cast<double>(stride);
  const std::size_t m = h.size();
  const std::size_t rows = (m + 1) / 2, cols = m + 1 - rows;
  Eigen::MatrixXd hankel(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  for (std::size_t i = 0; i < rows; ++i)
    for (std::size_t j = 0; j < cols; ++j)
      hankel(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = h[i + j];
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(hankel, Eigen::ComputeThinU);
  const Eigen::MatrixXd& u = svd.matrixU();
  double kmax = 0.0, kmean = 0.0;
  for (double v : k) {
    kmax = std::max(kmax, std::abs(v));
    kmean += v;
  }
  kmean /= static_cast<double>(n);
  double ss_tot = 0.0;
  for (double v : k) ss_tot += (v - kmean) * (v - kmean);

  // The residues' least squares on at most BemLimits::fit_samples samples (every sample of the
  // real files: 479 to 1001); the errors and R^2 below use every sample.
  std::vector<double> t_res, k_res;
  const std::size_t res_stride = (n + BemLimits::fit_samples - 1) / BemLimits::fit_samples;
  for (std::size_t i = 0; i < n; i += res_stride) {
    t_res.push_back(t[i]);
    k_res.push_back(k[i]);
  }
  RadiationFit best;
  bool have_best = false, have_met = false;
  RadiationFit chosen;
  const std::size_t max_r =
      std::min<std::size_t>({options.max_order, rows - 1, static_cast<std::size_t>(u.cols())});
  for (std::size_t r = 1; r <= max_r; ++r) {
    const auto ri = static_cast<Eigen::Index>(r);
    const auto up = u.topLeftCorner(static_cast<Eigen::Index>(rows - 1), ri);
    const auto down = u.block(1, 0, static_cast<Eigen::Index>(rows - 1), ri);
    const Eigen::MatrixXd a = up.colPivHouseholderQr().solve(Eigen::MatrixXd(down));
    const Eigen::EigenSolver<Eigen::MatrixXd> es(a, false);
    std::vector<Pole> poles;
    for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) {
      const std::complex<double> z = es.eigenvalues()(i);
      if (std::abs(z) == 0.0) continue;
      const bool real = std::abs(z.imag()) <= 1e-12 * std::abs(z);
      if (real && z.real() <= 0.0) continue;  // no continuous-time counterpart
      if (!real && z.imag() < 0.0) continue;  // one of each conjugate pair
      const std::complex<double> p = std::log(z) / dth;
      double sigma = p.real();
      // An unstable pole is reflected into the left half-plane (the same |K| envelope shape).
      if (sigma >= 0.0) sigma = -std::max(sigma, 1e-6 / dth);
      poles.push_back({sigma, real ? 0.0 : p.imag()});
    }
    std::sort(poles.begin(), poles.end(), [](const Pole& x, const Pole& y) {
      return x.omega != y.omega ? x.omega < y.omega : x.sigma < y.sigma;
    });
    if (poles.empty()) continue;
    RadiationFit f;
    f.model = residues(poles, t_res, k_res);
    f.model.added_mass_inf = db.added_mass_inf;
    double ss_res = 0.0, emax = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double e = f.model.kernel(t[i]) - k[i];
      ss_res += e * e;
      emax = std::max(emax, std::abs(e));
    }
    f.order = f.model.order();
    f.r2 = ss_tot > 0.0 ? 1.0 - ss_res / ss_tot : 1.0;
    f.max_kernel_error = emax;
    f.max_kernel_relative = kmax > 0.0 ? emax / kmax : emax;
    // A realisation that is not finite or not dissipative is never chosen.
    if (!finite_model(f.model) || !std::isfinite(f.r2) || !std::isfinite(emax)) continue;
    f.min_damping_relative = min_damping_relative(db, f.model);
    const bool passive = f.min_damping_relative >= -BemLimits::negative_damping;
    f.met = passive && f.max_kernel_relative <= options.max_kernel_error && f.r2 >= options.min_r2;
    RadiationFitCandidate c{f.order, f.r2, f.max_kernel_relative, f.met};
    c.min_damping_relative = f.min_damping_relative;
    best.candidates.push_back(c);
    if (!passive) continue;
    if (f.met && !have_met) {
      chosen = f;
      have_met = true;
    }
    if (!have_best || f.max_kernel_relative < best.max_kernel_relative) {
      auto cands = std::move(best.candidates);
      best = f;
      best.candidates = std::move(cands);
      have_best = true;
    }
  }
  if (!have_best)
    bem_detail::fail(db.source,
                     "radiation fit: no finite, stable and dissipative realisation of K(t) up to "
                     "order " +
                         std::to_string(max_r) + " (B_fit(omega) >= -" +
                         std::to_string(BemLimits::negative_damping) +
                         " max B): the database's K(t) is not that of a radiating body");
  RadiationFit out = have_met ? chosen : best;
  out.candidates = std::move(best.candidates);
  out.method = "Hankel-SVD realisation (Kung / ERA) of K(kdt), dt = " + std::to_string(dth) +
               " s, " + std::to_string(m) + " samples; residues by least squares on " +
               std::to_string(t_res.size()) + " samples";
  frequency_errors(db, out.model, out.damping_error, out.added_mass_error);
  if (!std::isfinite(out.damping_error) || !std::isfinite(out.added_mass_error))
    bem_detail::fail(db.source, "radiation fit: the fitted A(omega), B(omega) are not finite");
  return out;
}

}  // namespace wavebuoy
