// Power matrix (through run_sweep) and annual energy production.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/io/io.hpp"
#include "wavebuoy/run/simulate.hpp"
#include "wavebuoy/study/matrix.hpp"

namespace {

using namespace wavebuoy;
namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("wavebuoy_test_matrix_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

Config design() {
  Config c = ConfigBuilder{}.build();
  c.sim.scheme = Scheme::rk4;
  c.wave.components = 60;
  return c;
}

MatrixOptions small(const fs::path& d, unsigned threads) {
  MatrixOptions o;
  o.hs = {0.75, 1.25};
  o.te = {5.5, 7.5};
  o.seeds = 2;
  o.duration = 60.0;
  o.threads = threads;
  o.runs_out = (d / "runs.csv").string();
  return o;
}

TEST(Matrix, FluxIsTheIecDeepWaterFormula) {
  Config c = sea_state_config(design(), 2.0, 8.0, 0.0, 60.0);
  EXPECT_EQ(c.wave.type, WaveType::jonswap);
  EXPECT_NEAR(sea_state_flux(c), 997.0 * 9.81 * 9.81 * 4.0 * 8.0 / (64.0 * std::numbers::pi), 1e-9);
  const double deep = 997.0 * 9.81 * 9.81 * 4.0 * 8.0 / (64.0 * std::numbers::pi);
  c.wave.depth = 200.0;  // deep for these periods: the quadrature agrees with the formula, up to
  EXPECT_NEAR(sea_state_flux(c) / deep, 1.0025, 5e-4);  // JONSWAP's m0 = (1.0012 Hs)^2 / 16
  c.wave.depth = 8.0;  // intermediate depth: c_g above deep water's (shoaling)
  EXPECT_GT(sea_state_flux(c), 1.05 * deep);
  c.wave.depth = 2.0;  // shallow: c_g -> sqrt(g h), below deep water's
  EXPECT_LT(sea_state_flux(c), 0.9 * deep);
}

TEST(Matrix, MeansOverSeedsSameBytesForAnyThreadCount) {
  const fs::path d1 = scratch("t1"), d2 = scratch("t2");
  const MatrixReport a = run_power_matrix(design(), small(d1, 1));
  const MatrixReport b = run_power_matrix(design(), small(d2, 2));
  EXPECT_EQ(a.runs, 8u);
  EXPECT_EQ(power_matrix_csv(a.matrix), power_matrix_csv(b.matrix));
  EXPECT_EQ(read_file(small(d1, 1).runs_out), read_file(small(d2, 2).runs_out));
  // Bin (1.25 m, 7.5 s) is the mean of its two seeds run directly.
  const Config c0 = sea_state_config(design(), 1.25, 7.5, 0.0, 60.0);
  const Config c1 = sea_state_config(design(), 1.25, 7.5, 1.0, 60.0);
  const double p0 = simulate(c0).summary.mean_electrical_power_w;
  const double p1 = simulate(c1).summary.mean_electrical_power_w;
  const PowerMatrix& m = a.matrix;
  EXPECT_DOUBLE_EQ(m.power[m.index(1, 1)], 0.5 * (p0 + p1));
  EXPECT_NEAR(m.spread[m.index(1, 1)], std::abs(p0 - p1) / std::sqrt(2.0), 1e-9);
  EXPECT_NE(p0, p1);
  EXPECT_NEAR(m.capture[m.index(1, 1)], m.power[m.index(1, 1)] / sea_state_flux(c0), 1e-12);
  // More wave, more power.
  EXPECT_GT(m.power[m.index(1, 0)], m.power[m.index(0, 0)]);
  // CSV round trip.
  const PowerMatrix back = parse_power_matrix_csv(power_matrix_csv(m), "m.csv");
  EXPECT_EQ(back.hs, m.hs);
  EXPECT_EQ(back.te, m.te);
  EXPECT_EQ(back.power, m.power);
  EXPECT_EQ(back.seeds, 2);
  EXPECT_NEAR(back.width, 1.0, 1e-12);
  const nlohmann::json j = power_matrix_json(m);
  EXPECT_EQ(j.at("bins").size(), 4u);
  // Resume of a finished matrix recomputes nothing and gives the same matrix.
  MatrixOptions again = small(d1, 1);
  again.resume = true;
  const MatrixReport r = run_power_matrix(design(), again);
  EXPECT_EQ(r.computed, 0u);
  EXPECT_EQ(power_matrix_csv(r.matrix), power_matrix_csv(m));
  fs::remove_all(d1);
  fs::remove_all(d2);
}

TEST(Matrix, AnnualEnergyFromMatrixAndFromDesignAgree) {
  const fs::path d = scratch("aep");
  const MatrixReport mr = run_power_matrix(design(), small(d, 0));
  StdmetData data;
  auto add = [&](double hs, double apd, int n) {
    for (int i = 0; i < n; ++i) data.records.push_back({{}, hs, 8.0, apd});
  };
  const double tz = tz_over_tp(1.0) / te_over_tp(1.0);  // APD giving Te exactly
  add(0.8, 5.5 * tz, 3);                                // bin (0.75, 5.5)
  add(1.3, 7.4 * tz, 1);                                // bin (1.25, 7.5)
  add(4.0, 7.4 * tz, 1);                                // outside
  const ScatterTable site = scatter_table(data, mr.matrix.hs, mr.matrix.te);
  EXPECT_EQ(site.records, 5.0);
  EXPECT_EQ(site.outside, 1.0);
  const AepResult a = annual_energy(mr.matrix, site, design());
  const PowerMatrix& m = mr.matrix;
  const double mean = 0.6 * m.power[m.index(0, 0)] + 0.2 * m.power[m.index(1, 1)];
  EXPECT_NEAR(a.mean_power_w, mean, 1e-9);
  EXPECT_NEAR(a.aep_kwh, 8766.0 * mean / 1000.0, 1e-9);
  EXPECT_NEAR(a.outside_share, 0.2, 1e-15);
  EXPECT_GT(a.capture_width_ratio, 0.0);
  AepOptions opt;
  opt.seeds = 2;
  opt.duration = 60.0;
  opt.threads = 2;
  const AepResult b = annual_energy(design(), site, opt);
  EXPECT_NEAR(b.mean_power_w, a.mean_power_w, 1e-9 * a.mean_power_w);
  EXPECT_EQ(b.outside_share, a.outside_share);
  opt.threads = 1;
  EXPECT_EQ(annual_energy(design(), site, opt).mean_power_w, b.mean_power_w);
  // A scatter bin the matrix lacks is an error.
  const ScatterTable other = scatter_table(data, {0.75, 1.25, 1.75}, {5.5, 7.5});
  StdmetData more = data;
  more.records.push_back({{}, 1.8, 8.0, 5.5 * tz});
  EXPECT_THROW(
      (void)annual_energy(m, scatter_table(more, {0.75, 1.25, 1.75}, {5.5, 7.5}), design()),
      ConfigError);
  (void)other;
  fs::remove_all(d);
}

// Issue #11 §5: the power-matrix reader refuses what would give "nan kWh" or a silently wrong
// AEP, at the offending cell.
TEST(Matrix, ReaderRefusesNonFiniteNegativeAndDuplicateBins) {
  const std::string header =
      "hs_m,te_s,mean_power_w,std_power_w,energy_flux_w_per_m,capture_width_m,"
      "capture_width_ratio,seeds\n";
  const auto error = [&](const std::string& rows) -> std::string {
    try {
      (void)parse_power_matrix_csv(header + rows, "m.csv");
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "no error";
  };
  const std::string ok = "0.75,5.5,100,1,1000,0.1,0.1,1\n";
  EXPECT_EQ(error(ok), "no error");
  EXPECT_EQ(error(ok + "1.25,5.5,NaN,1,1000,0.1,0.1,1\n"),
            "m.csv:3:10: mean_power_w: 'NaN' is not a finite number");
  EXPECT_EQ(error("0.75,5.5,100,inf,1000,0.1,0.1,1\n"),
            "m.csv:2:14: std_power_w: 'inf' is not a finite number");
  EXPECT_EQ(error("0.75,5.5,-3,1,1000,0.1,0.1,1\n"), "m.csv:2:10: mean_power_w = -3 must be >= 0");
  EXPECT_EQ(error("-0.75,5.5,3,1,1000,0.1,0.1,1\n"), "m.csv:2:1: hs_m = -0.75 must be > 0");
  EXPECT_EQ(error("0.75,0,3,1,1000,0.1,0.1,1\n"), "m.csv:2:6: te_s = 0 must be > 0");
  EXPECT_EQ(error("0.75,5.5,3,1,1000,0.1,0.1,1.5\n"),
            "m.csv:2:27: seeds = 1.5 must be a whole number >= 1");
  EXPECT_EQ(error(ok + "0.75,5.50,900,1,1000,0.1,0.1,1\n"),
            "m.csv:3:1: duplicate bin hs = 0.75 m, te = 5.5 s (first at line 2)");
  EXPECT_EQ(error(ok + "1.25,6.5,100,1,1000,0.1,0.1,1\n"),
            "m.csv: the matrix is not a full Hm0 x Te grid: no bin hs = 0.75 m, te = 6.5 s");
  EXPECT_EQ(error(""), "m.csv: the matrix has no bins");
  EXPECT_EQ(error("0.75,5.5,100\n"), "m.csv:2:1: expected 8 numbers as in the header, got 3 cells");
}

// Issue #23 §3, §5: a matrix that its own reader would refuse (a bin given twice), a sea it would
// silently replace (a given regular wave, a record) and more runs than a study may have are
// refused before anything runs or is allocated (1e9 seeds took 5 GB).
TEST(Matrix, BinsTwiceReplacedSeasAndTooManyRunsAreRefused) {
  const fs::path d = scratch("refused");
  MatrixOptions o = small(d, 1);
  o.hs = {1.0, 1.0};
  EXPECT_THROW((void)run_power_matrix(design(), o), ConfigError);
  o = small(d, 1);
  o.te = {5.5, 6.5, 5.5};
  EXPECT_THROW((void)run_power_matrix(design(), o), ConfigError);
  o = small(d, 1);
  o.seeds = 1000000000;
  try {
    (void)run_power_matrix(design(), o);
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("exceed the limit"), std::string::npos) << e.what();
  }
  Config rec = design();
  rec.wave.type = WaveType::record;
  EXPECT_THROW(check_matrix_sea(rec, {}), ConfigError);
  Config reg = design();  // the default regular wave: each bin's JONSWAP, as documented
  EXPECT_NO_THROW(check_matrix_sea(reg, {"default"}));
  try {
    check_matrix_sea(reg, {"--set wave.type=regular"});
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--set wave.type=regular"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(d / "runs.csv"));
  fs::remove_all(d);
}

}  // namespace
