// Grid sweeps: axis parsing, grid order, identical bytes for any thread count, resuming from a
// journal without recomputing or losing rows, and the problem type the optimizers share.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/io/io.hpp"
#include "wavebuoy/study/problem.hpp"
#include "wavebuoy/study/sweep.hpp"
#include "wavebuoy/study/sweep_files.hpp"

namespace wavebuoy {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("wavebuoy_test_sweep_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

Config short_base() {
  Config c = ConfigBuilder{}.build();
  c.sim.duration = 20.0;
  return c;
}

Grid small_grid() {
  Grid g;
  g.axes.push_back(parse_axis("pto.inertia=0.05:0.25:0.05"));
  g.axes.push_back(parse_axis("pto.gear_ratio=1,1.5,2.2"));
  return g;
}

TEST(Sweep, AxisParsing) {
  const Axis a = parse_axis("pto.inertia=0.05:0.5:0.01");
  ASSERT_EQ(a.values.size(), 46u);
  EXPECT_EQ(a.values.front(), 0.05);
  EXPECT_EQ(a.values[7], 0.12);  // decimal-friendly, not 0.12000000000000001
  EXPECT_EQ(a.values.back(), 0.5);
  const Axis l = parse_axis("control.threshold_rpm=0,170,190");
  EXPECT_EQ(l.values, (std::vector<double>{0.0, 170.0, 190.0}));
  EXPECT_EQ(parse_axis("control.threshold_rpm=0:200:5").values.size(), 41u);
  EXPECT_EQ(parse_axis("pto.gear_ratio=0.5:5:0.1").values.size(), 46u);
  EXPECT_THROW((void)parse_axis("pto.inertia"), ConfigError);
  EXPECT_THROW((void)parse_axis("pto.inertia=0.05:0.5:0.07"), ConfigError);  // not whole steps
  EXPECT_THROW((void)parse_axis("pto.inertia=0.5:0.05:0.01"), ConfigError);
  EXPECT_THROW((void)parse_axis("pto.inertia=a,b"), ConfigError);
  EXPECT_THROW((void)parse_axis("sim.scheme=1,2"), ConfigError);
  try {
    (void)parse_axis("pto.inertai=0.1,0.2");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("pto.inertia"), std::string::npos) << e.what();
  }
}

TEST(Sweep, GridIsRowMajor) {
  const Grid g = small_grid();
  ASSERT_EQ(g.size(), 15u);
  EXPECT_EQ(g.point(0), (std::vector<double>{0.05, 1.0}));
  EXPECT_EQ(g.point(1), (std::vector<double>{0.05, 1.5}));
  EXPECT_EQ(g.point(3), (std::vector<double>{0.1, 1.0}));
  EXPECT_EQ(g.point(14), (std::vector<double>{0.25, 2.2}));
}

TEST(Sweep, SameBytesForAnyThreadCountAndMatchesSimulate) {
  const fs::path d = scratch("threads");
  const Grid g = small_grid();
  std::string first;
  for (unsigned threads : {1u, 2u, 3u}) {
    SweepOptions o;
    o.out = (d / ("t" + std::to_string(threads) + ".csv")).string();
    o.threads = threads;
    const SweepReport r = run_sweep(short_base(), g, o);
    EXPECT_EQ(r.cases, 15u);
    EXPECT_EQ(r.computed, 15u);
    const std::string csv = read_file(o.out);
    if (first.empty()) first = csv;
    EXPECT_EQ(csv, first) << threads << " threads";
    EXPECT_FALSE(fs::exists(o.out + ".partial"));
    EXPECT_TRUE(fs::exists(o.out + ".json"));
  }
  EXPECT_EQ(std::count(first.begin(), first.end(), '\n'), 16);
  // Row 5 is (0.1, 2.2): the same numbers as one simulate() of that case.
  Config c = short_base();
  c.pto.inertia = 0.1;
  c.pto.gear_ratio = 2.2;
  std::vector<double> cells{0.1, 2.2};
  for (double v : sweep_values(simulate(c).summary)) cells.push_back(v);
  const std::string row = sweep_csv_row(cells);
  EXPECT_NE(first.find("\n" + row), std::string::npos) << row;
  EXPECT_EQ(first.substr(0, first.find('\n') + 1), sweep_csv_header(SweepTable(g, 0)));
}

TEST(Sweep, ResumesFromAnInterruptedJournal) {
  const fs::path d = scratch("resume");
  const Grid g = small_grid();
  SweepOptions full;
  full.out = (d / "full.csv").string();
  full.threads = 1;
  (void)run_sweep(short_base(), g, full);
  const std::string expected = read_file(full.out);

  // Stop after 6 cases (2 threads: the journal is in completion order), then cut the last row
  // in the middle as a kill -9 during a write would.
  SweepOptions o;
  o.out = (d / "cut.csv").string();
  o.threads = 2;
  o.progress = [](std::size_t done, std::size_t, std::size_t) { return done < 6; };
  const SweepReport stopped = run_sweep(short_base(), g, o);
  EXPECT_TRUE(stopped.interrupted);
  EXPECT_FALSE(fs::exists(o.out));
  ASSERT_TRUE(fs::exists(o.out + ".partial"));
  {
    std::ofstream j(o.out + ".partial", std::ios::app);
    j << "14,0.25,2.2,123.4";  // no newline: an incomplete row
  }
  o.progress = nullptr;
  o.resume = true;
  const SweepReport resumed = run_sweep(short_base(), g, o);
  EXPECT_FALSE(resumed.interrupted);
  EXPECT_EQ(resumed.computed, 15u - 6u);
  EXPECT_EQ(read_file(o.out), expected);
  EXPECT_FALSE(fs::exists(o.out + ".partial"));

  // A journal of another sweep is refused, not mixed in.
  o.progress = [](std::size_t done, std::size_t, std::size_t) { return done < 3; };
  o.resume = false;
  (void)run_sweep(short_base(), g, o);
  Grid other = g;
  other.axes[0] = parse_axis("pto.inertia=0.1,0.2");
  o.resume = true;
  o.progress = nullptr;
  EXPECT_THROW((void)run_sweep(short_base(), other, o), ConfigError);
}

TEST(Sweep, FinishedSweepResumedDoesNothing) {
  const fs::path d = scratch("finished");
  SweepOptions o;
  o.out = (d / "s.csv").string();
  (void)run_sweep(short_base(), small_grid(), o);
  const std::string csv = read_file(o.out);
  o.resume = true;
  const SweepReport again = run_sweep(short_base(), small_grid(), o);
  EXPECT_TRUE(again.already_complete);
  EXPECT_EQ(read_file(o.out), csv);
  // A different grid is a different sweep: resuming it computes it.
  Grid other = small_grid();
  other.axes[1] = parse_axis("pto.gear_ratio=1,2");
  const SweepReport other_run = run_sweep(short_base(), other, o);
  EXPECT_FALSE(other_run.already_complete);
  EXPECT_EQ(other_run.computed, 10u);
}

TEST(Sweep, InvalidCaseIsRejectedBeforeAnythingRuns) {
  const fs::path d = scratch("invalid");
  Grid g;
  g.axes.push_back(parse_axis("buoy.mass=200,900"));  // 900 kg does not float
  SweepOptions o;
  o.out = (d / "s.csv").string();
  try {
    (void)run_sweep(short_base(), g, o);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("buoy.mass=900"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(o.out));
  EXPECT_FALSE(fs::exists(o.out + ".partial"));
}

TEST(Sweep, ResultsAreAValueTableTheSameWithOrWithoutFiles) {
  const fs::path d = scratch("table");
  SweepOptions with_files;
  with_files.out = (d / "s.csv").string();
  const SweepReport a = run_sweep(short_base(), small_grid(), with_files);
  const SweepReport b = run_sweep(short_base(), small_grid(), SweepOptions{});
  ASSERT_EQ(a.table.rows, 15u);
  EXPECT_EQ(a.table.cells, b.table.cells);
  EXPECT_EQ(a.table.keys, (std::vector<std::string>{"pto.inertia", "pto.gear_ratio"}));
  EXPECT_EQ(a.table.columns, sweep_summary_columns());
  // The CSV is the table, and a row is its case's simulate().
  EXPECT_EQ(read_file(with_files.out), sweep_csv(a.table));
  Config c = short_base();
  c.pto.inertia = 0.1;
  c.pto.gear_ratio = 2.2;
  EXPECT_EQ(a.table.at(5, "pto.inertia"), 0.1);
  EXPECT_EQ(a.table.at(5, "mean_electrical_power_w"), simulate(c).summary.mean_electrical_power_w);
  EXPECT_EQ(a.table.column("peak_tension_n").size(), 15u);
  EXPECT_THROW((void)a.table.column("nonsense"), std::out_of_range);
  // A finished sweep resumed gives the same table, read back from its CSV.
  with_files.resume = true;
  const SweepReport again = run_sweep(short_base(), small_grid(), with_files);
  EXPECT_TRUE(again.already_complete);
  EXPECT_EQ(again.table.cells, a.table.cells);
}

TEST(Sweep, ACorruptJournalLineIsRefusedWithItsLocation) {
  const fs::path d = scratch("corrupt");
  SweepOptions o;
  o.out = (d / "s.csv").string();
  o.progress = [](std::size_t done, std::size_t, std::size_t) { return done < 3; };
  (void)run_sweep(short_base(), small_grid(), o);
  const std::string journal = read_file(o.out + ".partial");
  o.progress = nullptr;
  o.resume = true;
  auto resume_with = [&](const std::string& extra) {
    write_file_atomic(o.out + ".partial", journal + extra);
    try {
      (void)run_sweep(short_base(), small_grid(), o);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  // Too few cells, a NaN, a key value that is not the case's (case 4 is I = 0.1, GR = 1.5).
  const std::size_t columns = sweep_summary_columns().size();
  auto row = [&](const std::string& keys, const std::string& first) {
    std::string r = "4," + keys + "," + first;
    for (std::size_t i = 1; i < columns; ++i) r += ",1";
    return r + "\n";
  };
  EXPECT_NE(resume_with("4,0.1,1.5,1\n").find("s.csv.partial:6:1: corrupt journal line"),
            std::string::npos);
  EXPECT_NE(resume_with(row("0.1,1.5", "nan")).find("corrupt journal line"), std::string::npos);
  EXPECT_NE(resume_with(row("9.9,1.5", "1")).find("corrupt journal line"), std::string::npos);
  // A well-formed row is taken as it is.
  EXPECT_EQ(resume_with(row("0.1,1.5", "1")), "");
}

TEST(Sweep, ProblemHasFitnessAndBounds) {
  const SimulationProblem p(short_base(), {"pto.inertia", "pto.gear_ratio"}, {0.05, 0.5},
                            {0.5, 5.0});
  EXPECT_EQ(p.bounds().first, (std::vector<double>{0.05, 0.5}));
  const std::vector<double> f = p.fitness({0.1, 1.0});
  ASSERT_EQ(f.size(), 1u);
  Config c = short_base();
  EXPECT_EQ(f[0], -simulate(c).summary.mean_electrical_power_w);
}

// The same key varied twice is refused: every row would be computed at the last value.
TEST(Sweep, SameKeyVariedTwiceIsRefused) {
  Grid g;
  g.axes.push_back(parse_axis("pto.inertia=0.1,0.2"));
  g.axes.push_back(parse_axis("pto.inertia=0.3"));
  try {
    (void)run_sweep(short_base(), g, SweepOptions{});
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "pto.inertia");
    EXPECT_NE(e.message().find("twice"), std::string::npos) << e.message();
  }
  // And a design parameter given twice.
  EXPECT_THROW((void)make_design_problem(short_base(), {"pto.inertia=0.1:0.2", "pto.inertia=0.1:1"},
                                         parse_objective("mean_power"), {}),
               ConfigError);
}

// A numerical failure of a case names the case's key values and stays a NumericalError.
TEST(Sweep, NumericalFailureNamesTheCase) {
  Config c = short_base();
  c.sim.scheme = Scheme::rk4;
  c.pto.spool_tension = 0.0;
  c.pto.inertia = 1e-4;
  Grid g;
  g.axes.push_back(parse_axis("buoy.mass=200,0.01"));
  g.axes.push_back(parse_axis("pto.gear_ratio=1"));
  for (unsigned threads : {1u, 2u}) {
    SweepOptions o;
    o.threads = threads;
    try {
      (void)run_sweep(c, g, o);
      FAIL() << "no NumericalError";
    } catch (const NumericalError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind("sweep case buoy.mass=0.01 pto.gear_ratio=1: ", 0), 0u) << what;
      EXPECT_NE(what.find("runaway"), std::string::npos) << what;
    }
  }
}

}  // namespace
// Issue #23 §3: the cases of a study are bounded before anything is allocated: three axes of
// 1000 values each (1e9 cases) are refused, naming the limit.
TEST(Sweep, TooManyCasesAreRefusedBeforeAllocating) {
  Grid g;
  for (const char* spec : {"pto.inertia=0.001:1:0.001", "pto.gear_ratio=0.001:1:0.001",
                           "control.threshold_rpm=0.001:1:0.001"}) {
    g.axes.push_back(parse_axis(spec));
  }
  try {
    (void)g.size();
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("1000 x 1000 x 1000"), std::string::npos) << e.what();
  }
  g.axes.pop_back();
  EXPECT_EQ(g.size(), 1000000u);
}

// Issue #23 §5: a journal that an editor or a Windows copy gave a BOM and CRLF line ends is the
// same sweep's (it was refused as "another sweep"); the resumed CSV is the uninterrupted one.
TEST(Sweep, CrlfOrBomJournalResumesAsTheSameSweep) {
  const fs::path d = scratch("crlf");
  const Grid g = small_grid();
  SweepOptions full;
  full.out = (d / "full.csv").string();
  full.threads = 1;
  (void)run_sweep(short_base(), g, full);
  const std::string expected = read_file(full.out);
  SweepOptions o;
  o.out = (d / "cut.csv").string();
  o.threads = 1;
  o.progress = [](std::size_t done, std::size_t, std::size_t) { return done < 5; };
  ASSERT_TRUE(run_sweep(short_base(), g, o).interrupted);
  std::string journal = read_file(o.out + ".partial");
  std::string crlf = "\xEF\xBB\xBF";
  for (const char ch : journal) crlf += ch == '\n' ? std::string("\r\n") : std::string(1, ch);
  write_file_atomic(o.out + ".partial", crlf);
  o.progress = nullptr;
  o.resume = true;
  const SweepReport resumed = run_sweep(short_base(), g, o);
  EXPECT_EQ(resumed.computed, 15u - 5u);
  EXPECT_EQ(read_file(o.out), expected);
}

}  // namespace wavebuoy
