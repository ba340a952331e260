// Environmental contours (docs/model.md §19.1), after MHKiT's wave.contours: the PCA contour of
// Eckert-Gallup et al. (2016) and the I-FORM (Rosenblatt) contour of a Weibull Hm0 and a
// lognormal Te | Hm0.
#include "wavebuoy/stats/contour.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <boost/math/distributions/inverse_gaussian.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/weibull.hpp>
#include <boost/math/tools/minima.hpp>
#include <cmath>
#include <numbers>
#include <numeric>

#include "stats_detail.hpp"
#include "wavebuoy/stats/extremes.hpp"

namespace wavebuoy::stats {

namespace {

using detail::bad_input;
constexpr const char* kWhat = "environmental_contour";

// MHKiT's _iso_prob_and_quantile: p = sea-state duration / return period (a year of 365 days),
// the circle of radius Phi^-1(1 - p) at angles linspace(0, 2 pi, points), and the normal cdf of
// its coordinates.
struct IsoProbability {
  double p = 0.0, radius = 0.0;
  std::vector<double> x_quantile, y_quantile;
};

IsoProbability iso_probability(const ContourOptions& o) {
  IsoProbability iso;
  const double dt_years = o.sea_state_s / (3600.0 * 24.0 * 365.0);
  iso.p = 1.0 / (o.return_period_years / dt_years);
  const boost::math::normal_distribution<double> unit;
  iso.radius = boost::math::quantile(unit, 1.0 - iso.p);
  const std::vector<double> angle = detail::linspace(0.0, 2.0 * std::numbers::pi, o.points);
  for (const double a : angle) {
    iso.x_quantile.push_back(boost::math::cdf(unit, iso.radius * std::cos(a)));
    iso.y_quantile.push_back(boost::math::cdf(unit, iso.radius * std::sin(a)));
  }
  return iso;
}

// The sigma polynomial of the PCA (step 5): minimise the mean squared error of
// sig[0] x^2 + sig[1] x + sig[2] against the bins' standard deviations subject to sig[2] >= 0 and
// sig[2] - sig[1]^2 / (4 sig[0]) >= 0 (MHKiT: scipy's SLSQP from 0.1, 0.1, 0.1). The problem is
// a convex quadratic on a small feasible set, solved exactly by its active sets: (A) the
// unconstrained least squares; (B) sig[2] = 0 with sig[0] < 0; (C) a double root,
// sig = a (x - x0)^2 with a > 0 (the second constraint active: for each x0 the best a is linear,
// x0 by a grid over 5 spans of the bins and Brent's method around the best node). The feasible
// candidate of least error wins.
std::vector<double> fit_sigma_polynomial(const std::vector<double>& x,
                                         const std::vector<double>& s) {
  const auto mse = [&](const std::vector<double>& p) {
    double e = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double r = (p[0] * x[i] + p[1]) * x[i] + p[2] - s[i];
      e += r * r;
    }
    return e / static_cast<double>(x.size());
  };
  const auto feasible = [](const std::vector<double>& p) {
    if (!(p[2] >= 0.0) || p[0] == 0.0) return false;
    return p[0] < 0.0 || p[2] - p[1] * p[1] / (4.0 * p[0]) >= -1e-15 * std::max(1.0, p[2]);
  };
  const auto least_squares = [&](int columns) {
    Eigen::MatrixXd a(static_cast<Eigen::Index>(x.size()), columns);
    Eigen::VectorXd b(static_cast<Eigen::Index>(x.size()));
    for (std::size_t i = 0; i < x.size(); ++i) {
      const auto r = static_cast<Eigen::Index>(i);
      a(r, 0) = x[i] * x[i];
      a(r, 1) = x[i];
      if (columns == 3) a(r, 2) = 1.0;
      b(r) = s[i];
    }
    const Eigen::VectorXd p = a.colPivHouseholderQr().solve(b);
    return std::vector<double>{p(0), p(1), columns == 3 ? p(2) : 0.0};
  };
  std::vector<std::vector<double>> candidates{least_squares(3), least_squares(2)};
  // (C) the double root
  const auto best_a = [&](double x0) {
    double su = 0.0, uu = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double u = (x[i] - x0) * (x[i] - x0);
      su += s[i] * u;
      uu += u * u;
    }
    return uu > 0.0 ? std::max(0.0, su / uu) : 0.0;
  };
  const auto error_at = [&](double x0) {
    const double a = best_a(x0);
    return mse({a, -2.0 * a * x0, a * x0 * x0});
  };
  const auto [lo_it, hi_it] = std::minmax_element(x.begin(), x.end());
  const double span = std::max(*hi_it - *lo_it, 1e-12);
  const double g_lo = *lo_it - 5.0 * span, g_hi = *hi_it + 5.0 * span;
  constexpr int nodes = 2200;
  const double h = (g_hi - g_lo) / nodes;
  int best_k = 0;
  double best_e = HUGE_VAL;
  for (int k = 0; k <= nodes; ++k) {
    const double e = error_at(g_lo + h * k);
    if (e < best_e) {
      best_e = e;
      best_k = k;
    }
  }
  std::uintmax_t iters = 200;
  const auto r = boost::math::tools::brent_find_minima(
      error_at, g_lo + h * (best_k - 1), g_lo + h * (best_k + 1),
      std::numeric_limits<double>::digits / 2, iters);
  const double x0 = r.first, a = best_a(x0);
  if (a > 0.0) candidates.push_back({a, -2.0 * a * x0, a * x0 * x0});
  std::vector<double> best;
  double best_value = HUGE_VAL;
  for (const auto& c : candidates) {
    if (!feasible(c)) continue;
    const double v = mse(c);
    if (v < best_value) {
      best_value = v;
      best = c;
    }
  }
  if (best.empty()) {
    detail::fit_failed(kWhat, "no standard-deviation polynomial of the PCA meets its constraints");
  }
  return best;
}

PcaFit pca_fit(std::span<const double> hm0, std::span<const double> te, std::size_t bin_size_in) {
  const std::size_t n = hm0.size();
  // Step 0: the principal axes of the centred data (sklearn's PCA components_, rows ordered by
  // decreasing variance), then abs() and the sign of [1][1] flipped (MHKiT's convention).
  const double m1 = detail::mean(hm0), m2 = detail::mean(te);
  double c11 = 0.0, c12 = 0.0, c22 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = hm0[i] - m1, b = te[i] - m2;
    c11 += a * a;
    c12 += a * b;
    c22 += b * b;
  }
  Eigen::Matrix2d cov;
  cov << c11, c12, c12, c22;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  // eigenvalues ascending: component 0 is the eigenvector of the larger one
  double pa[2][2] = {{std::abs(eig.eigenvectors()(0, 1)), std::abs(eig.eigenvectors()(1, 1))},
                     {std::abs(eig.eigenvectors()(0, 0)), std::abs(eig.eigenvectors()(1, 0))}};
  pa[1][1] = -pa[1][1];
  // Step 1: rotate ([x1 x2] . principal_axes) and shift component 2 to positive values.
  std::vector<double> c1(n), c2(n);
  for (std::size_t i = 0; i < n; ++i) {
    c1[i] = hm0[i] * pa[0][0] + te[i] * pa[1][0];
    c2[i] = hm0[i] * pa[0][1] + te[i] * pa[1][1];
  }
  const double shift = std::abs(*std::min_element(c2.begin(), c2.end())) + 0.1;
  for (double& v : c2) v += shift;
  // Step 2: sort by component 1 (stable) and fit it with an inverse Gaussian, loc = 0: scipy's
  // closed-form MLE, mean = mean(x), scale = n / sum(1/x - 1/mean), mu = mean / scale.
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return c1[a] < c1[b]; });
  std::vector<double> x1(n), x2(n);
  for (std::size_t i = 0; i < n; ++i) {
    x1[i] = c1[order[i]];
    x2[i] = c2[order[i]];
  }
  if (!(x1.front() > 0.0)) {
    bad_input(kWhat,
              "the first principal component is not positive everywhere: no inverse "
              "Gaussian fit (are Hm0 and Te positive?)");
  }
  const double ig_mean = detail::mean(x1);
  double inv_sum = 0.0;
  for (const double v : x1) inv_sum += 1.0 / v - 1.0 / ig_mean;
  const double ig_scale = static_cast<double>(n) / inv_sum;
  const double ig_mu = ig_mean / ig_scale;
  if (!(ig_scale > 0.0) || !std::isfinite(ig_scale)) {
    detail::fit_failed(kWhat,
                       "the inverse Gaussian fit of the first component has no positive "
                       "scale (the component is constant?)");
  }
  // Step 3: bins of bin_size sorted points (at most N / 4 each: at least 4 bins), the remainder
  // as a last bin (dropped when empty); the means of both components and the std of the second.
  std::size_t bin_size = bin_size_in;
  const auto min4 = static_cast<std::size_t>(std::floor(static_cast<double>(n) * 0.25));
  if (bin_size > min4) bin_size = min4;
  if (bin_size == 0) bad_input(kWhat, "too few points for 4 PCA bins");
  std::vector<double> x1_means, x2_means, x2_sigmas;
  for (std::size_t start = 0; start < n; start += bin_size) {
    const std::size_t end = std::min(n, start + bin_size);
    const std::span<const double> b1(x1.data() + start, end - start);
    const std::span<const double> b2(x2.data() + start, end - start);
    x1_means.push_back(detail::mean(b1));
    x2_means.push_back(detail::mean(b2));
    x2_sigmas.push_back(detail::std_dev(b2));
  }
  // Step 4: the linear regression of the bins' component-2 means on their component-1 means.
  const double mx = detail::mean(x1_means), my = detail::mean(x2_means);
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t i = 0; i < x1_means.size(); ++i) {
    sxx += (x1_means[i] - mx) * (x1_means[i] - mx);
    sxy += (x1_means[i] - mx) * (x2_means[i] - my);
  }
  const double slope = sxy / sxx, intercept = my - slope * mx;
  // Step 5: the quadratic standard deviation.
  const std::vector<double> sig = fit_sigma_polynomial(x1_means, x2_sigmas);
  PcaFit fit;
  fit.principal_axes = {{{pa[0][0], pa[0][1]}, {pa[1][0], pa[1][1]}}};
  fit.shift = shift;
  fit.invgauss_mu = ig_mu;
  fit.invgauss_scale = ig_scale;
  fit.bin_size = bin_size;
  fit.bin_x1_mean = std::move(x1_means);
  fit.bin_x2_mean = std::move(x2_means);
  fit.bin_x2_std = std::move(x2_sigmas);
  fit.mu_slope = slope;
  fit.mu_intercept = intercept;
  fit.sigma = {sig[0], sig[1], sig[2]};
  return fit;
}

Contour pca_contour(std::span<const double> hm0, std::span<const double> te,
                    const ContourOptions& o, const IsoProbability& iso) {
  const PcaFit f = pca_fit(hm0, te, o.bin_size);
  const auto& pa = f.principal_axes;
  const double shift = f.shift, ig_mu = f.invgauss_mu, ig_scale = f.invgauss_scale;
  const double slope = f.mu_slope, intercept = f.mu_intercept;
  const auto& sig = f.sigma;
  const std::size_t bin_size = f.bin_size;
  const std::vector<double>& x1_means = f.bin_x1_mean;
  // The contour: component 1 from the inverse Gaussian's quantiles, component 2 from the normal
  // of the fitted mean and std at that component 1, rotated back; Hm0 clipped at 0.
  const boost::math::inverse_gaussian_distribution<double> ig(ig_mu * ig_scale, ig_scale);
  Contour out;
  out.method = ContourMethod::pca;
  const double det = pa[0][1] * pa[0][1] + pa[0][0] * pa[0][0];
  for (std::size_t k = 0; k < iso.x_quantile.size(); ++k) {
    const double comp1 = boost::math::quantile(ig, iso.x_quantile[k]);
    const double mu2 = slope * comp1 + intercept;
    const double sigma2 = (sig[0] * comp1 + sig[1]) * comp1 + sig[2];
    if (!(sigma2 > 0.0)) {
      detail::fit_failed(kWhat, fmt::format("the PCA's standard deviation of component 2 is {} "
                                            "at component 1 = {}",
                                            sigma2, comp1));
    }
    const boost::math::normal_distribution<double> nd(mu2, sigma2);
    const double comp2 = boost::math::quantile(nd, iso.y_quantile[k]);
    const double h = (pa[0][0] * comp1 + pa[0][1] * (comp2 - shift)) / det;
    const double t = (pa[0][1] * comp1 - pa[0][0] * (comp2 - shift)) / det;
    out.hm0_m.push_back(std::max(0.0, h));
    out.te_s.push_back(t);
  }
  out.parameters = {{"exceedance_probability", iso.p},
                    {"iso_probability_radius", iso.radius},
                    {"principal_axes_00", pa[0][0]},
                    {"principal_axes_01", pa[0][1]},
                    {"principal_axes_10", pa[1][0]},
                    {"principal_axes_11", pa[1][1]},
                    {"shift", shift},
                    {"invgauss_mu", ig_mu},
                    {"invgauss_loc", 0.0},
                    {"invgauss_scale", ig_scale},
                    {"bin_size", static_cast<double>(bin_size)},
                    {"bins", static_cast<double>(x1_means.size())},
                    {"mu_slope", slope},
                    {"mu_intercept", intercept},
                    {"sigma_x2", sig[0]},
                    {"sigma_x1", sig[1]},
                    {"sigma_x0", sig[2]}};
  return out;
}

// MHKiT's _copula_parameters (min_bin_count 40, first bin up to 1 m, then 0.25 m) and its
// Rosenblatt contour.
Contour iform_contour(std::span<const double> hm0, std::span<const double> te,
                      const IsoProbability& iso) {
  const std::size_t n = hm0.size();
  constexpr std::size_t min_bin_count = 40;
  constexpr double bin_val_size = 0.25;
  double initial_max = 1.0;
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return hm0[a] < hm0[b]; });
  std::vector<double> x1(n), x2(n);
  for (std::size_t i = 0; i < n; ++i) {
    x1[i] = hm0[order[i]];
    x2[i] = te[order[i]];
  }
  if (!(x1.front() > 0.0)) {
    bad_input(kWhat, "the I-FORM contour's Weibull fit needs Hm0 > 0 everywhere");
  }
  const auto count_le = [&](double v) {
    return static_cast<std::size_t>(std::upper_bound(x1.begin(), x1.end(), v) - x1.begin());
  };
  std::vector<std::size_t> ind{count_le(initial_max)};
  while (ind[0] == 0 || ind[0] < min_bin_count) {
    initial_max += bin_val_size;
    ind[0] = count_le(initial_max);
    if (ind[0] >= n && ind[0] < min_bin_count) {
      bad_input(kWhat, fmt::format("{} points: too few for the I-FORM bins ({} per bin)", n,
                                   min_bin_count));
    }
  }
  for (std::size_t i = 1;; ++i) {
    ind.push_back(count_le(initial_max + bin_val_size * static_cast<double>(i)));
    if (ind[i] - ind[i - 1] < min_bin_count) break;
  }
  const WeibullFit w = fit_weibull(x1);
  const auto norm_fit = [&](std::size_t a, std::size_t b) {
    std::vector<double> l;
    for (std::size_t i = a; i < b; ++i) l.push_back(std::log(x2[i]));
    if (l.empty()) bad_input(kWhat, "an empty I-FORM bin");
    return std::pair{detail::mean(l), detail::std_dev(l)};
  };
  const auto mean_of = [&](std::size_t a, std::size_t b) {
    if (b <= a) return std::numeric_limits<double>::quiet_NaN();
    return detail::mean(std::span<const double>(x1.data() + a, b - a));
  };
  const std::size_t num = ind.size();
  if (num < 2) bad_input(kWhat, "too few I-FORM bins");
  std::vector<std::pair<double, double>> cond;
  std::vector<double> hss;
  cond.push_back(norm_fit(0, ind[0]));
  hss.push_back(mean_of(0, ind[0] - 1));  // MHKiT's range(0, ind[0] - 1)
  cond.push_back(norm_fit(0, ind[1]));
  hss.push_back(mean_of(0, ind[1] - 1));
  for (std::size_t i = 2; i < num; ++i) {
    cond.push_back(norm_fit(ind[i - 2], ind[i]));
    hss.push_back(mean_of(ind[i - 2], ind[i]));
  }
  cond.push_back(norm_fit(ind[num - 2], n));
  hss.push_back(mean_of(ind[num - 2], n));
  const auto rows = static_cast<Eigen::Index>(hss.size());
  Eigen::MatrixXd phi_mean(rows, 4), phi_std(rows, 3);
  Eigen::VectorXd mu(rows), sd(rows);
  for (Eigen::Index i = 0; i < rows; ++i) {
    const double h = hss[static_cast<std::size_t>(i)];
    if (!std::isfinite(h)) bad_input(kWhat, "an I-FORM bin has no Hm0 mean (a bin of 1 point)");
    phi_mean.row(i) << 1.0, h, h * h, h * h * h;
    phi_std.row(i) << 1.0, h, h * h;
    mu(i) = cond[static_cast<std::size_t>(i)].first;
    sd(i) = cond[static_cast<std::size_t>(i)].second;
  }
  const Eigen::VectorXd mean_cond = phi_mean.completeOrthogonalDecomposition().solve(mu);
  const Eigen::VectorXd std_cond = phi_std.completeOrthogonalDecomposition().solve(sd);
  const boost::math::weibull_distribution<double> wd(w.c, w.scale);
  const boost::math::normal_distribution<double> unit;
  Contour out;
  out.method = ContourMethod::iform;
  for (std::size_t k = 0; k < iso.x_quantile.size(); ++k) {
    const double h = boost::math::quantile(wd, iso.x_quantile[k]);
    const double lam =
        mean_cond(0) + mean_cond(1) * h + mean_cond(2) * h * h + mean_cond(3) * h * h * h;
    const double sig = std_cond(0) + std_cond(1) * h + std_cond(2) * h * h;
    if (!(sig > 0.0)) {
      detail::fit_failed(kWhat, fmt::format("the I-FORM standard deviation of ln Te is {} at Hm0 "
                                            "= {} m: its quadratic fit extrapolates below 0 (a "
                                            "longer record, or the PCA contour)",
                                            sig, h));
    }
    out.hm0_m.push_back(h);
    out.te_s.push_back(std::exp(lam + sig * boost::math::quantile(unit, iso.y_quantile[k])));
  }
  out.parameters = {{"exceedance_probability", iso.p},
                    {"iso_probability_radius", iso.radius},
                    {"weibull_c", w.c},
                    {"weibull_loc", 0.0},
                    {"weibull_scale", w.scale},
                    {"mean_cond_0", mean_cond(0)},
                    {"mean_cond_1", mean_cond(1)},
                    {"mean_cond_2", mean_cond(2)},
                    {"mean_cond_3", mean_cond(3)},
                    {"std_cond_0", std_cond(0)},
                    {"std_cond_1", std_cond(1)},
                    {"std_cond_2", std_cond(2)},
                    {"bins", static_cast<double>(hss.size())}};
  return out;
}

void check_record(std::span<const double> hm0, std::span<const double> te,
                  const ContourOptions& o) {
  if (hm0.size() != te.size()) {
    bad_input(kWhat, fmt::format("Hm0 has {} values and Te {}", hm0.size(), te.size()));
  }
  if (hm0.size() < 8) {
    bad_input(kWhat, fmt::format("{} sea state(s): at least 8 needed", hm0.size()));
  }
  detail::check_finite(kWhat, "hm0", hm0);
  detail::check_finite(kWhat, "te", te);
  for (std::size_t i = 0; i < hm0.size(); ++i) {
    if (hm0[i] < 0.0) bad_input(kWhat, fmt::format("hm0[{}] = {} m is negative", i, hm0[i]));
    if (!(te[i] > 0.0)) bad_input(kWhat, fmt::format("te[{}] = {} s is not positive", i, te[i]));
  }
  if (!(o.sea_state_s > 0.0) || !std::isfinite(o.sea_state_s)) {
    bad_input(kWhat, fmt::format("the sea-state duration {} s must be positive", o.sea_state_s));
  }
  if (!(o.return_period_years * 3600.0 * 24.0 * 365.0 > o.sea_state_s) ||
      !std::isfinite(o.return_period_years)) {
    bad_input(kWhat, fmt::format("the return period {} years must be longer than one sea state "
                                 "({} s)",
                                 o.return_period_years, o.sea_state_s));
  }
  if (o.points < 2) bad_input(kWhat, fmt::format("{} contour point(s): at least 2", o.points));
  if (o.bin_size == 0) bad_input(kWhat, "the PCA bin size must be at least 1");
}

}  // namespace

std::string_view contour_method_name(ContourMethod method) {
  return method == ContourMethod::pca ? "pca" : "iform";
}

ContourMethod parse_contour_method(std::string_view name) {
  if (name == "pca") return ContourMethod::pca;
  if (name == "iform") return ContourMethod::iform;
  bad_input("contour", fmt::format("unknown method '{}': expected pca or iform", name));
}

double Contour::parameter(std::string_view name) const {
  for (const auto& [k, v] : parameters) {
    if (k == name) return v;
  }
  bad_input("Contour", fmt::format("no parameter '{}'", name));
}

Contour environmental_contour(std::span<const double> hm0, std::span<const double> te,
                              const ContourOptions& o) {
  check_record(hm0, te, o);
  const IsoProbability iso = iso_probability(o);
  return o.method == ContourMethod::pca ? pca_contour(hm0, te, o, iso)
                                        : iform_contour(hm0, te, iso);
}

PcaFit principal_component_analysis(std::span<const double> hm0, std::span<const double> te,
                                    std::size_t bin_size) {
  ContourOptions o;
  o.bin_size = bin_size;
  check_record(hm0, te, o);
  return pca_fit(hm0, te, bin_size);
}

std::vector<SeaState> sample_contour(const Contour& contour, std::size_t n) {
  const auto& h = contour.hm0_m;
  const auto& t = contour.te_s;
  if (n == 0) bad_input("sample_contour", "the number of sea states must be at least 1");
  if (h.size() < 2 || h.size() != t.size()) {
    bad_input("sample_contour", fmt::format("the contour has {} point(s): at least 2", h.size()));
  }
  const auto [h_lo, h_hi] = std::minmax_element(h.begin(), h.end());
  const auto [t_lo, t_hi] = std::minmax_element(t.begin(), t.end());
  const double sh = *h_hi > *h_lo ? *h_hi - *h_lo : 1.0;
  const double st = *t_hi > *t_lo ? *t_hi - *t_lo : 1.0;
  // the closed polyline: the contour's points, then back to the first
  const std::size_t m = h.size();
  std::vector<double> cum{0.0};
  for (std::size_t i = 0; i < m; ++i) {
    const std::size_t j = (i + 1) % m;
    // the part clipped to Hm0 = 0 (PCA) is no sea state to run: it has no length here
    const bool clipped = !(h[i] > 0.0) || !(h[j] > 0.0);
    cum.push_back(cum.back() +
                  (clipped ? 0.0 : std::hypot((h[j] - h[i]) / sh, (t[j] - t[i]) / st)));
  }
  const double total = cum.back();
  std::vector<SeaState> out;
  std::size_t seg = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double s = total * static_cast<double>(k) / static_cast<double>(n);
    while (seg + 1 < m && cum[seg + 1] <= s) ++seg;
    const double len = cum[seg + 1] - cum[seg];
    const double f = len > 0.0 ? (s - cum[seg]) / len : 0.0;
    const std::size_t j = (seg + 1) % m;
    out.push_back({h[seg] + f * (h[j] - h[seg]), t[seg] + f * (t[j] - t[seg])});
  }
  return out;
}

}  // namespace wavebuoy::stats
