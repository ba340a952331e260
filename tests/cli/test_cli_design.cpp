// The design-study commands as a user runs them: optimize, pareto, study paper, study controls,
// and sweeps shared between MPI ranks.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <sstream>
#include <string>

#include "cli_harness.hpp"

namespace {

namespace fs = std::filesystem;
using namespace wavebuoy_test;  // NOLINT(google-build-using-namespace): the test harness

const std::string params =
    "--param pto.inertia=0.05:0.5 --param pto.gear_ratio=0.5:5 "
    "--param control.threshold_rpm=0:200 --scheme rk4 --duration 20";

TEST(CliOptimize, JsonHasTheBestDesignItsSummaryAndTheCost) {
  const fs::path d = scratch("optimize_json");
  const CliRun r = wavebuoy_cli("optimize " + params + " --max-evals 120 --json", d);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"best", "summary", "evaluations", "wall_s", "stages", "objective"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_LE(j["evaluations"].get<int>(), 120);
  EXPECT_GT(j["evaluations"].get<int>(), 10);
  const auto& best = j["best"];
  EXPECT_GE(best["pto.inertia"].get<double>(), 0.05);
  EXPECT_LE(best["pto.gear_ratio"].get<double>(), 5.0);
  // The summary is the simulate --json summary of the best design: same numbers when rerun.
  const CliRun s = wavebuoy_cli(
      "simulate --json --scheme rk4 --duration 20 --set pto.inertia=" + best["pto.inertia"].dump() +
          " --set pto.gear_ratio=" + best["pto.gear_ratio"].dump() +
          " --set control.threshold_rpm=" + best["control.threshold_rpm"].dump(),
      d);
  ASSERT_EQ(s.code, 0) << s.err;
  const auto sj = nlohmann::json::parse(s.out);
  EXPECT_EQ(sj["mean_electrical_power_w"], j["summary"]["mean_electrical_power_w"]);
  EXPECT_EQ(sj["peak_tension_n"], j["summary"]["peak_tension_n"]);
  EXPECT_EQ(j["objective"]["value"], j["summary"]["mean_electrical_power_w"]);
}

TEST(CliOptimize, ConstraintIsHonoured) {
  const fs::path d = scratch("optimize_constraint");
  const CliRun free_run = wavebuoy_cli("optimize " + params + " --max-evals 150 --json", d);
  ASSERT_EQ(free_run.code, 0) << free_run.err;
  const double free_tension =
      nlohmann::json::parse(free_run.out)["summary"]["peak_tension_n"].get<double>();
  // Binding: the unconstrained optimum breaks it. (The bound as the command line gives it.)
  const std::string cap_text = std::to_string(0.8 * free_tension);
  const double cap = std::stod(cap_text);
  const CliRun r =
      wavebuoy_cli("optimize " + params +
                       " --max-evals 150 --json --constraint 'peak_tension<=" + cap_text + "'",
                   d);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["feasible"].get<bool>());
  EXPECT_LE(j["summary"]["peak_tension_n"].get<double>(), cap);
  EXPECT_TRUE(j["constraints"][0]["satisfied"].get<bool>());
}

TEST(CliOptimize, GridFindsTheBestRowOfTheSameSweep) {
  const fs::path d = scratch("optimize_grid");
  const std::string base = "--scheme rk4 --duration 20";
  const CliRun r = wavebuoy_cli(
      "optimize --method grid --param pto.inertia=0.1:0.5:0.1 --param pto.gear_ratio=0.5:2.5:0.5 "
      "--json --history hist.csv " +
          base,
      d);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["evaluations"].get<int>(), 25);
  const CliRun s = wavebuoy_cli(
      "sweep --vary pto.inertia=0.1:0.5:0.1 --vary pto.gear_ratio=0.5:2.5:0.5 -o s.csv " + base, d);
  ASSERT_EQ(s.code, 0) << s.err;
  // The sweep's best mean power (third column) equals the grid optimum's.
  std::istringstream csv(slurp(d / "s.csv"));
  std::string line;
  std::getline(csv, line);
  double best = -1.0;
  while (std::getline(csv, line)) {
    std::istringstream f(line);
    std::string a, b, p;
    std::getline(f, a, ',');
    std::getline(f, b, ',');
    std::getline(f, p, ',');
    best = std::max(best, std::stod(p));
  }
  EXPECT_DOUBLE_EQ(j["summary"]["mean_electrical_power_w"].get<double>(), best);
  const std::string hist = slurp(d / "hist.csv");
  EXPECT_EQ(std::count(hist.begin(), hist.end(), '\n'), 26);  // header + 25 designs
}

TEST(CliOptimize, BadInputIsAClearError) {
  const fs::path d = scratch("optimize_bad");
  CliRun r = wavebuoy_cli("optimize --param pto.inertai=0.1:0.5", d);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "pto.inertia")) << r.err;  // the suggestion
  r = wavebuoy_cli("optimize --method grid --param pto.inertia=0.1:0.5", d);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "needs a step")) << r.err;
  r = wavebuoy_cli("optimize --param pto.inertia=0.1:0.5 --constraint 'peak_tenson<=3'", d);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "unknown output")) << r.err;
  r = wavebuoy_cli("optimize --param pto.inertia=0.5:0.1", d);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "LO < HI")) << r.err;
}

TEST(CliPareto, FrontIsNonDominatedAndThreadCountFree) {
  const fs::path d = scratch("pareto");
  const std::string args =
      "pareto " + params + " --population 16 --generations 6 --json -o front.csv --plot front.png";
  const CliRun one = wavebuoy_cli(args + " --threads 1", d);
  ASSERT_EQ(one.code, 0) << one.err;
  const std::string csv1 = slurp(d / "front.csv");
  const CliRun two = wavebuoy_cli(args + " --threads 2", d);
  ASSERT_EQ(two.code, 0) << two.err;
  EXPECT_EQ(csv1, slurp(d / "front.csv"));
  EXPECT_TRUE(png_of_size(d / "front.png", 1200, 900));
  const auto front = nlohmann::json::parse(two.out)["front"];
  ASSERT_GE(front.size(), 2u);
  for (std::size_t a = 0; a < front.size(); ++a) {
    for (std::size_t b = 0; b < front.size(); ++b) {
      if (a == b) continue;
      const double pa = front[a]["mean_electrical_power_w"],
                   pb = front[b]["mean_electrical_power_w"];
      const double ta = front[a]["peak_tension_n"], tb = front[b]["peak_tension_n"];
      EXPECT_FALSE(pb >= pa && tb <= ta && (pb > pa || tb < ta)) << a << " dominated by " << b;
    }
  }
}

TEST(CliStudy, PaperStudyWritesTablesCurvesAndPlots) {
  const fs::path d = scratch("study");
  const CliRun r =
      wavebuoy_cli("study paper --out-dir out --no-joint --duration 10 --max-evals 60", d);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "paper's optimum")) << r.out;
  for (const char* f : {"sweep_inertia.csv", "sweep_gear_ratio.csv", "sweep_threshold.csv",
                        "table.md", "study.json"}) {
    EXPECT_TRUE(fs::exists(d / "out" / f)) << f;
  }
  for (const char* f : {"power_vs_inertia", "power_vs_gear_ratio", "power_vs_threshold"}) {
    EXPECT_TRUE(png_of_size(d / "out" / (std::string(f) + ".png"), 1200, 900)) << f;
    EXPECT_TRUE(contains(slurp(d / "out" / (std::string(f) + ".svg")), "<svg")) << f;
  }
  const auto j = nlohmann::json::parse(slurp(d / "out" / "study.json"));
  ASSERT_EQ(j["curves"].size(), 3u);
  // The paper's ranges and steps: 46, 46 and 41 cases.
  std::size_t lines = 0;
  for (char c : slurp(d / "out" / "sweep_gear_ratio.csv")) lines += c == '\n';
  EXPECT_EQ(lines, 47u);
  EXPECT_EQ(j["curves"][1]["paper_optimum"].get<double>(), 2.0);
  EXPECT_EQ(j["paper_joint"][2].get<double>(), 190.0);
  // A second run resumes every sweep from its finished files and writes the same study.json
  // (results only: no thread count or wall time in it).
  const std::string first = slurp(d / "out" / "study.json");
  EXPECT_FALSE(contains(first, "wall_s")) << first;
  EXPECT_FALSE(contains(first, "\"threads\"")) << first;
  const CliRun again =
      wavebuoy_cli("study paper --out-dir out --no-joint --duration 10 --max-evals 60", d);
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(slurp(d / "out" / "study.json"), first);
}

TEST(CliStudy, ControlsStudyQuickWritesEveryCaseTheTableAndPlots) {
  const fs::path d = scratch("study_controls");
  const CliRun r = wavebuoy_cli("study controls --quick --out-dir out --threads 2", d);
  ASSERT_EQ(r.code, 0) << r.err;
  // The table: one row per case, with its best setting and powers.
  EXPECT_TRUE(contains(r.out, "| case | sea | runs | best setting | P electrical [kW]")) << r.out;
  for (const char* row : {"| passive |", "| reactive |", "| latch |", "| declutch |",
                          "| passive_irregular |", "| reactive_irregular |", "| mpc |"}) {
    EXPECT_TRUE(contains(r.out, row)) << row << "\n" << r.out;
  }
  EXPECT_TRUE(contains(r.out, "Quick mode")) << r.out;
  for (const char* f : {"passive.csv", "reactive.csv", "latch.csv", "declutch.csv",
                        "passive_irregular.csv", "reactive_irregular.csv", "mpc.csv",
                        "passive.csv.json", "table.md", "study.json", "sphere.out"}) {
    EXPECT_TRUE(fs::exists(d / "out" / f)) << f;
  }
  for (const char* f : {"passive", "reactive", "latch", "declutch", "passive_irregular"}) {
    EXPECT_TRUE(png_of_size(d / "out" / (std::string(f) + ".png"), 1200, 900)) << f;
  }
  // The reactive grid in quick mode: 3 x 3 cases (a header and 9 rows).
  std::size_t lines = 0;
  for (char c : slurp(d / "out" / "reactive.csv")) lines += c == '\n';
  EXPECT_EQ(lines, 10u);
  const auto j = nlohmann::json::parse(slurp(d / "out" / "study.json"));
  ASSERT_EQ(j["cases"].size(), 7u);
  EXPECT_EQ(j["study"], "controls");
  EXPECT_TRUE(j["quick"].get<bool>());
  for (const auto& c : j["cases"]) {
    EXPECT_GT(c["mean_electrical_power_w"].get<double>(), 0.0) << c["name"];
    EXPECT_GT(c["peak_pto_force_n"].get<double>(), 0.0) << c["name"];
  }
  EXPECT_EQ(j["cases"][6]["name"], "mpc");
  // The MPC's bounds hold at its steps; what slips between them is its reported violation (the
  // largest relative excess of a bound).
  const auto& mpc = j["cases"][6];
  const double v = mpc["constraint_violation"].get<double>();
  EXPECT_LT(v, 0.25);
  EXPECT_LE(mpc["peak_excursion_m"].get<double>(), 4.0 * (1 + v) * (1 + 1e-9));
  EXPECT_LE(mpc["peak_speed_m_per_s"].get<double>(), 3.0 * (1 + v) * (1 + 1e-9));
  EXPECT_LE(mpc["peak_pto_force_n"].get<double>(), 2e6 * (1 + v) * (1 + 1e-9));
  // A rerun resumes every sweep from its files and writes the same study.json.
  const std::string first = slurp(d / "out" / "study.json");
  EXPECT_FALSE(contains(first, "wall_s")) << first;
  const CliRun again = wavebuoy_cli("study controls --quick --out-dir out --threads 1", d);
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(slurp(d / "out" / "study.json"), first);
}

TEST(CliStudy, ControlsStudyBadInputIsExitTwoAndWritesNothing) {
  const fs::path d = scratch("study_controls_bad");
  // A key that does not exist, a value out of range, a policy the linear PTO has not.
  for (const char* bad :
       {"--set pto.dampingg=1", "--set buoy.radius=-1", "--set control.policy=mppt"}) {
    const CliRun r = wavebuoy_cli(std::string("study controls --quick --out-dir out ") + bad, d);
    EXPECT_EQ(r.code, 2) << bad << "\n" << r.err;
    EXPECT_FALSE(fs::exists(d / "out")) << bad;
  }
  // A BEM file that is not there: bad input, nothing written in the (new) folder.
  const CliRun m = wavebuoy_cli("study controls --quick --out-dir out2 --bem missing.out", d);
  EXPECT_EQ(m.code, 2) << m.err;
  EXPECT_TRUE(contains(m.err, "missing.out")) << m.err;
  EXPECT_TRUE(!fs::exists(d / "out2") || file_count(d / "out2") == 0u);
  // A folder where a file goes: exit 4 before anything runs.
  fs::create_directories(d / "out3" / "study.json");
  const CliRun f = wavebuoy_cli("study controls --quick --out-dir out3", d);
  EXPECT_EQ(f.code, 4) << f.err;
  EXPECT_TRUE(contains(f.err, "study.json")) << f.err;
  EXPECT_EQ(file_count(d / "out3"), 1u);
}

#ifdef WAVEBUOY_TEST_MPIRUN
TEST(CliMpi, TwoRanksWriteTheSameCsvAsOneProcess) {
  const fs::path d = scratch("mpi");
  const std::string grid =
      "--scheme rk4 --duration 20 --vary pto.inertia=0.05:0.5:0.05 --vary pto.gear_ratio=0.5:5:0.5";
  CliRun r = wavebuoy_cli("sweep " + grid + " -o one.csv", d);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string cmd = std::string("cd '") + d.string() + "' && " + WAVEBUOY_TEST_MPIRUN +
                          " --allow-run-as-root --oversubscribe -np 2 '" + WAVEBUOY_CLI +
                          "' sweep " + grid + " -o two.csv > mpi.out 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(d / "mpi.out");
  EXPECT_EQ(slurp(d / "one.csv"), slurp(d / "two.csv"));
  // The manifests too, but for the CSV's name: no run statistics (ranks, threads) in them.
  nlohmann::json one = nlohmann::json::parse(slurp(d / "one.csv.json"));
  nlohmann::json two = nlohmann::json::parse(slurp(d / "two.csv.json"));
  one.erase("csv");
  two.erase("csv");
  EXPECT_EQ(one, two);
  // One line of report (rank 0 only).
  const std::string report = slurp(d / "mpi.out");
  EXPECT_EQ(std::count(report.begin(), report.end(), '\n'), 1) << report;
}

TEST(CliMpi, TwoRanksShareAPowerMatrix) {
  const fs::path d = scratch("mpi_matrix");
  const std::string args = "matrix --hs 0.5,1.5 --te 4,6 --seeds 2 --duration 30 --json";
  CliRun r = wavebuoy_cli(args + " -o one.csv", d);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string cmd = std::string("cd '") + d.string() + "' && " + WAVEBUOY_TEST_MPIRUN +
                          " --allow-run-as-root --oversubscribe -np 2 '" + WAVEBUOY_CLI + "' " +
                          args + " -o two.csv > mpi.out 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(d / "mpi.out");
  ASSERT_TRUE(fs::exists(d / "two.csv"));
  ASSERT_TRUE(fs::exists(d / "two.runs.csv"));
  EXPECT_EQ(slurp(d / "one.csv"), slurp(d / "two.csv"));
  EXPECT_EQ(slurp(d / "one.runs.csv"), slurp(d / "two.runs.csv"));
}
#endif

}  // namespace

namespace {

using namespace wavebuoy_test;  // NOLINT(google-build-using-namespace): the test harness

const std::string site = std::string(WAVEBUOY_SOURCE_DIR) + "/tests/data/ndbc/41009h2021.txt";

TEST(CliSite, OptimizeForTheSiteReportsTheGainOverTheRegularWaveOptimum) {
  const fs::path d = scratch("site_optimize");
  const CliRun r = wavebuoy_cli("optimize --objective aep --ndbc '" + site +
                                    "' --param control.threshold_rpm=0:200 --scheme rk4 "
                                    "--max-evals 6 --aep-duration 20 --json",
                                d);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_LE(j["evaluations"].get<int>(), 6);
  EXPECT_EQ(j["objective"]["output"], "annual_energy_kwh");
  const double best = j["objective"]["value"].get<double>();
  const double regular = j["regular_wave_optimum"]["annual_energy_kwh"].get<double>();
  EXPECT_GT(best, 0.0);
  EXPECT_NEAR(j["gain_over_regular_wave_optimum_pct"].get<double>(), 100.0 * (best / regular - 1.0),
              1e-9);
  // Started from the regular-wave optimum, the site optimum cannot be worse at the site.
  EXPECT_GE(best, regular);
  EXPECT_EQ(j["stages"][0]["name"], "start");
  const CliRun bad = wavebuoy_cli("optimize --objective aep --param pto.inertia=0.1:0.5", d);
  EXPECT_EQ(bad.code, 2);
  EXPECT_TRUE(contains(bad.err, "--ndbc")) << bad.err;
}

TEST(CliSite, ScheduledThresholdIsComparedWithTheFixedOne) {
  const fs::path d = scratch("site_schedule");
  const CliRun r = wavebuoy_cli("aep --ndbc '" + site +
                                    "' --duration 20 --set control.threshold_rpm=150 "
                                    "--schedule-threshold 0,150 --json",
                                d);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto s = nlohmann::json::parse(r.out)["schedule"];
  // The schedule may keep L = 150 everywhere, so it is never worse than the fixed threshold by
  // more than the seed-to-seed noise; here L = 0 wins in most sea states.
  EXPECT_GT(s["scheduled_aep_kwh"].get<double>(), s["fixed_aep_kwh"].get<double>());
  bool chose_zero = false;
  for (const auto& t : s["threshold_rpm"]) chose_zero = chose_zero || (t.is_number() && t == 0.0);
  EXPECT_TRUE(chose_zero);
}

}  // namespace
