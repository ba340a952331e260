// `wavebuoy contour`, `extremes --series` and `loads --series` (docs/guide/loads.md): outputs on
// the MHKiT data, JSON fields, exit codes of bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_harness.hpp"

namespace {

using namespace wavebuoy_test;
const std::string kData = std::string(WAVEBUOY_SOURCE_DIR) + "/tests/data/loads/";

TEST(CliLoads, ContourOf46022JsonSamplesAndPlot) {
  const fs::path d = scratch("contour_46022");
  const CliRun r = wavebuoy_cli("contour --input '" + kData +
                                    "ndbc46022_hm0_te_hourly.csv.gz' --samples 5 --out s.csv "
                                    "--plot c.png --json",
                                d);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["rows"], 163880);
  EXPECT_EQ(j["used"], 160938);
  EXPECT_EQ(j["dropped"]["hm0_at_or_above_max"], 2942);
  EXPECT_EQ(j["hm0_m"].size(), 1000u);
  EXPECT_EQ(j["te_s"].size(), 1000u);
  EXPECT_EQ(j["samples"].size(), 5u);
  EXPECT_EQ(j["method"], "pca");
  EXPECT_EQ(j["parameters"]["bins"], 644.0);
  const std::string csv = slurp(d / "s.csv");
  EXPECT_EQ(csv.rfind("hm0_m,te_s\n", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 6);
  EXPECT_TRUE(png_of_size(d / "c.png", 1200, 900));
  // the text output names what was dropped
  const CliRun t = wavebuoy_cli("contour --method iform --return-period 50 --input '" + kData +
                                    "ndbc46022_hm0_te_hourly.csv.gz'",
                                d);
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_TRUE(contains(t.out, "2942 with Hm0 >= 20 m")) << t.out;
  EXPECT_TRUE(contains(t.out, "iform contour, 50-year return period")) << t.out;
}

TEST(CliLoads, ContourOfAnNdbcStdmetFile) {
  const fs::path d = scratch("contour_ndbc");
  const CliRun r = wavebuoy_cli("contour --ndbc '" + std::string(WAVEBUOY_SOURCE_DIR) +
                                    "/tests/data/ndbc/41009h2021.txt' --return-period 50 --json",
                                d);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["used"], 1986);  // the rows with WVHT and APD (tests/data/ndbc/README.md)
  EXPECT_EQ(j["dropped"]["non_finite"], 11993 - 1986);
  EXPECT_EQ(j["hm0_m"].size(), 1000u);
  // the quarter's record is too short for I-FORM's quadratic spread of ln Te: exit 3, said why
  const CliRun f =
      wavebuoy_cli("contour --method iform --return-period 50 --ndbc '" +
                       std::string(WAVEBUOY_SOURCE_DIR) + "/tests/data/ndbc/41009h2021.txt'",
                   d);
  EXPECT_EQ(f.code, 3);
  EXPECT_TRUE(contains(f.err, "extrapolates below 0")) << f.err;
}

TEST(CliLoads, ContourBadInputIsExit2) {
  const fs::path d = scratch("contour_bad");
  { std::ofstream(d / "x.csv") << "a,b\n1,2\n"; }
  CliRun r = wavebuoy_cli("contour --input x.csv", d);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "no column 'Hm0'")) << r.err;
  r = wavebuoy_cli("contour", d);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "--input FILE.csv[.gz] or --ndbc FILE")) << r.err;
  r = wavebuoy_cli("contour --input missing.csv", d);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "cannot read")) << r.err;
  { std::ofstream(d / "bad.csv.gz") << "\x1f\x8b not really gzip"; }
  r = wavebuoy_cli("contour --input bad.csv.gz", d);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "not a valid gzip file")) << r.err;
  r = wavebuoy_cli("contour --input '" + kData + "ndbc46022_hm0_te_hourly.csv.gz' --plot c.txt", d);
  EXPECT_EQ(r.code, 2);
}

TEST(CliLoads, ExtremesOfTheQoiRecord) {
  const fs::path d = scratch("extremes_qoi");
  const CliRun r = wavebuoy_cli("extremes --series '" + kData +
                                    "example_qoi.csv' --time-column t_s --column qoi --method "
                                    "block_maxima_gev --duration 600 --at 1.2,1.5 --quantile 0.9 "
                                    "--json",
                                d);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["method"], "block_maxima_gev");
  EXPECT_EQ(j["parameters"]["n_blocks"], 18.0);
  ASSERT_EQ(j["cdf_at"].size(), 2u);
  EXPECT_LT(j["cdf_at"][0]["cdf"].get<double>(), j["cdf_at"][1]["cdf"].get<double>());
  EXPECT_EQ(j["quantile"]["q"], 0.9);
  EXPECT_GT(j["quantile"]["value"].get<double>(), j["most_probable_maximum"].get<double>());
  EXPECT_TRUE(j.contains("parameter_convention"));
  for (const char* m :
       {"peaks_weibull", "peaks_weibull_tail_fit", "peaks_over_threshold", "block_maxima_gumbel"}) {
    const CliRun e = wavebuoy_cli("extremes --series '" + kData +
                                      "example_qoi.csv' --time-column t_s --column qoi "
                                      "--method " +
                                      std::string(m) + " --duration 1800",
                                  d);
    EXPECT_EQ(e.code, 0) << m << e.err;
    EXPECT_TRUE(contains(e.out, "most probable maximum")) << m;
  }
  const CliRun bad = wavebuoy_cli("extremes --series '" + kData +
                                      "example_qoi.csv' --time-column t_s --column qoi --method "
                                      "gev --duration 600",
                                  d);
  EXPECT_EQ(bad.code, 2);
  EXPECT_TRUE(contains(bad.err, "unknown method 'gev'")) << bad.err;
}

// The time series `wavebuoy simulate --timeseries` writes (text columns mode and load besides
// the numbers) is a series input as it is.
TEST(CliLoads, SimulateTimeSeriesIsASeries) {
  const fs::path d = scratch("loads_simulate");
  ASSERT_EQ(wavebuoy_cli("simulate --duration 600 --timeseries ts.csv", d).code, 0);
  const CliRun e = wavebuoy_cli(
      "extremes --series ts.csv --column tension --method peaks_weibull --duration 10800 "
      "--center mean --json",
      d);
  ASSERT_EQ(e.code, 0) << e.err;
  const nlohmann::json j = nlohmann::json::parse(e.out);
  EXPECT_GT(j["offset"].get<double>(), 0.0);  // the mean tension
  EXPECT_GT(j["most_probable_maximum"].get<double>(), j["offset"].get<double>());
  // without --center the tension (always positive) has no zero up-crossing: exit 2, said why
  const CliRun n = wavebuoy_cli(
      "extremes --series ts.csv --column tension --method peaks_weibull --duration 10800", d);
  EXPECT_EQ(n.code, 2);
  EXPECT_TRUE(contains(n.err, "--center mean")) << n.err;
  const CliRun l =
      wavebuoy_cli("loads --series ts.csv --column tension --m 3 --data-length 600 --json", d);
  ASSERT_EQ(l.code, 0) << l.err;
  EXPECT_GT(nlohmann::json::parse(l.out)["del"].get<double>(), 0.0);
}

TEST(CliLoads, LoadsOfASeries) {
  const fs::path d = scratch("loads_series");
  const CliRun r = wavebuoy_cli("loads --series '" + kData +
                                    "example_qoi.csv' --column qoi --m 4 --bins 100 "
                                    "--data-length 10800 --sn-k 1e6 --json",
                                d);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["del"].get<double>(), 0.0);
  EXPECT_GT(j["cycles"].get<double>(), 1000.0);
  EXPECT_GT(j["miner_damage"].get<double>(), 0.0);
  // a sine: DEL = (2a + 0.005) (n / T)^(1/m) (numpy's histogram of equal ranges)
  {
    std::ofstream f(d / "sine.csv");
    f << "t,y\n";
    for (int i = 0; i <= 4000; ++i) {
      f << i * 0.1 << ',' << (i == 4000 ? 0.0 : 3.0 * std::sin(2.0 * M_PI * i / 40.0)) << '\n';
    }
  }
  const CliRun s =
      wavebuoy_cli("loads --series sine.csv --column y --m 3 --data-length 400 --json", d);
  ASSERT_EQ(s.code, 0) << s.err;
  const nlohmann::json js = nlohmann::json::parse(s.out);
  EXPECT_EQ(js["cycles"], 100.0);
  EXPECT_NEAR(js["del"].get<double>(), 6.005 * std::cbrt(100.0 / 400.0), 1e-6);
  // bad input: no --m, a missing value
  EXPECT_EQ(wavebuoy_cli("loads --series sine.csv --column y --data-length 400", d).code, 2);
  { std::ofstream(d / "gap.csv") << "t,y\n0,1\n1,\n2,3\n"; }
  const CliRun g = wavebuoy_cli("loads --series gap.csv --column y --m 3 --data-length 2", d);
  EXPECT_EQ(g.code, 2);
  EXPECT_TRUE(contains(g.err, "gap.csv:3:1")) << g.err;
}

}  // namespace
