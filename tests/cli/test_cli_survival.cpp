// `wavebuoy survival` and `wavebuoy site-loads` as a user runs them: the JSON, the files, the same
// bytes for 1 and 2 threads and for 2 MPI ranks, resume, and bad input (clear errors, exit codes,
// no output written).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>

#include "cli_harness.hpp"

namespace {

namespace fs = std::filesystem;
using namespace wavebuoy_test;  // NOLINT(google-build-using-namespace): the test harness

const std::string site = std::string(WAVEBUOY_SOURCE_DIR) + "/tests/data/ndbc/41009h2021.txt";
const std::string small = "survival --ndbc '" + site +
                          "' --points 4 --seeds 2 --duration 300 --extreme-method "
                          "peaks_weibull ";

TEST(CliSurvival, DesignValuesAndTheirSeaStatesSameForAnyThreadCount) {
  const fs::path d = scratch("survival");
  const CliRun one = wavebuoy_cli(small + "-j 1 --out one --json --report one.html", d);
  ASSERT_EQ(one.code, 0) << one.err;
  const auto j = nlohmann::json::parse(one.out);
  EXPECT_EQ(j["method"], "contour");
  ASSERT_TRUE(j["contour"]["hm0_m"].is_array());
  for (const char* r : {"tension_n", "rpm", "torque_nm", "excursion_m", "speed_m_s"}) {
    const double design = j["design"][r]["value"].get<double>();
    for (const auto& p : j["points"]) {
      EXPECT_GE(design, p["responses"][r]["value"].get<double>()) << r;
    }
  }
  EXPECT_TRUE(fs::exists(d / "one" / "survival.json"));
  EXPECT_TRUE(fs::exists(d / "one" / "runs.csv"));
  EXPECT_TRUE(contains(slurp(d / "one.html"), "survival"));
  const CliRun two = wavebuoy_cli(small + "-j 2 --out two", d);
  ASSERT_EQ(two.code, 0) << two.err;
  EXPECT_EQ(slurp(d / "one" / "runs.csv"), slurp(d / "two" / "runs.csv"));
  EXPECT_EQ(slurp(d / "one" / "survival.json"), slurp(d / "two" / "survival.json"));
  // Resumed when complete: nothing computed, the same result.
  const CliRun again = wavebuoy_cli(small + "-j 2 --out two --resume", d);
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_TRUE(contains(again.out, "(0 computed now)")) << again.out;
  EXPECT_EQ(slurp(d / "one" / "survival.json"), slurp(d / "two" / "survival.json"));
#ifdef WAVEBUOY_TEST_MPIRUN
  const std::string cmd = std::string("cd '") + d.string() + "' && " + WAVEBUOY_TEST_MPIRUN +
                          " --allow-run-as-root --oversubscribe -np 2 '" + WAVEBUOY_CLI + "' " +
                          small + "-j 1 --out mpi > mpi.out 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(d / "mpi.out");
  EXPECT_EQ(slurp(d / "one" / "runs.csv"), slurp(d / "mpi" / "runs.csv"));
  EXPECT_EQ(slurp(d / "one" / "survival.json"), slurp(d / "mpi" / "survival.json"));
#endif
}

TEST(CliSurvival, FullSeaStateAndSiteLoads) {
  const fs::path d = scratch("survival_full");
  const CliRun full = wavebuoy_cli("survival --ndbc '" + site +
                                       "' --method full-sea-state --seeds 1 --duration 120 "
                                       "--extreme-method peaks_weibull --out full --json",
                                   d);
  ASSERT_EQ(full.code, 0) << full.err;
  const auto j = nlohmann::json::parse(full.out);
  EXPECT_EQ(j["method"], "full-sea-state");
  EXPECT_GT(j["design"]["tension_n"]["value"].get<double>(), 100.0);
  const CliRun loads = wavebuoy_cli("loads --ndbc '" + site +
                                        "' --m 4 --duration 120 --sn-reference 1000,1e7 --out "
                                        "loads --json --report loads.html",
                                    d);
  ASSERT_EQ(loads.code, 0) << loads.err;
  const auto l = nlohmann::json::parse(loads.out);
  EXPECT_GT(l["lifetime_del_tension_n"].get<double>(), 0.0);
  EXPECT_GT(l["miner_damage_tension"].get<double>(), 0.0);
  EXPECT_TRUE(l["miner_damage_torque"].is_null());
  EXPECT_TRUE(contains(slurp(d / "loads.html"), "site-loads"));
}

TEST(CliSurvival, BadInputIsAClearErrorAndWritesNothing) {
  const fs::path d = scratch("survival_bad");
  struct Case {
    std::string args, message;
    int code;
  };
  const Case cases[] = {
      {"survival --points 4 --out o", "--ndbc FILE or --contour", 2},
      {"survival --ndbc '" + site + "' --points 0 --out o", "--points must be >= 1", 2},
      {"survival --ndbc '" + site + "' --extreme-method weibull --out o", "weibull", 2},
      {"survival --ndbc '" + site + "' --quantile 1.5 --out o", "quantile", 2},
      {"survival --ndbc '" + site + "' --return-period -1 --out o", "--return-period", 2},
      {"survival --ndbc missing.txt --out o", "missing.txt", 2},
      {"survival --contour missing.csv --out o", "missing.csv", 2},
      {"survival --ndbc '" + site + "' --set pto.type=linear --set pto.damping=100 --out o",
       "pto.type", 2},
      {"survival --ndbc '" + site + "' --plot p.gif --out o", ".gif", 2},
      {"loads --ndbc '" + site + "' --m 0 --out o", "--m must be > 0", 2},
      {"loads --ndbc '" + site + "' --m 4 --sn-reference 100 --out o", "S,N", 2},
      {"loads --ndbc '" + site + "' --out o", "--m", 2},
      {"loads --ndbc '" + site + "' --m 4 --series x.csv --column t --out o", "not both", 2},
  };
  for (const Case& c : cases) {
    const CliRun r = wavebuoy_cli(c.args, d);
    EXPECT_EQ(r.code, c.code) << c.args << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, c.message)) << c.args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(d / "o")) << c.args;
  }
  // A contour CSV without the columns.
  {
    std::ofstream f(d / "bad.csv");
    f << "a,b\n1,2\n";
  }
  const CliRun r = wavebuoy_cli("survival --contour bad.csv --out o", d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "bad.csv")) << r.err;
  EXPECT_FALSE(fs::exists(d / "o"));
}

// Design for survival: the 50-year chain tension and the lifetime DEL as constraints of the site
// optimum (tiny budget: 3 evaluations).
TEST(CliSurvival, OptimizeWithTheDesignLoadsAsConstraints) {
  const fs::path d = scratch("survival_optimize");
  const CliRun r = wavebuoy_cli(
      "optimize --objective aep --ndbc '" + site +
          "' --param control.threshold_rpm=0:200 --scheme rk4 --max-evals 3 --aep-duration 30 "
          "--survival-points 4 --survival-seeds 1 --survival-duration 300 --fatigue-duration 60 "
          "--constraint 'tension_50yr_n<=1e9' --constraint 'del_tension_n<=1e9' --json",
      d);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["constraints"].size(), 2u);
  for (const auto& c : j["constraints"]) {
    EXPECT_TRUE(c["satisfied"].get<bool>());
    EXPECT_GT(c["value"].get<double>(), 0.0);
  }
  const CliRun bad =
      wavebuoy_cli("optimize --objective aep --ndbc '" + site +
                       "' --param control.threshold_rpm=0:200 --constraint 'tension_50yr_n<=1000' "
                       "--survival-points 0",
                   d);
  EXPECT_EQ(bad.code, 2) << bad.err;
  EXPECT_TRUE(contains(bad.err, "--points")) << bad.err;
}

// Design for survival: the design loads as objectives of optimize (a bare load minimised, max:
// honoured), with an annual-energy constraint; bad names refused with the valid outputs listed.
TEST(CliSurvival, OptimizeWithADesignLoadAsTheObjective) {
  const fs::path d = scratch("survival_objective");
  const std::string base = "optimize --ndbc '" + site +
                           "' --param control.threshold_rpm=0:200 --scheme rk4 --max-evals 3 "
                           "--aep-duration 30 --survival-points 4 --survival-seeds 1 "
                           "--survival-duration 600 --fatigue-duration 60 --json ";
  struct Sense {
    std::string objective;
    bool maximize;
  };
  for (const Sense& c : {Sense{"tension_50yr_n", false}, Sense{"max:tension_50yr_n", true},
                         Sense{"del_torque_nm", false}, Sense{"annual_energy_kwh", true}}) {
    const CliRun r = wavebuoy_cli(
        base + "--objective " + c.objective + " --constraint 'annual_energy_kwh>=1'", d);
    ASSERT_EQ(r.code, 0) << c.objective << "\n" << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["objective"]["maximize"].get<bool>(), c.maximize) << c.objective;
    EXPECT_GT(j["objective"]["value"].get<double>(), 0.0) << c.objective;
    EXPECT_EQ(j["site"]["seeds"].get<int>(), 1);
    ASSERT_EQ(j["constraints"].size(), 1u);
    EXPECT_EQ(j["constraints"][0]["output"], "annual_energy_kwh");
    EXPECT_TRUE(j["feasible"].get<bool>()) << c.objective;
  }
  const CliRun bad =
      wavebuoy_cli(base + "--objective tension_50yr_n --constraint 'tension_51yr<=1'", d);
  EXPECT_EQ(bad.code, 2) << bad.err;
  EXPECT_TRUE(contains(bad.err, "unknown output 'tension_51yr'")) << bad.err;
  EXPECT_TRUE(contains(bad.err, "tension_50yr_n, torque_50yr_nm, del_tension_n, del_torque_nm"))
      << bad.err;
  const CliRun no_site =
      wavebuoy_cli("optimize --param control.threshold_rpm=0:200 --objective tension_50yr_n", d);
  EXPECT_EQ(no_site.code, 2) << no_site.err;
  EXPECT_TRUE(contains(no_site.err, "need --ndbc FILE")) << no_site.err;
}

// The design-for-survival trade-off: a Pareto front of the annual energy against the 50-year
// chain tension (tiny NSGA-II), the same front for 1 and 2 threads; bad names refused.
TEST(CliSurvival, ParetoOfTheAnnualEnergyAgainstThe50YearTension) {
  const fs::path d = scratch("survival_pareto");
  const std::string cmd = "pareto --ndbc '" + site +
                          "' --objective annual_energy_kwh --objective tension_50yr_n "
                          "--param control.threshold_rpm=0:200 --scheme rk4 --population 8 "
                          "--generations 2 --aep-duration 30 --survival-points 4 "
                          "--survival-seeds 1 --survival-duration 600 --json ";
  const CliRun one = wavebuoy_cli(cmd + "-j 1 --out f1.csv", d);
  const CliRun two = wavebuoy_cli(cmd + "-j 2 --out f2.csv", d);
  ASSERT_EQ(one.code, 0) << one.err;
  ASSERT_EQ(two.code, 0) << two.err;
  EXPECT_EQ(slurp(d / "f1.csv"), slurp(d / "f2.csv"));
  auto a = nlohmann::json::parse(one.out);
  auto b = nlohmann::json::parse(two.out);
  EXPECT_EQ(a["front"], b["front"]);
  EXPECT_TRUE(a["objectives"][0]["maximize"].get<bool>());
  EXPECT_EQ(a["objectives"][0]["output"], "annual_energy_kwh");
  EXPECT_FALSE(a["objectives"][1]["maximize"].get<bool>());
  EXPECT_EQ(a["objectives"][1]["output"], "tension_50yr_n");
  const auto& front = a["front"];
  ASSERT_GE(front.size(), 2u);
  // Non-dominated and sorted by the annual energy: the tension rises with it.
  for (std::size_t i = 1; i < front.size(); ++i) {
    EXPECT_GT(front[i]["annual_energy_kwh"].get<double>(),
              front[i - 1]["annual_energy_kwh"].get<double>());
    EXPECT_GT(front[i]["tension_50yr_n"].get<double>(),
              front[i - 1]["tension_50yr_n"].get<double>());
  }
  const CliRun bad =
      wavebuoy_cli("pareto --ndbc '" + site +
                       "' --objective annual_energy_kwh --objective min:tension_50yr --param "
                       "control.threshold_rpm=0:200 --out o.csv",
                   d);
  EXPECT_EQ(bad.code, 2) << bad.err;
  EXPECT_TRUE(contains(bad.err, "unknown output 'tension_50yr'")) << bad.err;
  EXPECT_TRUE(contains(bad.err, "annual_energy_kwh")) << bad.err;
  EXPECT_FALSE(fs::exists(d / "o.csv"));
}

// `extremes` from runs: the five responses over seeds; the series mode unchanged; bad input.
TEST(CliSurvival, ExtremesFromRuns) {
  const fs::path d = scratch("extremes_runs");
  const std::string sea = "--set wave.type=jonswap --set wave.hs=1 --set wave.tp=6 ";
  const CliRun r = wavebuoy_cli("extremes " + sea + "--seeds 2 --duration 600 --json", d);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["method"], "peaks_weibull_tail_fit");
  for (const char* k : {"tension_n", "rpm", "torque_nm", "excursion_m", "speed_m_s"}) {
    ASSERT_EQ(j["responses"][k]["seeds"].size(), 2u) << k;
    EXPECT_GT(j["responses"][k]["value"].get<double>(), 0.0) << k;
  }
  const CliRun regular = wavebuoy_cli("extremes --seeds 2 --duration 600", d);
  EXPECT_EQ(regular.code, 2);
  EXPECT_TRUE(contains(regular.err, "irregular sea")) << regular.err;
  const CliRun both = wavebuoy_cli("extremes " + sea + "--seeds 2 --series x.csv", d);
  EXPECT_EQ(both.code, 2);
  EXPECT_TRUE(contains(both.err, "not both")) << both.err;
}

}  // namespace
