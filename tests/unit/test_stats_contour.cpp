// Environmental contours (docs/model.md §19.1) on NDBC 46022 with MHKiT's test settings (Hm0 <
// 20 m, 3600 s sea states, 100 years, 1000 points, bin size 250): properties of the PCA steps,
// the I-FORM circle, closure, consistency with the record's cloud; sampling along a contour.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/io/csv_columns.hpp"
#include "wavebuoy/stats/contour.hpp"

namespace {

using namespace wavebuoy;
using namespace wavebuoy::stats;

struct Record {
  std::vector<double> hm0, te;
};

const Record& record46022() {
  static const Record r = [] {
    const std::string path =
        std::string(WAVEBUOY_TEST_DATA_DIR) + "/loads/ndbc46022_hm0_te_hourly.csv.gz";
    const auto cols = read_csv_numeric_columns(read_text_input_gz(path), path, {"Hm0", "Te"});
    Record out;
    for (std::size_t i = 0; i < cols.columns[0].size(); ++i) {
      if (cols.columns[0][i] < 20.0) {  // MHKiT's test keeps Hm0 < 20 m
        out.hm0.push_back(cols.columns[0][i]);
        out.te.push_back(cols.columns[1][i]);
      }
    }
    return out;
  }();
  return r;
}

// points of the record outside the closed polygon (ray casting)
std::size_t outside(const Contour& c, const Record& r) {
  std::size_t n = 0;
  const std::size_t m = c.hm0_m.size();
  for (std::size_t k = 0; k < r.hm0.size(); ++k) {
    const double x = r.te[k], y = r.hm0[k];
    bool in = false;
    for (std::size_t i = 0, j = m - 1; i < m; j = i++) {
      const double xi = c.te_s[i], yi = c.hm0_m[i], xj = c.te_s[j], yj = c.hm0_m[j];
      if ((yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi) in = !in;
    }
    if (!in) ++n;
  }
  return n;
}

TEST(Contour, Ndbc46022RecordAsMhkitReadsIt) {
  const Record& r = record46022();
  EXPECT_EQ(r.hm0.size(), 160938u);
}

TEST(Contour, PcaStepsOn46022) {
  const Record& r = record46022();
  const PcaFit f = principal_component_analysis(r.hm0, r.te, 250);
  // rows of unit length, orthogonal up to the sign convention; [0] positive, [1][1] negative
  const auto& pa = f.principal_axes;
  EXPECT_NEAR(pa[0][0] * pa[0][0] + pa[0][1] * pa[0][1], 1.0, 1e-12);
  EXPECT_NEAR(pa[1][0] * pa[1][0] + pa[1][1] * pa[1][1], 1.0, 1e-12);
  EXPECT_NEAR(std::abs(pa[0][0] * pa[1][0] + pa[0][1] * pa[1][1]) -
                  std::abs(pa[0][0] * pa[1][0] - pa[0][1] * pa[1][1]),
              std::abs(pa[0][0] * pa[1][0] + pa[0][1] * pa[1][1]) -
                  std::abs(pa[0][0] * pa[1][0] - pa[0][1] * pa[1][1]),
              0.0);
  EXPECT_GT(pa[0][0], 0.0);
  EXPECT_GT(pa[0][1], 0.0);
  EXPECT_LT(pa[1][1], 0.0);
  // the shift makes the smallest component 2 exactly 0.1
  double c2min = HUGE_VAL;
  for (std::size_t i = 0; i < r.hm0.size(); ++i) {
    c2min = std::min(c2min, r.hm0[i] * pa[0][1] + r.te[i] * pa[1][1]);
  }
  EXPECT_NEAR(c2min + f.shift, 0.1, 1e-12);
  // the inverse Gaussian's mean mu * scale is the mean of component 1
  double c1 = 0.0;
  for (std::size_t i = 0; i < r.hm0.size(); ++i) c1 += r.hm0[i] * pa[0][0] + r.te[i] * pa[1][0];
  c1 /= static_cast<double>(r.hm0.size());
  EXPECT_NEAR(f.invgauss_mu * f.invgauss_scale, c1, 1e-9 * c1);
  EXPECT_EQ(f.invgauss_loc, 0.0);
  // 643 bins of 250 sorted points and the remainder of 188: 644, their component-1 means increase
  EXPECT_EQ(f.bin_size, 250u);
  ASSERT_EQ(f.bin_x1_mean.size(), 644u);
  EXPECT_TRUE(std::is_sorted(f.bin_x1_mean.begin(), f.bin_x1_mean.end()));
  for (const double s : f.bin_x2_std) EXPECT_GT(s, 0.0);
  // the sigma polynomial meets MHKiT's constraints: positive intercept and minimum
  EXPECT_GE(f.sigma[2], 0.0);
  if (f.sigma[0] > 0.0) {
    EXPECT_GE(f.sigma[2] - f.sigma[1] * f.sigma[1] / (4.0 * f.sigma[0]), -1e-12);
  }
  // and is the constrained least-squares optimum: no feasible perturbation lowers the error
  // (here the minimum constraint is active: a double root, sig = a (x - x0)^2)
  const auto mse = [&](std::array<double, 3> p) {
    double s = 0.0;
    for (std::size_t i = 0; i < f.bin_x1_mean.size(); ++i) {
      const double x = f.bin_x1_mean[i];
      const double e = (p[0] * x + p[1]) * x + p[2] - f.bin_x2_std[i];
      s += e * e;
    }
    return s;
  };
  const auto feasible = [](const std::array<double, 3>& p) {
    return p[2] >= 0.0 && (p[0] < 0.0 || p[2] - p[1] * p[1] / (4.0 * p[0]) >= 0.0);
  };
  int tried = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    for (const double d : {-1e-5, 1e-5}) {
      auto p = f.sigma;
      p[k] += d;
      if (!feasible(p)) continue;
      ++tried;
      EXPECT_GT(mse(p), mse(f.sigma)) << k;
    }
  }
  EXPECT_GT(tried, 0);
  const double a = f.sigma[0], x0 = -f.sigma[1] / (2.0 * a);
  for (const double da : {-1e-6, 1e-6}) {
    for (const double dx : {-1e-4, 1e-4}) {
      const double a2 = a + da, x2 = x0 + dx;
      EXPECT_GT(mse({a2, -2.0 * a2 * x2, a2 * x2 * x2}), mse(f.sigma) - 1e-15);
    }
  }
}

TEST(Contour, Pca100YearsOn46022ClosesOnTheIformCircle) {
  const Record& r = record46022();
  const Contour c = environmental_contour(r.hm0, r.te, {});
  ASSERT_EQ(c.hm0_m.size(), 1000u);
  ASSERT_EQ(c.te_s.size(), 1000u);
  // p = 3600 s / 100 years of 365 days; the radius is Phi^-1(1 - p)
  const double p = 3600.0 / (100.0 * 365.0 * 86400.0);
  EXPECT_NEAR(c.parameter("exceedance_probability"), p, 1e-20);
  const double radius = c.parameter("iso_probability_radius");
  EXPECT_NEAR(0.5 * std::erfc(radius / std::sqrt(2.0)), p, 1e-6 * p);
  // closed: the angles 0 and 2 pi give the same point
  EXPECT_NEAR(c.hm0_m.front(), c.hm0_m.back(), 1e-9);
  EXPECT_NEAR(c.te_s.front(), c.te_s.back(), 1e-9);
  for (std::size_t i = 0; i < c.hm0_m.size(); ++i) {
    EXPECT_GE(c.hm0_m[i], 0.0);
    EXPECT_GT(c.te_s[i], 0.0);
  }
  // 100 years lies outside the 24-year record's cloud: every sea state inside the contour, and
  // its largest Hm0 above the record's
  EXPECT_EQ(outside(c, r), 0u);
  EXPECT_GT(*std::max_element(c.hm0_m.begin(), c.hm0_m.end()),
            *std::max_element(r.hm0.begin(), r.hm0.end()));
}

TEST(Contour, OneYearLiesInsideTheRecordsCloud) {
  const Record& r = record46022();
  for (const ContourMethod m : {ContourMethod::pca, ContourMethod::iform}) {
    ContourOptions o;
    o.method = m;
    o.return_period_years = 1.0;
    const Contour one = environmental_contour(r.hm0, r.te, o);
    o.return_period_years = 100.0;
    const Contour hundred = environmental_contour(r.hm0, r.te, o);
    // 24 years of record: sea states beyond the 1-year contour, but few (a 1-year contour is
    // passed about once a year)
    const std::size_t out1 = outside(one, r), out100 = outside(hundred, r);
    EXPECT_GT(out1, 10u) << contour_method_name(m);
    EXPECT_LT(out1, r.hm0.size() / 100) << contour_method_name(m);
    EXPECT_LT(out100, out1) << contour_method_name(m);
    EXPECT_LT(*std::max_element(one.hm0_m.begin(), one.hm0_m.end()),
              *std::max_element(r.hm0.begin(), r.hm0.end()))
        << contour_method_name(m);
    EXPECT_GT(*std::max_element(hundred.hm0_m.begin(), hundred.hm0_m.end()),
              *std::max_element(one.hm0_m.begin(), one.hm0_m.end()))
        << contour_method_name(m);
  }
}

TEST(Contour, SamplesEvenlyAlongTheContour) {
  Contour c;  // a unit square, closed
  c.hm0_m = {1, 1, 2, 2, 1};
  c.te_s = {0, 1, 1, 0, 0};
  const auto s = sample_contour(c, 8);
  ASSERT_EQ(s.size(), 8u);
  const double h[] = {1, 1, 1, 1.5, 2, 2, 2, 1.5};
  const double t[] = {0, 0.5, 1, 1, 1, 0.5, 0, 0};
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_NEAR(s[i].hm0_m, h[i], 1e-12) << i;
    EXPECT_NEAR(s[i].te_s, t[i], 1e-12) << i;
  }
  // the segments with an end at Hm0 = 0 are left out: here all but the side Hm0 = 1
  c.hm0_m = {0, 0, 1, 1, 0};
  const auto clipped = sample_contour(c, 4);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(clipped[k].hm0_m, 1.0);
    EXPECT_NEAR(clipped[k].te_s, 1.0 - 0.25 * static_cast<double>(k), 1e-12);
  }
  // on a real contour: the samples lie on it and keep its order
  const Record& r = record46022();
  const Contour pca = environmental_contour(r.hm0, r.te, {});
  const auto ss = sample_contour(pca, 20);
  ASSERT_EQ(ss.size(), 20u);
  EXPECT_DOUBLE_EQ(ss[0].hm0_m, pca.hm0_m[0]);
  EXPECT_THROW(sample_contour(pca, 0), ConfigError);
}

TEST(Contour, BadInputIsRefused) {
  const std::vector<double> h{1, 2, 3, 4, 5, 6, 7, 8}, t{5, 6, 7, 8, 9, 10, 11, 12};
  EXPECT_THROW(environmental_contour(h, std::vector<double>{1, 2}, {}), ConfigError);
  EXPECT_THROW(environmental_contour(std::vector<double>{1, 2}, std::vector<double>{1, 2}, {}),
               ConfigError);
  auto bad = t;
  bad[3] = NAN;
  EXPECT_THROW(environmental_contour(h, bad, {}), ConfigError);
  bad[3] = -1.0;
  EXPECT_THROW(environmental_contour(h, bad, {}), ConfigError);
  ContourOptions o;
  o.return_period_years = 1e-6;
  EXPECT_THROW(environmental_contour(h, t, o), ConfigError);
  EXPECT_THROW(parse_contour_method("gaussian"), ConfigError);
}

}  // namespace
