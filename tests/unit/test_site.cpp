// Design for a site (site.hpp): the regular-wave optimum, then the annual-energy optimum started
// from it.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/run/simulate.hpp"
#include "wavebuoy/sea/ndbc.hpp"
#include "wavebuoy/study/matrix.hpp"
#include "wavebuoy/study/optimize.hpp"
#include "wavebuoy/study/site.hpp"

namespace {

using namespace wavebuoy;

const std::string site_file = std::string(WAVEBUOY_TEST_DATA_DIR) + "/ndbc/41009h2021.txt";

Config design() {
  Config c = ConfigBuilder{}.build();
  c.sim.scheme = Scheme::rk4;
  c.sim.duration = 20.0;
  c.wave.components = 40;
  return c;
}

// Three occupied sea states (4, 1 and 1 records).
ScatterTable small_site() {
  StdmetData data;
  auto add = [&](double hs, double apd, int n) {
    for (int i = 0; i < n; ++i) data.records.push_back({{}, hs, 8.0, apd});
  };
  add(0.8, 4.6, 4);
  add(1.3, 5.8, 1);
  add(1.8, 6.5, 1);
  return scatter_table(data, {}, {}, site_scatter_options(design(), PeriodSource::apd));
}

std::vector<DesignParameter> parameters() {
  return {parse_parameter("pto.inertia=0.05:0.5"), parse_parameter("pto.gear_ratio=1:3")};
}

SiteOptimizeOptions small_budget(unsigned threads) {
  SiteOptimizeOptions o;
  o.run.max_evaluations = 5;
  o.run.threads = threads;
  o.regular_evaluations = 8;
  o.aep.seeds = 1;
  o.aep.duration = 20.0;
  o.aep.threads = threads;
  return o;
}

TEST(Site, ResultIsTheAnnualEnergyOfTheBestDesignStartedFromTheRegularOptimum) {
  const ScatterTable site = small_site();
  const SiteOptimizeOptions o = small_budget(0);
  const SiteOptimizeResult r = optimize_site(design(), site, parameters(), {}, o);
  EXPECT_EQ(r.problem.objective().output, "annual_energy_kwh");
  EXPECT_TRUE(r.problem.objective().maximize);
  EXPECT_EQ(r.regular_problem.objective().output, "mean_electrical_power_w");
  EXPECT_LE(r.regular.evaluations, 8U);
  EXPECT_LE(r.result.evaluations, 5U);
  // The site search evaluated the regular-wave optimum first ("start"), and reports its AEP.
  ASSERT_FALSE(r.result.history.empty());
  EXPECT_EQ(r.result.history.front().x, r.regular.best.x);
  EXPECT_EQ(r.result.stages.front().name, "start");
  const AepResult at_regular =
      annual_energy(r.regular_problem.configure(r.regular.best.x), site, o.aep);
  EXPECT_EQ(r.regular_aep_kwh, at_regular.aep_kwh);
  // The best design's objective is annual_energy() of that design, to the bit.
  const AepResult at_best = annual_energy(r.problem.configure(r.result.best.x), site, o.aep);
  EXPECT_EQ(r.result.best.objective, at_best.aep_kwh);
  EXPECT_EQ(r.result.best.figures.value("aep_mean_power_w"), at_best.mean_power_w);
  EXPECT_GT(r.result.best.objective, 0.0);
  EXPECT_GE(r.result.best.objective, r.regular_aep_kwh);
  EXPECT_EQ(r.gain_pct, 100.0 * (r.result.best.objective / r.regular_aep_kwh - 1.0));

  const nlohmann::json j = site_optimize_json(r, "site.txt", PeriodSource::dpd);
  EXPECT_EQ(j["site"]["ndbc"], "site.txt");
  EXPECT_EQ(j["site"]["period_source"], "dpd");
  EXPECT_EQ(j["site"]["seeds"], 1);
  EXPECT_EQ(j["site"]["duration_s"], 20.0);
  EXPECT_EQ(j["objective"]["value"].get<double>(), r.result.best.objective);
  EXPECT_EQ(j["regular_wave_optimum"]["annual_energy_kwh"].get<double>(), r.regular_aep_kwh);
  EXPECT_EQ(j["regular_wave_optimum"]["best"]["pto.inertia"].get<double>(), r.regular.best.x[0]);
  EXPECT_EQ(j["regular_wave_optimum"]["mean_electrical_power_w"].get<double>(),
            r.regular.best.objective);
  EXPECT_EQ(j["gain_over_regular_wave_optimum_pct"].get<double>(), r.gain_pct);
  const std::string text = site_optimize_to_text(r);
  EXPECT_NE(text.find("wavebuoy optimize | method nlopt"), std::string::npos) << text;
  EXPECT_NE(text.find("% over the regular-wave optimum\n"), std::string::npos) << text;
  // The search states its own convergence (the gain of the last 20 % of its budget).
  const SiteOptimizeResult::Convergence want = search_convergence(r.result.history);
  EXPECT_EQ(r.convergence.evaluations, r.result.history.size());
  EXPECT_EQ(r.convergence.best_at_kwh, want.best_at_kwh);
  EXPECT_EQ(j["convergence"]["evaluations"].get<std::size_t>(), r.result.history.size());
  EXPECT_EQ(j["convergence"]["last_20pct_gain_kwh"].get<double>(), r.convergence.last_gain_kwh);
  EXPECT_NE(text.find("the last 20 % added"), std::string::npos) << text;
}

TEST(Site, ConvergenceIsTheGainOfTheLastFifthOfTheEvaluations) {
  std::vector<Evaluation> h(10);
  const double objective[10] = {5, 7, 6, 9, 8, 9, 9.5, 9, 10, 12};
  for (std::size_t i = 0; i < h.size(); ++i) h[i].objective = objective[i];
  h[9].feasible = false;  // an infeasible design never counts as the best
  const SiteOptimizeResult::Convergence c = search_convergence(h);
  EXPECT_EQ(c.evaluations, 10U);
  EXPECT_EQ(c.at, 8U);
  EXPECT_EQ(c.best_at_kwh, 9.5);
  EXPECT_EQ(c.last_gain_kwh, 0.5);
  EXPECT_DOUBLE_EQ(c.last_gain_pct, 100.0 * 0.5 / 9.5);
  h.resize(7);  // ceil(0.8 * 7) = 6: the last 20 % is the seventh evaluation
  const SiteOptimizeResult::Convergence d = search_convergence(h);
  EXPECT_EQ(d.at, 6U);
  EXPECT_EQ(d.best_at_kwh, 9.0);
  EXPECT_EQ(d.last_gain_kwh, 0.5);
}

TEST(Site, SameResultOnOneAndTwoThreads) {
  const ScatterTable site = small_site();
  const SiteOptimizeResult a = optimize_site(design(), site, parameters(), {}, small_budget(1));
  const SiteOptimizeResult b = optimize_site(design(), site, parameters(), {}, small_budget(2));
  nlohmann::json ja = site_optimize_json(a, "", PeriodSource::apd);
  nlohmann::json jb = site_optimize_json(b, "", PeriodSource::apd);
  ja.erase("wall_s");
  jb.erase("wall_s");
  EXPECT_EQ(ja.dump(), jb.dump());
  EXPECT_EQ(history_to_csv(a.result, a.problem), history_to_csv(b.result, b.problem));
}

TEST(Site, ConstraintsMayNameTheSiteOutputs) {
  const Constraint c = parse_constraint("annual_energy_kwh>=100", site_outputs());
  EXPECT_EQ(c.output, "annual_energy_kwh");
  EXPECT_FALSE(c.at_most);
  EXPECT_THROW((void)parse_constraint("annual_energy_kwh>=100"), ConfigError);
}

TEST(Site, ReadSiteIsTheScatterTableOfTheRecord) {
  const Config d = design();
  for (PeriodSource p : {PeriodSource::apd, PeriodSource::dpd}) {
    const ScatterTable a = read_site(site_file, d, p);
    const ScatterTable b =
        scatter_table(read_stdmet(site_file), {}, {}, site_scatter_options(d, p));
    EXPECT_EQ(a.hs, b.hs);
    EXPECT_EQ(a.te, b.te);
    EXPECT_EQ(a.count, b.count);
    EXPECT_EQ(a.records, b.records);
    EXPECT_GT(a.records, 0.0);
  }
  EXPECT_THROW((void)read_site("no_such_site.txt", d, PeriodSource::apd), ConfigError);
}

TEST(Site, PeriodSourceNamesAndErrorsWithoutCommandLineFlags) {
  EXPECT_EQ(parse_period_source("apd"), PeriodSource::apd);
  EXPECT_EQ(parse_period_source("dpd"), PeriodSource::dpd);
  EXPECT_STREQ(period_source_name(PeriodSource::dpd), "dpd");
  try {
    (void)parse_period_source("tp");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
  }
  // Seeds are checked by annual_energy (at the first site evaluation), not named as a flag.
  SiteOptimizeOptions o = small_budget(0);
  o.regular_evaluations = 2;
  o.aep.seeds = 0;
  try {
    (void)optimize_site(design(), small_site(), parameters(), {}, o);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
  }
}

// Issue #23 §2: constraints on summary outputs work with the annual-energy objective, as
// documented: the site's value of a peak is the largest over its runs, any other output the
// occurrence-weighted mean (it was "this evaluation has no output 'peak_tension_n'").
TEST(Site, ConstraintsOnSummaryOutputsWorkWithTheAnnualEnergy) {
  const ScatterTable site = small_site();
  AepOptions ao;
  ao.duration = 20.0;
  ao.threads = 1;
  const Figures f = site_evaluator(site, ao)(design());
  double peak = 0.0;
  for (std::size_t a = 0; a < site.hs.size(); ++a) {
    for (std::size_t b = 0; b < site.te.size(); ++b) {
      if (site.count[a * site.te.size() + b] <= 0.0) continue;
      const Config c = sea_state_config(design(), site.hs[a], site.te[b], 0.0, 20.0);
      peak = std::max(peak, simulate(c).summary.peak_tension_n);
    }
  }
  EXPECT_DOUBLE_EQ(f.value("peak_tension_n"), peak);
  EXPECT_GT(f.value("mean_rpm"), 0.0);
  const SiteOptimizeOptions o = small_budget(1);
  const std::vector<Constraint> cs = {parse_constraint("peak_tension<=1e9", site_outputs())};
  const SiteOptimizeResult r = optimize_site(design(), site, parameters(), cs, o);
  EXPECT_TRUE(r.result.feasible);
  const nlohmann::json j = site_optimize_json(r, "x", PeriodSource::apd);
  EXPECT_TRUE(j["constraints"][0]["satisfied"].get<bool>());
  // A bound no design meets: reported infeasible, not an error.
  const std::vector<Constraint> tight = {parse_constraint("peak_tension<=1", site_outputs())};
  EXPECT_FALSE(optimize_site(design(), site, parameters(), tight, o).result.feasible);
}

// Design for survival: the sense of a site objective, and a site study readying only the studies
// its outputs name.
TEST(Site, SiteObjectivesSenseAndTheStudiesTheyName) {
  EXPECT_FALSE(parse_site_objective("tension_50yr_n").maximize);
  EXPECT_FALSE(parse_site_objective(" del_torque_nm ").maximize);
  EXPECT_TRUE(parse_site_objective("max:tension_50yr_n").maximize);
  EXPECT_TRUE(parse_site_objective("annual_energy_kwh").maximize);
  EXPECT_FALSE(parse_site_objective("min:annual_energy_kwh").maximize);
  EXPECT_TRUE(parse_site_objective("mean_power").maximize);
  EXPECT_TRUE(names_site_output("min:torque_50yr_nm"));
  EXPECT_FALSE(names_site_output("peak_tension"));
  try {
    parse_site_objective("tension_5yr_n");
    FAIL() << "an unknown output was accepted";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("tension_50yr_n, torque_50yr_nm, del_tension_n, del_torque_nm"),
              std::string::npos)
        << what;
  }
  SiteStudyOptions so;
  so.ndbc = site_file;
  so.aep_duration = 30.0;
  const SiteStudy energy = prepare_site_study(so, Config{}, {"annual_energy_kwh"}, "test");
  EXPECT_FALSE(energy.loads.survival);
  EXPECT_FALSE(energy.loads.fatigue);
  EXPECT_TRUE(energy.loads.contour_hm0.empty());
  const SiteStudy tension = prepare_site_study(so, Config{}, {"tension_50yr_n"}, "test");
  EXPECT_TRUE(tension.loads.survival);
  EXPECT_FALSE(tension.loads.fatigue);
  EXPECT_GT(tension.loads.contour_hm0.size(), 100u);
  EXPECT_EQ(tension.loads.contour_hm0.size(), tension.loads.contour_te.size());
  SiteStudyOptions none;
  EXPECT_THROW(prepare_site_study(none, Config{}, {"tension_50yr_n"}, "test"), ConfigError);
  so.survival_points = 0;
  EXPECT_THROW(prepare_site_study(so, Config{}, {"tension_50yr_n"}, "test"), ConfigError);
}

}  // namespace
