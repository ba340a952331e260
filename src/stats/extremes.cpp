// Short-term and long-term extremes (docs/model.md §19.2), after MHKiT's loads.extreme.
#include "wavebuoy/stats/extremes.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <boost/math/distributions/extreme_value.hpp>
#include <boost/math/distributions/weibull.hpp>
#include <boost/math/tools/minima.hpp>
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <cstdint>
#include <numeric>

#include "stats_detail.hpp"
#include "wavebuoy/errors.hpp"

namespace wavebuoy::stats {

namespace {

using detail::bad_input;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Boost's distributions report a domain error as an exception (the default policy); the
// arguments here are checked before, so one would be a bug.
int sign(double v) {
  return (v > 0.0) - (v < 0.0);
}

void check_series(const char* what, std::span<const double> t, std::span<const double> x) {
  if (t.size() != x.size()) {
    bad_input(what, fmt::format("the time ({} values) and the series ({} values) differ in length",
                                t.size(), x.size()));
  }
  if (x.size() < 2) {
    bad_input(what, fmt::format("the series has {} point(s): at least 2 needed", x.size()));
  }
  detail::check_finite(what, "t", t);
  detail::check_finite(what, "x", x);
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (!(t[i] > t[i - 1])) {
      bad_input(what, fmt::format("t[{}] = {} is not after t[{}] = {}: the time must increase", i,
                                  t[i], i - 1, t[i - 1]));
    }
  }
}

// -log-likelihood of the peaks (x >= 0 support) under exponweib(a = 1, c, loc = 0, scale), with
// scipy's penalty for points outside the support or of non-finite logpdf.
double weibull_nll(std::span<const double> x, double c, double scale) {
  if (!(c > 0.0) || !(scale > 0.0)) return HUGE_VAL;
  double total = 0.0;
  std::size_t bad = 0;
  const double logc = std::log(c);
  for (const double v : x) {
    const double y = v / scale;
    if (y < 0.0) {
      ++bad;
      continue;
    }
    // scipy exponweib(a = 1): log c - y^c + xlogy(c - 1, y)
    const double xlogy = c == 1.0 ? 0.0 : (c - 1.0) * std::log(y);
    const double lp = logc + -std::pow(y, c) + xlogy;
    if (!std::isfinite(lp)) {
      ++bad;
      continue;
    }
    total -= lp;
  }
  return total + static_cast<double>(bad) * detail::bad_point_penalty() +
         static_cast<double>(x.size()) * std::log(scale);
}

double gev_nll(std::span<const double> x, double c, double loc, double scale) {
  if (!(scale > 0.0) || !std::isfinite(c)) return HUGE_VAL;
  double total = 0.0;
  std::size_t bad = 0;
  for (const double v : x) {
    const double y = (v - loc) / scale;
    double lp = 0.0;
    if (c == 0.0) {
      lp = -y - std::exp(-y);
    } else {
      const double cy = c * y;
      if (!(cy < 1.0)) {  // outside the support (or on its end, where the pdf is 0 or infinite)
        ++bad;
        continue;
      }
      const double logt = std::log1p(-cy);  // scipy: -exp(logt / c) + logt / c - logt
      lp = -std::exp(logt / c) + logt / c - logt;
    }
    if (!std::isfinite(lp)) {
      ++bad;
      continue;
    }
    total -= lp;
  }
  return total + static_cast<double>(bad) * detail::bad_point_penalty() +
         static_cast<double>(x.size()) * std::log(scale);
}

double genpareto_nll(std::span<const double> x, double c, double scale) {
  if (!(scale > 0.0) || !std::isfinite(c)) return HUGE_VAL;
  double total = 0.0;
  std::size_t bad = 0;
  for (const double v : x) {
    const double y = v / scale;
    if (y < 0.0 || (c < 0.0 && y > 1.0 / std::abs(c))) {
      ++bad;
      continue;
    }
    // scipy: -xlog1py(c + 1, c y) / c
    const double lp = c == 0.0 ? -y : (c == -1.0 ? 0.0 : -((c + 1.0) * std::log1p(c * y)) / c);
    if (!std::isfinite(lp)) {
      ++bad;
      continue;
    }
    total -= lp;
  }
  return total + static_cast<double>(bad) * detail::bad_point_penalty() +
         static_cast<double>(x.size()) * std::log(scale);
}

// GPD survival function and quantile (scipy genpareto, loc = 0).
double genpareto_sf(double y, double c, double scale) {
  if (y <= 0.0) return 1.0;
  const double z = y / scale;
  if (c == 0.0) return std::exp(-z);
  if (c < 0.0 && z >= -1.0 / c) return 0.0;
  return std::exp(-std::log1p(c * z) / c);
}
double genpareto_pdf(double y, double c, double scale) {
  if (y < 0.0) return 0.0;
  const double z = y / scale;
  if (c == 0.0) return std::exp(-z) / scale;
  if (c < 0.0 && z > -1.0 / c) return 0.0;
  return std::exp(-(1.0 / c + 1.0) * std::log1p(c * z)) / scale;
}
// The y with survival function s (0 < s <= 1).
double genpareto_isf(double s, double c, double scale) {
  if (c == 0.0) return -scale * std::log(s);
  return scale * std::expm1(-c * std::log(s)) / c;
}

struct Parsed {
  ExtremeMethod method;
  double c = 0.0, loc = 0.0, scale = 1.0, threshold = 0.0, fraction = 1.0, n = 1.0;
};

Parsed parse(const ExtremeDistribution& d) {
  Parsed p{d.method};
  switch (d.method) {
    case ExtremeMethod::peaks_weibull:
    case ExtremeMethod::peaks_weibull_tail_fit:
      p.c = d.parameter("c");
      p.loc = d.parameter("loc");
      p.scale = d.parameter("scale");
      p.n = d.parameter("n_short_term");
      break;
    case ExtremeMethod::peaks_over_threshold:
      p.c = d.parameter("c");
      p.scale = d.parameter("scale");
      p.threshold = d.parameter("threshold");
      p.fraction = d.parameter("n_over_threshold") / d.parameter("n_peaks");
      p.n = d.parameter("n_short_term");
      break;
    case ExtremeMethod::block_maxima_gev:
      p.c = d.parameter("c");
      p.loc = d.parameter("loc");
      p.scale = d.parameter("scale");
      p.n = d.parameter("blocks_short_term");
      break;
    case ExtremeMethod::block_maxima_gumbel:
      p.loc = d.parameter("loc");
      p.scale = d.parameter("scale");
      p.n = d.parameter("blocks_short_term");
      break;
  }
  return p;
}

// log F and the base pdf f of one peak (peaks methods) or one block maximum, at x. log F = -inf
// where F = 0.
struct BaseValue {
  double log_f_cdf = 0.0;  // log F(x)
  double pdf = 0.0;        // f(x)
};

double log_from(double cdf, double sf) {
  return sf < 0.5 ? std::log1p(-sf) : std::log(cdf);
}

BaseValue base_at(const Parsed& p, double x) {
  BaseValue b;
  switch (p.method) {
    case ExtremeMethod::peaks_weibull:
    case ExtremeMethod::peaks_weibull_tail_fit: {
      // (loc: 0 as fitted; a caller may move the distribution, e.g. back by a series' mean.)
      const double y = x - p.loc;
      if (y <= 0.0) {
        b.log_f_cdf = -HUGE_VAL;
        b.pdf = 0.0;
        break;
      }
      const boost::math::weibull_distribution<double> w(p.c, p.scale);
      b.log_f_cdf =
          log_from(boost::math::cdf(w, y), boost::math::cdf(boost::math::complement(w, y)));
      b.pdf = boost::math::pdf(w, y);
      break;
    }
    case ExtremeMethod::peaks_over_threshold: {
      // MHKiT: the peaks cdf is NaN below the threshold, which ste_peaks turns into 0.
      if (x < p.threshold) {
        b.log_f_cdf = -HUGE_VAL;
        b.pdf = 0.0;
        break;
      }
      const double sf = p.fraction * genpareto_sf(x - p.threshold, p.c, p.scale);
      b.log_f_cdf = std::log1p(-sf);
      b.pdf = p.fraction * genpareto_pdf(x - p.threshold, p.c, p.scale);
      break;
    }
    case ExtremeMethod::block_maxima_gev: {
      const double y = (x - p.loc) / p.scale;
      if (p.c == 0.0) {
        b.log_f_cdf = -std::exp(-y);
        b.pdf = std::exp(-y - std::exp(-y)) / p.scale;
      } else if (p.c * y >= 1.0) {  // beyond the support's end
        b.log_f_cdf = p.c > 0.0 ? 0.0 : -HUGE_VAL;
        b.pdf = 0.0;
      } else {
        const double logt = std::log1p(-p.c * y);
        const double tc = std::exp(logt / p.c);
        b.log_f_cdf = -tc;
        b.pdf = std::exp((1.0 / p.c - 1.0) * logt - tc) / p.scale;
      }
      break;
    }
    case ExtremeMethod::block_maxima_gumbel: {
      const boost::math::extreme_value_distribution<double> g(p.loc, p.scale);
      b.log_f_cdf =
          log_from(boost::math::cdf(g, x), boost::math::cdf(boost::math::complement(g, x)));
      b.pdf = boost::math::pdf(g, x);
      break;
    }
  }
  return b;
}

// The base quantile at F = q^(1/n), given by log(q) (so that 1 - F = -expm1(log q / n) keeps its
// digits when n is large).
double base_quantile(const Parsed& p, double log_q) {
  const double log_f = log_q / p.n;  // log F
  const double sf = -std::expm1(log_f);
  switch (p.method) {
    case ExtremeMethod::peaks_weibull:
    case ExtremeMethod::peaks_weibull_tail_fit: {
      const boost::math::weibull_distribution<double> w(p.c, p.scale);
      return p.loc + boost::math::quantile(boost::math::complement(w, sf));
    }
    case ExtremeMethod::peaks_over_threshold:
      if (sf >= p.fraction) return p.threshold;  // the atom of the cdf at the threshold
      return p.threshold + genpareto_isf(sf / p.fraction, p.c, p.scale);
    case ExtremeMethod::block_maxima_gev: {
      const double mlog = -log_f;  // -log F
      const double y = p.c == 0.0 ? -std::log(mlog) : -std::expm1(p.c * std::log(mlog)) / p.c;
      return p.loc + p.scale * y;
    }
    case ExtremeMethod::block_maxima_gumbel: {
      const boost::math::extreme_value_distribution<double> g(p.loc, p.scale);
      return boost::math::quantile(boost::math::complement(g, sf));
    }
  }
  return kNaN;
}

// numpy.percentile(x, 100 * q, method="hazen") of the sorted x.
double percentile_hazen(const std::vector<double>& sorted, double q_fraction) {
  const double q = (100.0 * q_fraction) / 100.0;
  const auto n = static_cast<double>(sorted.size());
  const double virt = n * q + 0.5 - 1.0;
  const double prev = std::floor(virt);
  double gamma = virt - prev;
  const auto last = static_cast<double>(sorted.size() - 1);
  const double i0 = std::clamp(prev, 0.0, last), i1 = std::clamp(prev + 1.0, 0.0, last);
  if (virt < 0.0) gamma = 0.0;
  if (virt > last) gamma = 0.0;
  const double a = sorted[static_cast<std::size_t>(i0)], b = sorted[static_cast<std::size_t>(i1)];
  const double d = b - a;
  return gamma >= 0.5 ? b - d * (1.0 - gamma) : a + d * gamma;
}

// MHKiT's _calculate_window_size: the first lag (in samples, up to int(14 * 24 / rate)) at which
// the autocorrelation of the peaks drops below 0.5.
double window_size(std::span<const double> peaks, double sampling_rate) {
  const auto n_lags = static_cast<std::size_t>(14.0 * 24.0 / sampling_rate);
  const double m = detail::mean(peaks);
  std::vector<double> d(peaks.size());
  for (std::size_t i = 0; i < peaks.size(); ++i) d[i] = peaks[i] - m;
  double r0 = 0.0;
  for (const double v : d) r0 += v * v;
  const std::size_t max_lag = std::min(n_lags, peaks.size() - 1);
  for (std::size_t k = 0; k <= max_lag; ++k) {
    double r = 0.0;
    for (std::size_t i = 0; i + k < d.size(); ++i) r += d[i] * d[i + k];
    if (r / r0 < 0.5) return static_cast<double>(k);
  }
  bad_input("automatic_threshold",
            fmt::format("the autocorrelation of the peaks stays above 0.5 over {} lags", max_lag));
}

// MHKiT's _peaks_over_threshold: the independent storm peaks above the threshold quantile, less
// the threshold.
std::vector<double> peaks_over_threshold(std::span<const double> peaks,
                                         const std::vector<double>& sorted, double threshold,
                                         double window) {
  const double unit = percentile_hazen(sorted, threshold);
  std::vector<double> idx(peaks.size()), shifted(peaks.size());
  for (std::size_t i = 0; i < peaks.size(); ++i) {
    idx[i] = static_cast<double>(i);
    shifted[i] = peaks[i] - unit;
  }
  std::vector<double> t_storm;
  const std::vector<double> storm = global_peaks(idx, shifted, &t_storm);
  if (storm.empty()) {
    bad_input("automatic_threshold",
              fmt::format("no peak above the {} quantile ({})", threshold, unit));
  }
  std::vector<double> out{storm[0]};
  auto last = static_cast<std::int64_t>(t_storm[0]);
  for (std::size_t k = 1; k < t_storm.size(); ++k) {
    const auto i = static_cast<std::int64_t>(t_storm[k]);
    if (static_cast<double>(i - last) > window) {
      last = i;
      out.push_back(peaks[static_cast<std::size_t>(i)] - unit);
    } else if (peaks[static_cast<std::size_t>(i)] > out.back()) {
      last = i;
      out.back() = peaks[static_cast<std::size_t>(i)] - unit;
    }
  }
  return out;
}

// numpy.arange(start, stop, step) for doubles.
std::vector<double> arange(double start, double stop, double step) {
  const double len = std::ceil((stop - start) / step);
  std::vector<double> out;
  if (!(len > 0.0)) return out;
  const double delta = (start + step) - start;
  for (std::size_t i = 0; i < static_cast<std::size_t>(len); ++i) {
    out.push_back(start + static_cast<double>(i) * delta);
  }
  return out;
}

// Pearson's r of (x, y) (scipy.stats.linregress's rvalue).
double correlation(const std::vector<double>& x, const std::vector<double>& y) {
  const double mx = detail::mean(x), my = detail::mean(y);
  double sxx = 0.0, syy = 0.0, sxy = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  if (sxx == 0.0 || syy == 0.0) return 0.0;
  return std::clamp(sxy / std::sqrt(sxx * syy), -1.0, 1.0);
}

// scipy's _fit_loc_scale_support: the moment estimates of loc and scale for a standard
// distribution of mean mu, variance var and support [a, b] at the start shape, replaced by ones
// that hold the data when they do not.
std::pair<double, double> fit_loc_scale_support(std::span<const double> data, double mu, double var,
                                                double a, double b) {
  const double muhat = detail::mean(data), sd = detail::std_dev(data);
  double shat = std::sqrt(sd * sd / var);
  double lhat = muhat - shat * mu;
  if (!std::isfinite(lhat)) lhat = 0.0;
  if (!(std::isfinite(shat) && shat > 0.0)) shat = 1.0;
  const double width = b - a;
  if (!(width > 0.0)) return {lhat, shat};
  const double a_hat = lhat + a * shat, b_hat = lhat + b * shat;
  const auto [lo_it, hi_it] = std::minmax_element(data.begin(), data.end());
  const double lo = *lo_it, hi = *hi_it;
  if (a_hat < lo && hi < b_hat) return {lhat, shat};
  const double margin = (hi - lo) * 0.1;
  if (std::isfinite(width)) return {(lo - a) - margin, (hi - lo + 2.0 * margin) / width};
  if (std::isfinite(a)) return {(lo - a) - margin, 1.0};
  return {(hi - b) + margin, 1.0};
}

}  // namespace

std::string_view method_name(ExtremeMethod method) {
  switch (method) {
    case ExtremeMethod::peaks_weibull:
      return "peaks_weibull";
    case ExtremeMethod::peaks_weibull_tail_fit:
      return "peaks_weibull_tail_fit";
    case ExtremeMethod::peaks_over_threshold:
      return "peaks_over_threshold";
    case ExtremeMethod::block_maxima_gev:
      return "block_maxima_gev";
    case ExtremeMethod::block_maxima_gumbel:
      return "block_maxima_gumbel";
  }
  return "?";
}

ExtremeMethod parse_extreme_method(std::string_view name) {
  for (const ExtremeMethod m :
       {ExtremeMethod::peaks_weibull, ExtremeMethod::peaks_weibull_tail_fit,
        ExtremeMethod::peaks_over_threshold, ExtremeMethod::block_maxima_gev,
        ExtremeMethod::block_maxima_gumbel}) {
    if (method_name(m) == name) return m;
  }
  bad_input("extremes",
            fmt::format("unknown method '{}': expected peaks_weibull, peaks_weibull_tail_fit, "
                        "peaks_over_threshold, block_maxima_gev or block_maxima_gumbel",
                        name));
}

std::vector<double> global_peaks(std::span<const double> t, std::span<const double> x,
                                 std::vector<double>* t_peaks) {
  if (t.size() != x.size()) {
    bad_input("global_peaks", fmt::format("the time ({} values) and the series ({} values) differ "
                                          "in length",
                                          t.size(), x.size()));
  }
  detail::check_finite("global_peaks", "x", x);
  std::vector<std::size_t> inds;
  for (std::size_t i = 0; i + 1 < x.size(); ++i) {
    const int d = sign(x[i + 1]) - sign(x[i]);
    if (d == 1 || d == 2) inds.push_back(i);
  }
  std::vector<double> peaks;
  if (t_peaks != nullptr) t_peaks->clear();
  if (x.empty()) return peaks;
  inds.push_back(x.size() - 1);
  for (std::size_t k = 0; k + 1 < inds.size(); ++k) {
    std::size_t best = inds[k];
    for (std::size_t i = inds[k] + 1; i < inds[k + 1]; ++i) {
      if (x[i] > x[best]) best = i;
    }
    peaks.push_back(x[best]);
    if (t_peaks != nullptr) t_peaks->push_back(t[best]);
  }
  return peaks;
}

std::vector<double> block_maxima(std::span<const double> t, std::span<const double> x,
                                 double block_s) {
  check_series("block_maxima", t, x);
  if (!(block_s > 0.0) || !std::isfinite(block_s)) {
    bad_input("block_maxima", fmt::format("the block length {} s must be positive", block_s));
  }
  const auto nblock = static_cast<std::size_t>(std::max(0.0, std::floor(t.back() / block_s)));
  std::vector<double> out(nblock, -HUGE_VAL);
  std::vector<bool> seen(nblock, false);
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < 0.0) continue;
    const auto b = static_cast<std::size_t>(std::floor(t[i] / block_s));
    if (b >= nblock) continue;
    // the same membership test as MHKiT's (t >= i b) & (t < (i + 1) b)
    std::size_t k = b;
    if (!(t[i] >= static_cast<double>(k) * block_s))
      --k;
    else if (!(t[i] < static_cast<double>(k + 1) * block_s))
      ++k;
    if (k >= nblock) continue;
    out[k] = seen[k] ? std::max(out[k], x[i]) : x[i];
    seen[k] = true;
  }
  for (std::size_t k = 0; k < nblock; ++k) {
    if (!seen[k]) {
      bad_input("block_maxima", fmt::format("block {} [{} s, {} s) holds no sample", k,
                                            static_cast<double>(k) * block_s,
                                            static_cast<double>(k + 1) * block_s));
    }
  }
  return out;
}

WeibullFit fit_weibull(std::span<const double> peaks) {
  const char* what = "peaks_weibull";
  if (peaks.size() < 2) {
    bad_input(what, fmt::format("{} peak(s): at least 2 needed for a Weibull fit", peaks.size()));
  }
  detail::check_finite(what, "peaks", peaks);
  if (!(detail::std_dev(peaks) > 0.0)) bad_input(what, "the peaks are all equal: no Weibull fit");
  // scipy's exponweib.fit(f0=1, floc=0): the start c = 1 (an exponential: mean 1, variance 1,
  // support [0, inf)), its moment scale, then fmin
  const double s0 = fit_loc_scale_support(peaks, 1.0, 1.0, 0.0, HUGE_VAL).second;
  const auto x = detail::scipy_fmin(
      [&](const std::vector<double>& p) { return weibull_nll(peaks, p[0], p[1]); }, {1.0, s0},
      what);
  return {x[0], x[1]};
}

WeibullFit fit_weibull_tail(std::span<const double> peaks_in) {
  const char* what = "peaks_weibull_tail_fit";
  const WeibullFit p0 = fit_weibull(peaks_in);
  std::vector<double> peaks(peaks_in.begin(), peaks_in.end());
  std::sort(peaks.begin(), peaks.end());
  const std::size_t n = peaks.size();
  std::vector<double> pos(n);
  for (std::size_t i = 0; i < n; ++i)
    pos[i] = static_cast<double>(i) / (static_cast<double>(n) + 1.0);
  const std::vector<double> limits = arange(0.60, 0.90, 0.05);
  double sum_c = 0.0, sum_s = 0.0;
  for (const double lim : limits) {
    std::vector<double> xs, ps;
    for (std::size_t i = 0; i < n; ++i) {
      if (pos[i] > lim) {
        xs.push_back(peaks[i]);
        ps.push_back(pos[i]);
      }
    }
    if (xs.size() < 2) {
      bad_input(what, fmt::format("{} peaks: too few above the {:.2f} plotting position for the "
                                  "tail fits",
                                  n, lim));
    }
    // curve_fit's least squares of the Weibull cdf at the plotting positions
    const auto fitted = detail::minimize_nelder_mead(
        [&](const std::vector<double>& p) {
          if (!(p[0] > 0.0) || !(p[1] > 0.0)) return HUGE_VAL;
          double s = 0.0;
          for (std::size_t i = 0; i < xs.size(); ++i) {
            const double y = xs[i] / p[1];
            const double f = y > 0.0 ? -std::expm1(-std::pow(y, p[0])) : 0.0;
            s += (f - ps[i]) * (f - ps[i]);
          }
          return s;
        },
        {p0.c, p0.scale}, what);
    sum_c += fitted[0];
    sum_s += fitted[1];
  }
  const auto k = static_cast<double>(limits.size());
  return {sum_c / k, sum_s / k};
}

GevFit fit_gumbel(std::span<const double> maxima) {
  const char* what = "block_maxima_gumbel";
  if (maxima.size() < 2) {
    bad_input(what, fmt::format("{} maxima: at least 2 needed for a Gumbel fit", maxima.size()));
  }
  detail::check_finite(what, "maxima", maxima);
  const double m = detail::mean(maxima), sd = detail::std_dev(maxima);
  if (!(sd > 0.0)) bad_input(what, "the maxima are all equal: no Gumbel fit");
  const double xmin = *std::min_element(maxima.begin(), maxima.end());
  // scipy's gumbel_r.fit: the MLE scale solves mean - (weighted mean, weights exp(-x/s)) - s = 0
  const auto g = [&](double s) {
    double num = 0.0, den = 0.0;
    for (const double v : maxima) {
      const double w = std::exp(-(v - xmin) / s);
      num += v * w;
      den += w;
    }
    return m - num / den - s;
  };
  double lo = sd * 1e-3, hi = sd * 10.0;
  while (g(lo) <= 0.0 && lo > sd * 1e-12) lo /= 10.0;
  while (g(hi) >= 0.0 && hi < sd * 1e6) hi *= 10.0;
  if (!(g(lo) > 0.0) || !(g(hi) < 0.0)) {
    detail::fit_failed(what, "no root of the Gumbel likelihood equation for the scale");
  }
  std::uintmax_t iters = 200;
  const auto r = boost::math::tools::toms748_solve(
      g, lo, hi, boost::math::tools::eps_tolerance<double>(52), iters);
  const double s = 0.5 * (r.first + r.second);
  double lse = 0.0;
  for (const double v : maxima) lse += std::exp(-(v - xmin) / s);
  const double loc = -s * (std::log(lse) - xmin / s - std::log(static_cast<double>(maxima.size())));
  return {0.0, loc, s};
}

GevFit fit_gev(std::span<const double> maxima) {
  const char* what = "block_maxima_gev";
  if (maxima.size() < 3) {
    bad_input(what, fmt::format("{} maxima: at least 3 needed for a GEV fit", maxima.size()));
  }
  detail::check_finite(what, "maxima", maxima);
  const double m = detail::mean(maxima), sd = detail::std_dev(maxima);
  if (!(sd > 0.0)) bad_input(what, "the maxima are all equal: no GEV fit");
  // scipy's genextreme._fitstart: c = 0.5 if the skewness is negative, else -0.5, and the moment
  // loc and scale of that shape (mean -expm1(lgamma(c + 1)) / c, variance
  // gamma(c + 1)^2 expm1(lgamma(2 c + 1) - 2 lgamma(c + 1)) / c^2, support beyond 1 / c)
  double m3 = 0.0;
  for (const double v : maxima) m3 += (v - m) * (v - m) * (v - m);
  const double c = m3 < 0.0 ? 0.5 : -0.5;
  const double mu = -std::expm1(std::lgamma(c + 1.0)) / c;
  const double g1 = std::tgamma(c + 1.0);
  const double var =
      g1 * g1 * std::expm1(std::lgamma(2.0 * c + 1.0) - 2.0 * std::lgamma(c + 1.0)) / (c * c);
  const double a = c < 0.0 ? 1.0 / c : -HUGE_VAL, b = c > 0.0 ? 1.0 / c : HUGE_VAL;
  const auto [l0, s0] = fit_loc_scale_support(maxima, mu, std::isnan(var) ? HUGE_VAL : var, a, b);
  const auto x = detail::scipy_fmin(
      [&](const std::vector<double>& p) { return gev_nll(maxima, p[0], p[1], p[2]); }, {c, l0, s0},
      what);
  return {x[0], x[1], x[2]};
}

ParetoFit fit_genpareto(std::span<const double> excesses) {
  const char* what = "peaks_over_threshold";
  if (excesses.size() < 2) {
    bad_input(what, fmt::format("{} value(s) over the threshold: at least 2 needed for a "
                                "generalized Pareto fit",
                                excesses.size()));
  }
  detail::check_finite(what, "excesses", excesses);
  if (!(detail::mean(excesses) > 0.0)) {
    bad_input(what, "the excesses over the threshold are all zero");
  }
  // scipy's genpareto.fit(floc=0): the generic start c = 1 (infinite mean and variance, support
  // [0, inf)), then fmin
  const double s0 = fit_loc_scale_support(excesses, HUGE_VAL, HUGE_VAL, 0.0, HUGE_VAL).second;
  const auto x = detail::scipy_fmin(
      [&](const std::vector<double>& p) { return genpareto_nll(excesses, p[0], p[1]); }, {1.0, s0},
      what);
  return {x[0], x[1]};
}

double ExtremeDistribution::parameter(std::string_view name) const {
  for (const auto& [k, v] : parameters) {
    if (k == name) return v;
  }
  bad_input("ExtremeDistribution",
            fmt::format("no parameter '{}' for the method {}", name, method_name(method)));
}

double ExtremeDistribution::cdf(double x) const {
  if (std::isnan(x)) return kNaN;
  const Parsed p = parse(*this);
  const BaseValue b = base_at(p, x);
  return std::exp(p.n * b.log_f_cdf);
}

double ExtremeDistribution::pdf(double x) const {
  if (std::isnan(x)) return kNaN;
  const Parsed p = parse(*this);
  const BaseValue b = base_at(p, x);
  if (b.pdf <= 0.0) return 0.0;
  return p.n * std::exp((p.n - 1.0) * b.log_f_cdf) * b.pdf;
}

double ExtremeDistribution::ppf(double q) const {
  if (!(q > 0.0 && q < 1.0)) {
    bad_input("ExtremeDistribution::ppf", fmt::format("the probability {} is not in (0, 1)", q));
  }
  return base_quantile(parse(*this), std::log(q));
}

double ExtremeDistribution::most_probable_maximum() const {
  const Parsed p = parse(*this);
  double lo = base_quantile(p, std::log(1e-6)), hi = base_quantile(p, std::log(1.0 - 1e-6));
  if (p.method == ExtremeMethod::peaks_over_threshold) lo = std::max(lo, p.threshold);
  if (!(hi > lo)) return lo;
  const auto neg_log_pdf = [&](double x) {
    const BaseValue b = base_at(p, x);
    if (b.pdf <= 0.0) return HUGE_VAL;
    return -((p.n - 1.0) * b.log_f_cdf + std::log(b.pdf));
  };
  std::uintmax_t iters = 500;
  const auto r = boost::math::tools::brent_find_minima(
      neg_log_pdf, lo, hi, std::numeric_limits<double>::digits / 2, iters);
  return r.first;
}

ExtremeDistribution short_term_extreme(std::span<const double> t, std::span<const double> x,
                                       ExtremeMethod method, double t_short_term_s, double block_s,
                                       double threshold) {
  const std::string name(method_name(method));
  check_series(name.c_str(), t, x);
  if (!(t_short_term_s > 0.0) || !std::isfinite(t_short_term_s)) {
    bad_input(name.c_str(),
              fmt::format("the short-term period {} s must be positive", t_short_term_s));
  }
  ExtremeDistribution d;
  d.method = method;
  switch (method) {
    case ExtremeMethod::peaks_weibull:
    case ExtremeMethod::peaks_weibull_tail_fit:
    case ExtremeMethod::peaks_over_threshold: {
      const std::vector<double> peaks = global_peaks(t, x);
      if (peaks.size() < 2) {
        bad_input(name.c_str(),
                  fmt::format("the series has {} global peak(s) (maxima between zero "
                              "up-crossings): at least 2 needed; is it centred on zero? (the CLI's "
                              "--center mean)",
                              peaks.size()));
      }
      const auto npeaks = static_cast<double>(peaks.size());
      const double nst = npeaks * t_short_term_s / (t.back() - t.front());
      if (method == ExtremeMethod::peaks_over_threshold) {
        double thr = threshold;
        if (std::isnan(thr)) thr = detail::mean(peaks) + 1.4 * detail::std_dev(peaks);
        if (!std::isfinite(thr)) bad_input(name.c_str(), "the threshold is not finite");
        std::vector<double> pot;
        for (const double v : peaks) {
          if (v > thr) pot.push_back(v - thr);
        }
        const ParetoFit f = fit_genpareto(pot);
        d.parameters = {{"c", f.c},           {"loc", 0.0},
                        {"scale", f.scale},   {"threshold", thr},
                        {"n_peaks", npeaks},  {"n_over_threshold", static_cast<double>(pot.size())},
                        {"n_short_term", nst}};
      } else {
        const WeibullFit f =
            method == ExtremeMethod::peaks_weibull ? fit_weibull(peaks) : fit_weibull_tail(peaks);
        d.parameters = {{"c", f.c},
                        {"loc", 0.0},
                        {"scale", f.scale},
                        {"n_peaks", npeaks},
                        {"n_short_term", nst}};
      }
      break;
    }
    case ExtremeMethod::block_maxima_gev:
    case ExtremeMethod::block_maxima_gumbel: {
      if (block_s < 0.0 || !std::isfinite(block_s)) {
        bad_input(name.c_str(), fmt::format("the block length {} s must be positive", block_s));
      }
      const double b = block_s > 0.0 ? block_s : t_short_term_s;
      const std::vector<double> maxima = block_maxima(t, x, b);
      if (maxima.size() < 3) {
        bad_input(name.c_str(),
                  fmt::format("{} block(s) of {} s in a record ending at t = {} s: at least 3 "
                              "needed (a shorter --block or a longer record)",
                              maxima.size(), b, t.back()));
      }
      const GevFit f =
          method == ExtremeMethod::block_maxima_gev ? fit_gev(maxima) : fit_gumbel(maxima);
      if (method == ExtremeMethod::block_maxima_gev) d.parameters.emplace_back("c", f.c);
      d.parameters.emplace_back("loc", f.loc);
      d.parameters.emplace_back("scale", f.scale);
      d.parameters.emplace_back("n_blocks", static_cast<double>(maxima.size()));
      d.parameters.emplace_back("block_s", b);
      d.parameters.emplace_back("blocks_short_term", t_short_term_s / b);
      break;
    }
  }
  return d;
}

AutomaticThreshold automatic_threshold(std::span<const double> peaks, double sampling_rate_hours,
                                       const ThresholdRange& initial, std::size_t max_refinement) {
  const char* what = "automatic_threshold";
  if (peaks.size() < 10) {
    bad_input(what, fmt::format("{} value(s): at least 10 needed", peaks.size()));
  }
  detail::check_finite(what, "peaks", peaks);
  if (!(sampling_rate_hours > 0.0) || !std::isfinite(sampling_rate_hours)) {
    bad_input(what, fmt::format("the sampling rate {} h must be positive", sampling_rate_hours));
  }
  if (!(initial.step > 0.0) || !(initial.max > initial.min) || !(initial.min > 0.0) ||
      !(initial.max < 1.0)) {
    bad_input(what, "the initial threshold range must have 0 < min < max < 1 and a positive step");
  }
  if (max_refinement == 0) bad_input(what, "max_refinement must be at least 1");
  std::vector<double> sorted(peaks.begin(), peaks.end());
  std::sort(sorted.begin(), sorted.end());
  const double window = window_size(peaks, sampling_rate_hours);
  const double years = static_cast<double>(peaks.size()) / (365.25 * 24.0 / sampling_rate_hours);
  // Filliben's order-statistic medians (scipy.stats.probplot) and the sorted peaks
  const std::size_t n = peaks.size();
  std::vector<double> osm_uniform(n);
  osm_uniform[n - 1] = std::pow(0.5, 1.0 / static_cast<double>(n));
  osm_uniform[0] = 1.0 - osm_uniform[n - 1];
  for (std::size_t i = 1; i + 1 < n; ++i) {
    osm_uniform[i] = (static_cast<double>(i + 1) - 0.3175) / (static_cast<double>(n) + 0.365);
  }
  double range_min = initial.min, range_max = initial.max, range_step = initial.step;
  double best = -1.0;
  for (std::size_t it = 0; it < max_refinement; ++it) {
    const std::vector<double> thresholds = arange(range_min, range_max, range_step);
    std::vector<double> correlations;
    for (const double thr : thresholds) {
      const std::vector<double> over = peaks_over_threshold(peaks, sorted, thr, window);
      if (static_cast<double>(over.size()) / years < 2.0) break;
      const ParetoFit f = fit_genpareto(over);
      std::vector<double> osm(n);
      for (std::size_t i = 0; i < n; ++i)
        osm[i] = genpareto_isf(1.0 - osm_uniform[i], f.c, f.scale);
      correlations.push_back(correlation(osm, sorted));
    }
    if (correlations.empty()) {
      bad_input(what, fmt::format("fewer than 2 independent storms a year over the {} quantile",
                                  thresholds.empty() ? range_min : thresholds.front()));
    }
    const auto max_i = static_cast<std::size_t>(
        std::max_element(correlations.begin(), correlations.end()) - correlations.begin());
    const bool minimal_change = std::abs(best - thresholds[max_i]) < 0.0005;
    best = thresholds[max_i];
    if (minimal_change && it + 1 < max_refinement) break;
    range_step /= 10.0;
    if (thresholds.size() < 2) break;
    if (max_i == thresholds.size() - 1) {
      range_min = thresholds[max_i - 1];
      range_max = thresholds[max_i] + 5.0 * range_step;
    } else if (max_i == 0) {
      range_min = thresholds[max_i] - 9.0 * range_step;
      range_max = thresholds[max_i + 1];
    } else {
      range_min = thresholds[max_i - 1];
      range_max = thresholds[max_i + 1];
    }
  }
  return {best, percentile_hazen(sorted, best)};
}

double LongTermExtreme::cdf(double x) const {
  double s = 0.0;
  for (std::size_t i = 0; i < parts.size(); ++i) s += weights[i] * parts[i].cdf(x);
  return s;
}

double LongTermExtreme::ppf(double q) const {
  if (!(q > 0.0 && q < 1.0)) {
    bad_input("LongTermExtreme::ppf", fmt::format("the probability {} is not in (0, 1)", q));
  }
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (const auto& p : parts) {
    const double v = p.ppf(q);
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (!(hi > lo)) return lo;
  const auto f = [&](double x) { return cdf(x) - q; };
  if (f(lo) >= 0.0) return lo;
  if (f(hi) <= 0.0) return hi;
  std::uintmax_t iters = 200;
  const auto r = boost::math::tools::toms748_solve(
      f, lo, hi, boost::math::tools::eps_tolerance<double>(50), iters);
  return 0.5 * (r.first + r.second);
}

LongTermExtreme long_term_extreme(std::span<const ExtremeDistribution> parts,
                                  std::span<const double> weights) {
  const char* what = "long_term_extreme";
  if (parts.empty()) bad_input(what, "no short-term distribution given");
  if (parts.size() != weights.size()) {
    bad_input(what, fmt::format("{} distributions but {} weights", parts.size(), weights.size()));
  }
  detail::check_finite(what, "weights", weights);
  double sum = 0.0;
  for (const double w : weights) {
    if (w < 0.0) bad_input(what, fmt::format("a weight is negative ({})", w));
    sum += w;
  }
  if (!(sum > 0.0)) bad_input(what, "the weights sum to 0");
  LongTermExtreme out;
  out.parts.assign(parts.begin(), parts.end());
  for (const double w : weights) out.weights.push_back(w / sum);
  return out;
}

}  // namespace wavebuoy::stats
