// Loads and survival (docs/model.md §19.4-19.6): the responses of a run, the extremes of a
// Gaussian response, the distributions kept as numbers, run_sweep's custom cases (threads,
// resume), a small survival study on a contour and over a scatter table, the site's fatigue.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <string>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/io/io.hpp"
#include "wavebuoy/run/responses.hpp"
#include "wavebuoy/stats/contour.hpp"
#include "wavebuoy/stats/extremes.hpp"
#include "wavebuoy/study/site.hpp"
#include "wavebuoy/study/survival.hpp"
#include "wavebuoy/study/sweep.hpp"

namespace wavebuoy {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("wavebuoy_test_survival_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

Config irregular(double duration, std::initializer_list<std::string> extra = {}) {
  ConfigBuilder b;
  for (const char* o : {"sim.scheme=rk4", "wave.type=jonswap", "wave.hs=1", "wave.tp=6"}) {
    b.apply_override(o);
  }
  b.apply_override("sim.duration=" + std::to_string(duration));
  for (const auto& o : extra) b.apply_override(o);
  return b.build();
}

TEST(Responses, SeriesOfARun) {
  const Config c = irregular(120.0);
  RunOptions ro;
  ro.record_timeseries = true;
  const Result run = simulate(c, ro);
  const ResponseSeries r = response_series(c, run.series, run.summary.z_equilibrium_m);
  ASSERT_EQ(r.t.size(), run.series.size());
  const double g = c.pto.chain_ratio * c.pto.gear_ratio / c.pto.sprocket_radius;
  for (std::size_t i = 0; i < r.t.size(); i += 97) {
    EXPECT_EQ(r[Response::tension][i], run.series.tension[i]);
    EXPECT_EQ(r[Response::rpm][i], run.series.rpm[i]);
    EXPECT_DOUBLE_EQ(r[Response::torque][i], (run.series.tension[i] - c.pto.spool_tension) / g);
    EXPECT_EQ(r[Response::excursion][i], std::abs(run.series.z[i] - run.summary.z_equilibrium_m));
    EXPECT_EQ(r[Response::speed][i], std::abs(run.series.zdot[i]));
  }
  // The series' largest tension is at most the summary's refined peak.
  const double tmax = *std::max_element(r[Response::tension].begin(), r[Response::tension].end());
  EXPECT_LE(tmax, run.summary.peak_tension_n * (1 + 1e-12));
  EXPECT_GT(tmax, 0.99 * run.summary.peak_tension_n);
  // The streaming collector (run_responses) gives exactly the same, and leaves the series empty.
  const ResponseSeries again = run_responses(c);
  EXPECT_EQ(again.t, r.t);
  EXPECT_EQ(again.x, r.x);
  ResponseCollector collect(c, 10);
  RunOptions so;
  so.sink = &collect;
  const Result streamed = simulate(c, so);
  EXPECT_EQ(streamed.series.size(), 0u);
  EXPECT_EQ(streamed.summary.peak_tension_n, run.summary.peak_tension_n);
  EXPECT_EQ(collect.finish(streamed.summary.z_equilibrium_m).x, r.x);
}

// A distribution kept as numbers and shifted: the same cdf.
TEST(Survival, DistributionsAsNumbersAndShifted) {
  const Config c = irregular(1200.0);
  const ResponseSeries r = run_responses(c);
  for (const char* m : {"peaks_weibull", "peaks_weibull_tail_fit", "peaks_over_threshold",
                        "block_maxima_gev", "block_maxima_gumbel"}) {
    ShortTermOptions o;
    o.method = m;
    o.short_term_s = 3600.0;
    o.block_s = 60.0;
    const ResponseExtreme e = response_extreme(r.t, r[Response::tension], o);
    const stats::ExtremeDistribution back =
        extreme_from_values(e.distribution.method, extreme_values(e.distribution));
    const stats::ExtremeDistribution moved = shifted(e.distribution, 123.0);
    for (double q : {0.1, 0.5, 0.9}) {
      const double x = e.distribution.ppf(q);
      EXPECT_EQ(back.cdf(x), e.distribution.cdf(x)) << m;
      EXPECT_NEAR(moved.cdf(x + 123.0), e.distribution.cdf(x), 1e-12) << m;
    }
    EXPECT_GE(e.mpm, 0.5 * e.maximum) << m;
    // (A GEV of 20 block maxima may extrapolate a heavy tail: finite is all that is asked of it.)
    if (std::string(m) != "block_maxima_gev") EXPECT_LE(e.mpm, 2.0 * e.maximum) << m;
    EXPECT_TRUE(std::isfinite(e.mpm)) << m;
  }
}

// docs/validation.md "Survival": the heave of a linear PTO in small waves (linear hydrostatics,
// no drag) is a linear response, close to a Gaussian process; its peaks are near Rayleigh, and the
// most probable maximum of N peaks is about sqrt(2 m0 ln N). The tail fit's MPM over each 1-hour
// run lies within 8 % of it, the mean over 6 seeds within 6 % (measured 2026-12-22: 0.93-1.02 per
// seed, mean 0.958: the sea's random phases with deterministic amplitudes make the tails a little
// lighter than Gaussian, as the runs' own maxima show, mean 0.96), and so do the runs' maxima.
TEST(Survival, GaussianResponseExtremes) {
  double sum_ratio = 0.0, sum_max = 0.0;
  const int seeds = 6;
  for (int s = 0; s < seeds; ++s) {
    const Config c =
        irregular(3600.0, {"wave.hs=0.2", "pto.type=linear", "pto.damping=800",
                           "hydro.hydrostatics=linear", "hydro.drag_coefficient=0",
                           "hydro.froude_krylov=false", "wave.seed=" + std::to_string(s)});
    RunOptions ro;
    ro.record_timeseries = true;
    const Result run = simulate(c, ro);
    std::vector<double> y(run.series.z.size());
    for (std::size_t i = 0; i < y.size(); ++i) y[i] = run.series.z[i] - run.summary.z_equilibrium_m;
    const double mean = std::accumulate(y.begin(), y.end(), 0.0) / static_cast<double>(y.size());
    double m0 = 0.0;
    for (double& v : y) {
      v -= mean;
      m0 += v * v;
    }
    m0 /= static_cast<double>(y.size());
    const double n = static_cast<double>(stats::global_peaks(run.series.t, y).size());
    const double expected = std::sqrt(2.0 * m0 * std::log(n));
    const double span = run.series.t.back() - run.series.t.front();
    const stats::ExtremeDistribution d = stats::short_term_extreme(
        run.series.t, y, stats::ExtremeMethod::peaks_weibull_tail_fit, span);
    const double ratio = d.most_probable_maximum() / expected;
    EXPECT_NEAR(ratio, 1.0, 0.08) << "seed " << s << " N = " << n << " m0 = " << m0;
    sum_ratio += ratio;
    sum_max += *std::max_element(y.begin(), y.end()) / expected;
  }
  EXPECT_NEAR(sum_ratio / seeds, 1.0, 0.06);
  EXPECT_NEAR(sum_max / seeds, 1.0, 0.08);
}

// run_sweep's custom cases: the same bytes for 1 and 2 threads, and an interrupted study resumed.
TEST(Survival, CustomCasesThreadsAndResume) {
  const fs::path d = scratch("custom");
  Grid g;
  g.axes.push_back({"point", {0, 1, 2, 3, 4}, "point"});
  g.axes.push_back({"seed", {0, 1}, "seed"});
  CaseEvaluator ev;
  ev.columns = {"a", "b"};
  ev.identity = "test";
  ev.evaluate = [](const std::vector<double>& x) {
    return std::vector<double>{x[0] * 10 + x[1], std::sqrt(x[0] + x[1] + 0.5)};
  };
  const Config base = ConfigBuilder{}.build();
  SweepOptions o;
  o.evaluator = &ev;
  o.out = (d / "one.csv").string();
  o.threads = 1;
  const SweepReport one = run_sweep(base, g, o);
  EXPECT_EQ(one.table.at(7, "a"), 31.0);
  o.out = (d / "two.csv").string();
  o.threads = 2;
  (void)run_sweep(base, g, o);
  EXPECT_EQ(read_file((d / "one.csv").string()), read_file((d / "two.csv").string()));
  o.out = (d / "cut.csv").string();
  o.progress = [](std::size_t done, std::size_t, std::size_t) { return done < 4; };
  EXPECT_TRUE(run_sweep(base, g, o).interrupted);
  o.progress = nullptr;
  o.resume = true;
  const SweepReport resumed = run_sweep(base, g, o);
  EXPECT_EQ(resumed.computed, 10u - 4u);
  EXPECT_EQ(read_file(o.out), read_file((d / "one.csv").string()));
  // Another identity: the journal is another study's.
  o.out = (d / "cut2.csv").string();
  o.resume = false;
  o.progress = [](std::size_t done, std::size_t, std::size_t) { return done < 4; };
  (void)run_sweep(base, g, o);
  CaseEvaluator other = ev;
  other.identity = "other";
  o.evaluator = &other;
  o.resume = true;
  o.progress = nullptr;
  EXPECT_THROW((void)run_sweep(base, g, o), ConfigError);
}

SurvivalOptions small_survival() {
  SurvivalOptions o;
  o.points = 4;
  o.seeds = 2;
  o.duration = 600.0;
  o.sea_state_duration_s = 3600.0;
  o.extreme.method = "peaks_weibull";
  return o;
}

// The 41009 record (Q1 2021) and the Table 1 design in the paper's RK4.
const std::string k41009 = WAVEBUOY_TEST_DATA_DIR "/ndbc/41009h2021.txt";

TEST(Survival, ContourStudyDesignValuesAndTheirSeaStates) {
  const Config design = irregular(600.0);
  const SiteSeaStates rec = read_site_sea_states(k41009, design, PeriodSource::apd);
  const fs::path d = scratch("contour");
  SurvivalOptions o = small_survival();
  o.runs_out = (d / "runs.csv").string();
  o.threads = 1;
  const SurvivalResult r = run_survival(design, rec, {}, o);
  ASSERT_GE(r.points.size(), 2u);
  ASSERT_GT(r.contour_hm0.size(), 100u);
  for (std::size_t k = 0; k < kResponses; ++k) {
    for (const SurvivalPoint& p : r.points) EXPECT_GE(r.design[k], p.value[k]);
    const SurvivalPoint& at = r.points.at(r.design_point[k]);
    EXPECT_EQ(r.design[k], at.value[k]);
    // Its sea state is on the contour: within a small fraction of the contour's span of one of
    // its segments.
    double best = 1e300;
    const double sh = *std::max_element(r.contour_hm0.begin(), r.contour_hm0.end());
    const double st = *std::max_element(r.contour_te.begin(), r.contour_te.end());
    for (std::size_t i = 0; i + 1 < r.contour_hm0.size(); ++i) {
      const double ax = r.contour_te[i] / st, ay = r.contour_hm0[i] / sh;
      const double bx = r.contour_te[i + 1] / st, by = r.contour_hm0[i + 1] / sh;
      const double px = at.te / st, py = at.hm0 / sh;
      const double l2 = (bx - ax) * (bx - ax) + (by - ay) * (by - ay);
      const double u =
          l2 > 0 ? std::clamp(((px - ax) * (bx - ax) + (py - ay) * (by - ay)) / l2, 0.0, 1.0) : 0.0;
      best = std::min(best, std::hypot(px - ax - u * (bx - ax), py - ay - u * (by - ay)));
    }
    EXPECT_LT(best, 1e-9) << response_name(all_responses[k]);
  }
  // The design tension is above the pretension, the design torque positive.
  EXPECT_GT(r.design[0], design.pto.spool_tension);
  EXPECT_GT(r.design[2], 0.0);

  // Two threads: the same runs file; interrupted and resumed: the same again.
  SurvivalOptions two = o;
  two.threads = 2;
  two.runs_out = (d / "runs2.csv").string();
  const SurvivalResult r2 = run_survival(design, rec, {}, two);
  EXPECT_EQ(read_file(o.runs_out), read_file(two.runs_out));
  EXPECT_EQ(survival_json(r).dump(), survival_json(r2).dump());
  SurvivalOptions cut = o;
  cut.runs_out = (d / "runs3.csv").string();
  cut.threads = 2;
  cut.progress = [](std::size_t done, std::size_t, std::size_t) { return done < 3; };
  EXPECT_THROW((void)run_survival(design, rec, {}, cut), Interrupted);
  EXPECT_FALSE(fs::exists(cut.runs_out));
  cut.progress = nullptr;
  cut.resume = true;
  const SurvivalResult r3 = run_survival(design, rec, {}, cut);
  EXPECT_LT(r3.computed, r3.runs);
  EXPECT_EQ(read_file(o.runs_out), read_file(cut.runs_out));
}

TEST(Survival, FullSeaStateOverTheScatterTable) {
  const Config design = irregular(300.0);
  const ScatterTable site = read_site(k41009, design, PeriodSource::apd);
  SurvivalOptions o = small_survival();
  o.method = SurvivalMethod::full_sea_state;
  o.seeds = 1;
  o.duration = 300.0;
  const SurvivalResult r = run_survival(design, {}, site, o);
  double occupied = 0.0;
  for (double c : site.count) occupied += c > 0.0 ? 1.0 : 0.0;
  ASSERT_EQ(static_cast<double>(r.points.size()), occupied);
  for (std::size_t k = 0; k < kResponses; ++k) {
    // The 50-year level lies above every sea state's most probable 1-hour maximum.
    for (const SurvivalPoint& p : r.points) EXPECT_GT(r.design[k], p.value[k] * 0.999);
  }
}

TEST(Survival, SiteLoads) {
  const Config design = irregular(200.0);
  const ScatterTable site = read_site(k41009, design, PeriodSource::apd);
  SiteLoadsOptions o;
  o.m = 4.0;
  o.duration = 200.0;
  o.sn_tension.s = 1000.0;
  o.sn_tension.n = 1e7;
  o.sn_torque.k = 1e20;
  const SiteLoadsResult r = run_site_loads(design, site, o);
  ASSERT_FALSE(r.del_tension.empty());
  double sum = 0.0, wsum = 0.0;
  for (std::size_t p = 0; p < r.hm0.size(); ++p) {
    sum += r.weight[p] * std::pow(r.del_tension[p], 4.0);
    wsum += r.weight[p];
    EXPECT_GT(r.del_tension[p], 0.0);
    EXPECT_GT(r.del_torque[p], 0.0);
  }
  EXPECT_NEAR(r.lifetime_del_tension, std::pow(sum / wsum, 0.25), 1e-9 * r.lifetime_del_tension);
  const double cycles = 20.0 * 8766.0 * 3600.0;
  EXPECT_NEAR(r.damage_tension, cycles * std::pow(r.lifetime_del_tension, 4.0) / (1e7 * 1e12),
              1e-9 * r.damage_tension);
  EXPECT_NEAR(r.damage_torque, cycles * std::pow(r.lifetime_del_torque, 4.0) / 1e20,
              1e-9 * r.damage_torque);
  // The DEL of the shaft torque is the chain's over G (the torque is (T - T0) / G, a DEL of
  // ranges is linear in the load), up to the load classes' rounding.
  const double g = design.pto.chain_ratio * design.pto.gear_ratio / design.pto.sprocket_radius;
  EXPECT_NEAR(r.lifetime_del_torque * g / r.lifetime_del_tension, 1.0, 0.02);
}

TEST(Survival, BadOptions) {
  SurvivalOptions o = small_survival();
  o.points = 0;
  EXPECT_THROW(check_survival_options(o), ConfigError);
  o = small_survival();
  o.extreme.method = "weibull";
  EXPECT_THROW(check_survival_options(o), ConfigError);
  o = small_survival();
  o.extreme.quantile = 1.0;
  EXPECT_THROW(check_survival_options(o), ConfigError);
  o = small_survival();
  o.return_period_years = 0.0;
  EXPECT_THROW(check_survival_options(o), ConfigError);
  EXPECT_THROW((void)parse_survival_method("iform"), ConfigError);
  SiteLoadsOptions l;
  l.m = 0.0;
  EXPECT_THROW(check_site_loads_options(l), ConfigError);
  l = {};
  l.sn_tension.s = 100.0;  // no N
  EXPECT_THROW(check_site_loads_options(l), ConfigError);
  // A linear PTO has no chain loads.
  const Config lin = irregular(60.0, {"pto.type=linear", "pto.damping=500"});
  EXPECT_THROW(
      (void)run_survival_on_contour(lin, {1.0, 2.0, 1.0}, {5.0, 6.0, 7.0}, small_survival()),
      ConfigError);
}

}  // namespace
}  // namespace wavebuoy
