// Short-term extremes (docs/model.md §19.2): global peaks, the fits, Gaussian-process extremes
// (Rayleigh peaks), MHKiT's block-maxima record and its automatic-threshold Hs series.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/io/csv_columns.hpp"
#include "wavebuoy/io/files.hpp"
#include "wavebuoy/sea/spectra.hpp"
#include "wavebuoy/stats/extremes.hpp"

namespace {

using namespace wavebuoy;
using namespace wavebuoy::stats;

const std::string kDir = std::string(WAVEBUOY_TEST_DATA_DIR) + "/loads/";

TEST(GlobalPeaks, MaximaBetweenZeroUpCrossings) {
  const std::vector<double> t{0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
  const std::vector<double> x{-1, 2, 1, -1, 3, 4, -2, 1, 0.5, -1};
  std::vector<double> tp;
  const auto p = global_peaks(t, x, &tp);
  EXPECT_EQ(p, (std::vector<double>{2, 4, 1}));
  EXPECT_EQ(tp, (std::vector<double>{1, 5, 7}));
  // the last point closes the last segment without being part of it; a tie keeps the first
  const std::vector<double> y{-1, 2, 2, -1, 5};
  const std::vector<double> ty{0, 1, 2, 3, 4};
  EXPECT_EQ(global_peaks(ty, y, &tp), (std::vector<double>{2, -1}));
  EXPECT_EQ(tp, (std::vector<double>{1, 3}));
  // no up-crossing: no peak
  EXPECT_TRUE(global_peaks(ty, std::vector<double>{1, 2, 3, 2, 1}).empty());
}

// A zero-mean Gaussian process synthesised from a JONSWAP spectrum (Hs 2 m, Tp 10 s, gamma 7)
// on [0.8 fp, 1.3 fp] (narrow-banded, so that its peaks are Rayleigh), 200 components of random
// phases, the frequencies jittered inside their bins so that the record does not repeat.
struct Process {
  std::vector<double> t, x;
  double m0 = 0.0;
};
Process gaussian_process(std::uint64_t seed, double duration, double dt, double gamma = 7.0) {
  const double hs = 2.0, tp = 10.0;
  const int n = 200;
  const double f0 = 0.8 / tp, f1 = 1.3 / tp, df = (f1 - f0) / n;
  std::mt19937_64 rng(seed);
  std::vector<double> a(n), w(n), ph(n);
  Process p;
  for (int i = 0; i < n; ++i) {
    const double f = f0 + (i + uniform01(rng)) * df;
    a[i] = std::sqrt(2.0 * jonswap(f, hs, tp, gamma) * df);
    w[i] = 2.0 * std::numbers::pi * f;
    ph[i] = 2.0 * std::numbers::pi * uniform01(rng);
    p.m0 += 0.5 * a[i] * a[i];
  }
  const auto steps = static_cast<std::size_t>(duration / dt);
  for (std::size_t k = 0; k <= steps; ++k) {
    const double tk = static_cast<double>(k) * dt;
    double v = 0.0;
    for (int i = 0; i < n; ++i) v += a[i] * std::cos(w[i] * tk + ph[i]);
    p.t.push_back(tk);
    p.x.push_back(v);
  }
  return p;
}

// A narrow-band Gaussian process has Rayleigh peaks: the most probable largest of N peaks is
// sqrt(2 m0 ln N). The Weibull fit of 3 hours of peaks (about 1100 of them, in wave groups, so
// fewer independent ones) gives it to within the fit's scatter, measured over 8 records: 3 %
// standard deviation per record (a fitted shape 2 +- 0.07), so 8 % per record and 3 % on the mean
// of 8 (which also holds the band's finite width, a bias of about +1 %).
TEST(ShortTermExtreme, GaussianProcessMostProbableMaximumIsRayleigh) {
  double sum_ratio = 0.0;
  const int records = 8;
  for (int s = 0; s < records; ++s) {
    const Process p = gaussian_process(100 + s, 10800.0, 0.25);
    const double period = p.t.back() - p.t.front();
    const auto e = short_term_extreme(p.t, p.x, ExtremeMethod::peaks_weibull, period);
    const double n = e.parameter("n_short_term");
    EXPECT_EQ(n, e.parameter("n_peaks"));  // the period is the record
    const double expected = std::sqrt(2.0 * p.m0 * std::log(n));
    const double mpm = e.most_probable_maximum();
    EXPECT_NEAR(mpm / expected, 1.0, 0.08) << "seed " << 100 + s;
    sum_ratio += mpm / expected;
    // Rayleigh peaks: Weibull shape 2, scale sqrt(2 m0)
    EXPECT_NEAR(e.parameter("c"), 2.0, 0.2);
    EXPECT_NEAR(e.parameter("scale") / std::sqrt(2.0 * p.m0), 1.0, 0.05);
    // the distribution's functions agree
    for (const double q : {0.1, 0.5, 0.9, 0.999}) EXPECT_NEAR(e.cdf(e.ppf(q)), q, 1e-9);
    const double h = 1e-4 * mpm;
    EXPECT_NEAR((e.cdf(mpm + h) - e.cdf(mpm - h)) / (2.0 * h), e.pdf(mpm),
                1e-5 * e.pdf(mpm) + 1e-9);
    EXPECT_LT(e.pdf(mpm * 1.01), e.pdf(mpm));
    EXPECT_LT(e.pdf(mpm * 0.99), e.pdf(mpm));
  }
  EXPECT_NEAR(sum_ratio / records, 1.0, 0.03);
}

// The other methods on the same kind of process land on the same most probable maximum within
// their (larger) scatter.
TEST(ShortTermExtreme, MethodsAgreeOnAGaussianProcess) {
  const Process p = gaussian_process(7, 10800.0, 0.25);
  const double t_st = 1800.0;
  const auto w = short_term_extreme(p.t, p.x, ExtremeMethod::peaks_weibull, t_st);
  const double expected = std::sqrt(2.0 * p.m0 * std::log(w.parameter("n_short_term")));
  for (const ExtremeMethod m : {ExtremeMethod::peaks_weibull, ExtremeMethod::peaks_weibull_tail_fit,
                                ExtremeMethod::peaks_over_threshold}) {
    const auto e = short_term_extreme(p.t, p.x, m, t_st);
    EXPECT_NEAR(e.most_probable_maximum() / expected, 1.0, 0.08) << method_name(m);
    EXPECT_NEAR(e.cdf(e.ppf(0.5)), 0.5, 1e-9) << method_name(m);
  }
  for (const ExtremeMethod m :
       {ExtremeMethod::block_maxima_gev, ExtremeMethod::block_maxima_gumbel}) {
    const auto e = short_term_extreme(p.t, p.x, m, t_st, 600.0);
    EXPECT_EQ(e.parameter("n_blocks"), 18.0);
    EXPECT_EQ(e.parameter("blocks_short_term"), 3.0);
    EXPECT_NEAR(e.most_probable_maximum() / expected, 1.0, 0.12) << method_name(m);
    EXPECT_NEAR(e.cdf(e.ppf(0.5)), 0.5, 1e-9) << method_name(m);
  }
}

std::vector<std::vector<double>> read_columns(const std::string& file,
                                              const std::vector<std::string>& names) {
  const std::string path = kDir + file;
  return read_csv_numeric_columns(read_text_input(path), path, names).columns;
}

// Perturbing any parameter of a maximum-likelihood fit lowers the likelihood (checked through
// the short-term cdf's density at the maxima: the fit is the MLE of one block's maximum).
double block_nll(const ExtremeDistribution& d, const std::vector<double>& maxima) {
  double s = 0.0;
  for (const double v : maxima) s -= std::log(d.pdf(v));
  return s;
}

TEST(ShortTermExtreme, ExampleQoiBlockMaximaGevIsTheLikelihoodMaximum) {
  const auto cols = read_columns("example_qoi.csv", {"t_s", "qoi"});
  ASSERT_EQ(cols[0].size(), 21603u);
  const auto maxima = block_maxima(cols[0], cols[1], 600.0);
  ASSERT_EQ(maxima.size(), 18u);  // int(10800 / 600)
  for (const ExtremeMethod m :
       {ExtremeMethod::block_maxima_gev, ExtremeMethod::block_maxima_gumbel}) {
    const auto e = short_term_extreme(cols[0], cols[1], m, 600.0);
    EXPECT_EQ(e.parameter("blocks_short_term"), 1.0);
    const double best = block_nll(e, maxima);
    for (std::size_t k = 0; k < e.parameters.size(); ++k) {
      const std::string& name = e.parameters[k].first;
      if (name != "c" && name != "loc" && name != "scale") continue;
      for (const double step : {-1e-3, 1e-3}) {
        ExtremeDistribution q = e;
        q.parameters[k].second += step;
        EXPECT_GT(block_nll(q, maxima), best - 1e-9) << method_name(m) << " " << name;
      }
    }
    const auto [lo, hi] = std::minmax_element(maxima.begin(), maxima.end());
    EXPECT_GT(e.most_probable_maximum(), *lo);
    EXPECT_LT(e.most_probable_maximum(), *hi);
    EXPECT_NEAR(e.cdf(e.ppf(0.9)), 0.9, 1e-12);
  }
  // the Gumbel is the GEV of shape 0: the GEV's likelihood is at least as good
  const auto gev = short_term_extreme(cols[0], cols[1], ExtremeMethod::block_maxima_gev, 600.0);
  const auto gum = short_term_extreme(cols[0], cols[1], ExtremeMethod::block_maxima_gumbel, 600.0);
  EXPECT_LE(block_nll(gev, maxima), block_nll(gum, maxima) + 1e-9);
}

TEST(ShortTermExtreme, WeibullFitIsTheLikelihoodMaximum) {
  const Process p = gaussian_process(3, 3600.0, 0.25);
  const auto peaks = global_peaks(p.t, p.x);
  const WeibullFit f = fit_weibull(peaks);
  const auto nll = [&](double c, double s) {
    double total = 0.0;
    for (const double v : peaks) {
      const double y = v / s;
      if (y <= 0.0) return HUGE_VAL;
      total -= std::log(c / s) + (c - 1.0) * std::log(y) - std::pow(y, c);
    }
    return total;
  };
  const double best = nll(f.c, f.scale);
  for (const double d : {-2e-3, 2e-3}) {  // beyond fmin's 1e-4 tolerance
    EXPECT_GT(nll(f.c + d, f.scale), best);
    EXPECT_GT(nll(f.c, f.scale + d), best);
  }
}

TEST(ShortTermExtreme, LongTermMixture) {
  const Process a = gaussian_process(11, 3600.0, 0.25);
  Process b = a;
  for (double& v : b.x) v *= 2.0;
  const auto ea = short_term_extreme(a.t, a.x, ExtremeMethod::peaks_weibull, 3600.0);
  const auto eb = short_term_extreme(b.t, b.x, ExtremeMethod::peaks_weibull, 3600.0);
  // the Weibull scale doubles with the series (the likelihood is scale-equivariant; scipy's fmin,
  // reproduced, stops within 1e-4 absolute of the minimum, so the two fits agree to about that)
  EXPECT_NEAR(eb.parameter("scale") / ea.parameter("scale"), 2.0, 1e-3);
  EXPECT_NEAR(eb.parameter("c"), ea.parameter("c"), 1e-3);
  const std::vector<ExtremeDistribution> parts{ea, eb};
  const std::vector<double> w{3.0, 1.0};
  const auto lt = long_term_extreme(parts, w);
  EXPECT_DOUBLE_EQ(lt.weights[0], 0.75);
  const double x = ea.ppf(0.9);
  EXPECT_NEAR(lt.cdf(x), 0.75 * ea.cdf(x) + 0.25 * eb.cdf(x), 1e-15);
  for (const double q : {0.1, 0.5, 0.99}) EXPECT_NEAR(lt.cdf(lt.ppf(q)), q, 1e-10);
  EXPECT_THROW(long_term_extreme(parts, std::vector<double>{1.0}), ConfigError);
}

// MHKiT's automatic threshold test input (8683 Hs values, sampling_rate 2.97 as that test passes
// it): the threshold lies in the searched range, its unit is the series' Hazen percentile, and it
// leaves at least 2 independent storms a year.
TEST(AutomaticThreshold, MhkitHsSeries) {
  const std::string text = read_text_input(kDir + "data_loads_hs.csv");
  std::vector<double> hs;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find(',', pos);
    if (end == std::string::npos) end = text.size();
    hs.push_back(std::stod(text.substr(pos, end - pos)));
    pos = end + 1;
  }
  ASSERT_EQ(hs.size(), 8683u);
  const auto r = automatic_threshold(hs, 2.97);
  EXPECT_GT(r.threshold, 0.980);
  EXPECT_LT(r.threshold, 0.996);
  std::vector<double> sorted = hs;
  std::sort(sorted.begin(), sorted.end());
  const double v = 8683.0 * r.threshold - 0.5;
  const auto i = static_cast<std::size_t>(std::floor(v));
  const double g = v - std::floor(v);
  EXPECT_NEAR(r.threshold_unit, sorted[i] + g * (sorted[i + 1] - sorted[i]), 1e-12);
  // the threshold is a quantile of the series: about (1 - threshold) of it lies above
  const auto above =
      std::count_if(hs.begin(), hs.end(), [&](double h) { return h > r.threshold_unit; });
  EXPECT_NEAR(static_cast<double>(above) / 8683.0, 1.0 - r.threshold, 2.0 / 8683.0);
}

TEST(ShortTermExtreme, BadInputIsRefused) {
  const std::vector<double> t{0, 1, 2, 3};
  const std::vector<double> x{0, 1, -1, 0};
  EXPECT_THROW(
      short_term_extreme(t, std::vector<double>{0, 1, 2}, ExtremeMethod::peaks_weibull, 10),
      ConfigError);
  EXPECT_THROW(
      short_term_extreme(t, std::vector<double>{1, 2, 1, 0.5}, ExtremeMethod::peaks_weibull, 10),
      ConfigError);  // no up-crossing, no peak
  EXPECT_THROW(
      short_term_extreme(std::vector<double>{0, 2, 1, 3}, x, ExtremeMethod::peaks_weibull, 10),
      ConfigError);
  EXPECT_THROW(
      short_term_extreme(t, std::vector<double>{0, NAN, 1, 0}, ExtremeMethod::peaks_weibull, 10),
      ConfigError);
  EXPECT_THROW(short_term_extreme(t, x, ExtremeMethod::block_maxima_gev, 2.0), ConfigError);
  EXPECT_THROW(short_term_extreme(t, x, ExtremeMethod::peaks_weibull, -1.0), ConfigError);
  EXPECT_THROW(parse_extreme_method("weibull"), ConfigError);
  EXPECT_EQ(parse_extreme_method("block_maxima_gev"), ExtremeMethod::block_maxima_gev);
}

}  // namespace
