// Issue #23 ("Hardening, round 2"), the command line: the optimizer's crashes and hangs, bounded
// time, locks across commands, outputs checked before a study, and a closed stdout pipe.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <string>
#include <thread>

#include "cli_harness.hpp"

namespace {

using namespace wavebuoy_test;

// A shell command line in `dir`, its status as the shell reports it (128 + N for signal N).
int shell(const std::string& line, const fs::path& dir) {
  {
    std::ofstream script(dir / "cmd.sh");
    script << "cd '" << dir.string() << "' || exit 99\n" << line << "\n";
  }
  const int status = std::system(("bash '" + (dir / "cmd.sh").string() + "'").c_str());
  fs::remove(dir / "cmd.sh");
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string cli() {
  return std::string("\"") + WAVEBUOY_CLI + "\"";
}

TEST(CliRound2, GlobalShareZeroRunsAndANonFractionIsRefusedAtOnce) {
  const fs::path d = scratch("r2_share");
  CliRun r = wavebuoy_cli(
      "optimize --param pto.inertia=0.05:0.5 --max-evals 6 --global-share 0 --scheme rk4 "
      "--duration 5",
      d);
  EXPECT_EQ(r.code, 0) << r.err;
  for (const char* share : {"nan", "inf", "-1"}) {
    // (timeout: it used to hang, its memory growing)
    const int code =
        shell("timeout 60 " + cli() + " optimize --param pto.inertia=0.05:0.5 " +
                  "--max-evals 6 --global-share " + share + " --scheme rk4 --duration 5 2> err.txt",
              d);
    EXPECT_EQ(code, 2) << share << slurp(d / "err.txt");
  }
}

TEST(CliRound2, InvalidDesignsAreInfeasibleAndNamedOnEveryRoute) {
  const fs::path d = scratch("r2_invalid");
  CliRun r = wavebuoy_cli(
      "optimize --param buoy.mass=100:1000 --max-evals 8 --scheme rk4 --duration 5 --json", d);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "\"invalid_designs\"")) << r.out;
  EXPECT_TRUE(contains(r.out, "case buoy.mass=")) << r.out;
  r = wavebuoy_cli(
      "optimize --method grid --param buoy.mass=100:1000:300 --scheme rk4 --duration 5", d);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "2 of the 4 designs evaluated are invalid")) << r.out;
  EXPECT_TRUE(contains(r.out, "case buoy.mass=700: ")) << r.out;
  EXPECT_FALSE(contains(r.out, "default:")) << r.out;
  r = wavebuoy_cli(
      "pareto --param buoy.mass=100:1000 --population 8 --generations 1 --scheme rk4 "
      "--duration 5",
      d);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "invalid designs")) << r.out;
  EXPECT_TRUE(contains(r.out, "case buoy.mass=")) << r.out;
}

TEST(CliRound2, FixedAndAdaptiveStepCountsAreBounded) {
  const fs::path d = scratch("r2_steps");
  for (const char* args : {"--scheme rk4 --dt 1e-300", "--set sim.max_step=1e-12"}) {
    const int code = shell("timeout 60 " + cli() + " simulate " + args + " 2> err.txt", d);
    EXPECT_EQ(code, 2) << args << slurp(d / "err.txt");
    EXPECT_TRUE(contains(slurp(d / "err.txt"), "step budget")) << slurp(d / "err.txt");
  }
  const int code = shell("timeout 60 " + cli() + " matrix --seeds 1000000000 --out m.csv", d);
  EXPECT_EQ(code, 2);
  EXPECT_FALSE(fs::exists(d / "m.csv"));
}

TEST(CliRound2, MatrixRefusesASeaItWouldReplaceAndBinsTwice) {
  const fs::path d = scratch("r2_matrix");
  CliRun r = wavebuoy_cli(
      "matrix --set wave.type=regular --hs 1 --te 6 --seeds 1 --duration 10 --out m.csv", d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "--set wave.type=regular")) << r.err;
  r = wavebuoy_cli("matrix --hs 1,1 --te 6 --seeds 1 --duration 10 --out m.csv", d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "given twice")) << r.err;
  EXPECT_FALSE(fs::exists(d / "m.csv"));
}

// A sweep and a matrix on the same --out: the second stops at once (exit 4) and writes nothing
// of its own; the running sweep's files are untouched.
TEST(CliRound2, TheLockHoldsAcrossCommands) {
  const fs::path d = scratch("r2_lock");
  const int started = shell(cli() +
                                " sweep --vary pto.inertia=0.05:0.5:0.0001 --duration 600 -j 1 "
                                "--out s.csv > sweep.txt 2>&1 & echo $! > pid.txt",
                            d);
  ASSERT_EQ(started, 0);
  for (int i = 0; i < 600 && !fs::exists(d / "s.csv.partial"); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_TRUE(fs::exists(d / "s.csv.lock")) << slurp(d / "sweep.txt");
  const CliRun m = wavebuoy_cli("matrix --hs 1 --te 6 --seeds 1 --duration 10 --out s.csv", d);
  EXPECT_EQ(m.code, 4) << m.err;
  EXPECT_TRUE(contains(m.err, "being written by another wavebuoy process")) << m.err;
  EXPECT_FALSE(fs::exists(d / "s.csv"));  // the matrix wrote nothing over the sweep's output
  EXPECT_FALSE(fs::exists(d / "s.json"));
  EXPECT_TRUE(fs::exists(d / "s.csv.partial"));
  // Stop the sweep (a background job ignores SIGINT: SIGTERM; its journal is kept).
  EXPECT_EQ(shell("kill -TERM $(cat pid.txt); while kill -0 $(cat pid.txt) 2>/dev/null; do "
                  "sleep 0.1; done",
                  d),
            0);
  EXPECT_TRUE(fs::exists(d / "s.csv.partial"));
}

TEST(CliRound2, StudyChecksTheFilesInItsFolderBeforeRunning) {
  const fs::path d = scratch("r2_study");
  fs::create_directories(d / "out" / "table.md");  // a folder where a file goes
  const CliRun r = wavebuoy_cli("study paper --out-dir out --no-joint --scheme rk4", d);
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_TRUE(contains(r.err, "table.md")) << r.err;
  EXPECT_EQ(file_count(d / "out"), 1u);  // nothing written
}

// A closed stdout pipe is exit 4, not SIGPIPE (141).
TEST(CliRound2, ClosedStdoutPipeIsExitFour) {
  const fs::path d = scratch("r2_pipe");
  const int code = shell("set -o pipefail; " + cli() +
                             " simulate --output-dt 0.001 --timeseries /dev/stdout 2> err.txt "
                             "| head -c 10 > /dev/null",
                         d);
  EXPECT_EQ(code, 4) << slurp(d / "err.txt");
  EXPECT_TRUE(contains(slurp(d / "err.txt"), "Broken pipe")) << slurp(d / "err.txt");
}

TEST(CliRound2, SimdChoiceIsRefusedFirstAndLeavesNothing) {
  const fs::path d = scratch("r2_simd");
  const int code = shell("WAVEBUOY_SIMD=foo " + cli() +
                             " sweep --vary pto.inertia=0.1,0.2 --scheme rk4 --duration 5 "
                             "--out s.csv 2> err.txt",
                         d);
  EXPECT_EQ(code, 2) << slurp(d / "err.txt");
  EXPECT_TRUE(contains(slurp(d / "err.txt"), "WAVEBUOY_SIMD=foo")) << slurp(d / "err.txt");
  EXPECT_EQ(file_count(d), 1u);  // err.txt only: no journal, no lock
  // A valid choice covers the sea kernels too and gives the same bytes.
  for (const char* v : {"baseline", ""}) {
    EXPECT_EQ(shell(std::string("WAVEBUOY_SIMD=") + v + " " + cli() +
                        " simulate --set wave.type=jonswap --set wave.te=6 --duration 20 --json "
                        "| grep -v wall > out_" +
                        (*v ? v : "best") + ".json",
                    d),
              0);
  }
  EXPECT_EQ(slurp(d / "out_baseline.json"), slurp(d / "out_best.json"));
}

TEST(CliRound2, InputErrorsAreExitTwoNamingTheirOption) {
  const fs::path d = scratch("r2_inputs");
  {
    std::ofstream rec(d / "eta.csv");
    rec << "t,eta\n";
    for (int i = 0; i < 50; ++i) rec << 0.1 * i << "," << (i == 7 ? "1e308" : "0.1") << "\n";
    std::ofstream ten(d / "t.csv");
    ten << "t,tension\n0,1000\n0.1,1100,5\n0.2,900\n";
  }
  CliRun r = wavebuoy_cli(
      "simulate --set wave.type=record --set wave.record_file=eta.csv --duration 2", d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "eta.csv:9:")) << r.err;
  r = wavebuoy_cli("bench --tension-input t.csv", d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "t.csv:3:")) << r.err;
  r = wavebuoy_cli("bench --tension-input /dev/zero", d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "input budget")) << r.err;
  r = wavebuoy_cli("validate --splits --max-evals 0", d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "cannot move from the start point")) << r.err;
  for (const char* starts : {"0", "-1", "6"}) {
    r = wavebuoy_cli(std::string("validate --splits --starts ") + starts, d);
    EXPECT_EQ(r.code, 2) << starts << r.err;
  }
  r = wavebuoy_cli("hydro hulme --radius 1e-310", d);
  EXPECT_EQ(r.code, 2) << r.err;
  r = wavebuoy_cli("hydro hulme --radius 1e-300", d);
  EXPECT_EQ(r.code, 2) << r.err;
  r = wavebuoy_cli("simulate --set hydro.excitation=linear", d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_FALSE(contains(r.err, "hulme")) << r.err;  // radiation is none
  const std::string site = std::string(WAVEBUOY_SOURCE_DIR) + "/tests/data/ndbc/41009h2021.txt";
  r = wavebuoy_cli("optimize --objective aep --ndbc " + site +
                       " --param pto.inertia=0.05:0.5 --aep-duration 1e-300",
                   d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "--aep-duration 1e-300")) << r.err;
  EXPECT_FALSE(contains(r.err, "default:")) << r.err;
  r = wavebuoy_cli(
      "optimize --objective aep --ndbc " + site + " --param pto.inertia=0.05:0.5 --aep-seeds 0", d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "--aep-seeds 0")) << r.err;
}

}  // namespace
