// Helpers of the statistics (stats_detail.hpp).
#include <fmt/format.h>
#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "stats_detail.hpp"
#include "wavebuoy/errors.hpp"

namespace wavebuoy::stats::detail {

void bad_input(const char* what, const std::string& message) {
  throw ConfigError(SourceLocation{what}, "", message);
}

void fit_failed(const char* what, const std::string& message) {
  throw NumericalError(std::numeric_limits<double>::quiet_NaN(),
                       fmt::format("{}: {}", what, message));
}

void check_finite(const char* what, const char* name, std::span<const double> x) {
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) {
      bad_input(what, fmt::format("{}[{}] = {} is not a finite number", name, i, x[i]));
    }
  }
}

double mean(std::span<const double> x) {
  double s = 0.0;
  for (const double v : x) s += v;
  return s / static_cast<double>(x.size());
}

double std_dev(std::span<const double> x) {
  const double m = mean(x);
  double s = 0.0;
  for (const double v : x) s += (v - m) * (v - m);
  return std::sqrt(s / static_cast<double>(x.size()));
}

double bad_point_penalty() {
  return 100.0 * std::log(std::numeric_limits<double>::max());
}

namespace {

struct Objective {
  const std::function<double(const std::vector<double>&)>* f;
};

double call_objective(unsigned n, const double* x, double* /*grad*/, void* data) {
  const auto* o = static_cast<const Objective*>(data);
  const std::vector<double> v(x, x + n);
  const double value = (*o->f)(v);
  return std::isnan(value) ? HUGE_VAL : value;
}

}  // namespace

std::vector<double> minimize_nelder_mead(const std::function<double(const std::vector<double>&)>& f,
                                         std::vector<double> x0, const char* what) {
  const double start = f(x0);
  if (!std::isfinite(start)) {
    fit_failed(what, "the likelihood is not finite at the starting point");
  }
  Objective data{&f};
  for (int pass = 0; pass < 2; ++pass) {
    nlopt::opt opt(nlopt::LN_NELDERMEAD, static_cast<unsigned>(x0.size()));
    std::vector<double> step(x0.size());
    for (std::size_t i = 0; i < x0.size(); ++i) {
      step[i] = x0[i] != 0.0 ? 0.05 * std::abs(x0[i]) : 0.00025;
    }
    opt.set_initial_step(step);
    opt.set_min_objective(call_objective, &data);
    opt.set_xtol_rel(1e-12);
    opt.set_ftol_rel(1e-15);
    opt.set_maxeval(40000);
    double value = 0.0;
    try {
      opt.optimize(x0, value);
    } catch (const nlopt::roundoff_limited&) {
      // the simplex cannot shrink further: x0 holds the best point found
    } catch (const std::exception& e) {
      fit_failed(what, fmt::format("the Nelder-Mead minimisation failed ({})", e.what()));
    }
    if (!std::isfinite(value)) fit_failed(what, "the minimised likelihood is not finite");
  }
  for (const double v : x0) {
    if (!std::isfinite(v)) fit_failed(what, "a fitted parameter is not finite");
  }
  return x0;
}

std::vector<double> scipy_fmin(const std::function<double(const std::vector<double>&)>& f,
                               std::vector<double> x0, const char* what) {
  const std::size_t n = x0.size();
  constexpr double rho = 1.0, chi = 2.0, psi = 0.5, sigma = 0.5, tol = 1e-4;
  const std::size_t maxfun = 200 * n, maxiter = 200 * n;
  std::size_t calls = 0;
  bool exhausted = false;
  const auto call = [&](const std::vector<double>& x) {
    if (calls >= maxfun) {
      exhausted = true;
      return HUGE_VAL;
    }
    ++calls;
    const double v = f(x);
    return std::isnan(v) ? HUGE_VAL : v;
  };
  std::vector<std::vector<double>> sim(n + 1, x0);
  for (std::size_t k = 0; k < n; ++k) {
    sim[k + 1][k] = x0[k] != 0.0 ? (1.0 + 0.05) * x0[k] : 0.00025;
  }
  std::vector<double> fsim(n + 1);
  for (std::size_t k = 0; k <= n; ++k) fsim[k] = call(sim[k]);
  const auto sort = [&] {
    std::vector<std::size_t> ind(n + 1);
    for (std::size_t i = 0; i <= n; ++i) ind[i] = i;
    std::stable_sort(ind.begin(), ind.end(),
                     [&](std::size_t a, std::size_t b) { return fsim[a] < fsim[b]; });
    std::vector<std::vector<double>> s2(n + 1);
    std::vector<double> f2(n + 1);
    for (std::size_t i = 0; i <= n; ++i) {
      s2[i] = sim[ind[i]];
      f2[i] = fsim[ind[i]];
    }
    sim = std::move(s2);
    fsim = std::move(f2);
  };
  sort();
  const auto combine = [&](const std::vector<double>& xbar, double a, const std::vector<double>& w,
                           double b) {
    std::vector<double> out(n);
    for (std::size_t i = 0; i < n; ++i) out[i] = a * xbar[i] + b * w[i];
    return out;
  };
  std::size_t iterations = 1;
  while (calls < maxfun && iterations < maxiter && !exhausted) {
    double dx = 0.0, df = 0.0;
    for (std::size_t j = 1; j <= n; ++j) {
      for (std::size_t i = 0; i < n; ++i) dx = std::max(dx, std::abs(sim[j][i] - sim[0][i]));
      df = std::max(df, std::abs(fsim[0] - fsim[j]));
    }
    if (dx <= tol && df <= tol) break;
    std::vector<double> xbar(n, 0.0);
    for (std::size_t j = 0; j < n; ++j) {
      for (std::size_t i = 0; i < n; ++i) xbar[i] += sim[j][i];
    }
    for (double& v : xbar) v /= static_cast<double>(n);
    const std::vector<double> xr = combine(xbar, 1.0 + rho, sim[n], -rho);
    const double fxr = call(xr);
    bool shrink = false;
    if (fxr < fsim[0]) {
      const std::vector<double> xe = combine(xbar, 1.0 + rho * chi, sim[n], -rho * chi);
      const double fxe = call(xe);
      if (fxe < fxr) {
        sim[n] = xe;
        fsim[n] = fxe;
      } else {
        sim[n] = xr;
        fsim[n] = fxr;
      }
    } else if (fxr < fsim[n - 1]) {
      sim[n] = xr;
      fsim[n] = fxr;
    } else if (fxr < fsim[n]) {
      const std::vector<double> xc = combine(xbar, 1.0 + psi * rho, sim[n], -psi * rho);
      const double fxc = call(xc);
      if (fxc <= fxr) {
        sim[n] = xc;
        fsim[n] = fxc;
      } else {
        shrink = true;
      }
    } else {
      const std::vector<double> xcc = combine(xbar, 1.0 - psi, sim[n], psi);
      const double fxcc = call(xcc);
      if (fxcc < fsim[n]) {
        sim[n] = xcc;
        fsim[n] = fxcc;
      } else {
        shrink = true;
      }
    }
    if (shrink) {
      for (std::size_t j = 1; j <= n; ++j) {
        for (std::size_t i = 0; i < n; ++i) sim[j][i] = sim[0][i] + sigma * (sim[j][i] - sim[0][i]);
        fsim[j] = call(sim[j]);
      }
    }
    ++iterations;
    sort();
  }
  for (const double v : sim[0]) {
    if (!std::isfinite(v)) fit_failed(what, "a fitted parameter is not finite");
  }
  if (!std::isfinite(fsim[0])) fit_failed(what, "the minimised likelihood is not finite");
  return sim[0];
}

std::vector<double> linspace(double start, double stop, std::size_t num) {
  std::vector<double> y(num);
  if (num == 0) return y;
  if (num == 1) {
    y[0] = start;
    return y;
  }
  const double step = (stop - start) / static_cast<double>(num - 1);
  for (std::size_t i = 0; i < num; ++i) y[i] = static_cast<double>(i) * step + start;
  y[num - 1] = stop;
  return y;
}

std::vector<double> histogram_edges(double lo, double hi, std::size_t bins) {
  if (lo == hi) {
    lo -= 0.5;
    hi += 0.5;
  }
  return linspace(lo, hi, bins + 1);
}

std::size_t histogram_bin(const std::vector<double>& edges, double v) {
  const std::size_t n = edges.size() - 1;
  const double first = edges.front(), last = edges.back();
  const double norm = static_cast<double>(n) / (last - first);
  auto i = static_cast<std::ptrdiff_t>((v - first) * norm);
  if (i >= static_cast<std::ptrdiff_t>(n)) i = static_cast<std::ptrdiff_t>(n) - 1;
  if (i < 0) i = 0;
  if (v < edges[static_cast<std::size_t>(i)] && i > 0) --i;
  if (i != static_cast<std::ptrdiff_t>(n) - 1 && v >= edges[static_cast<std::size_t>(i) + 1]) ++i;
  return static_cast<std::size_t>(i);
}

}  // namespace wavebuoy::stats::detail
