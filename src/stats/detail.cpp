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
