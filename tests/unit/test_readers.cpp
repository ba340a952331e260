// The checks every data-file reader makes (issue #11 §5): stdmet, swden, the elevation record,
// the tension input, the experiments and the power matrix. One class per test: each test runs
// every reader through the same case.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/io/files.hpp"
#include "wavebuoy/run/bench.hpp"
#include "wavebuoy/sea/ndbc.hpp"
#include "wavebuoy/sea/spectra.hpp"
#include "wavebuoy/study/calibrate.hpp"
#include "wavebuoy/study/matrix.hpp"

namespace wavebuoy {
namespace {

namespace fs = std::filesystem;

fs::path scratch_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("wavebuoy_test_readers_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

std::string record_text() {
  std::string s = "t,eta\n";
  for (int i = 0; i < 16; ++i)
    s += std::to_string(0.5 * i) + "," + std::to_string(0.1 * (i % 4)) + "\n";
  return s;
}

const std::string kMatrixHeader =
    "hs_m,te_s,mean_power_w,std_power_w,energy_flux_w_per_m,capture_width_m,capture_width_ratio,"
    "seeds\n";

// One valid file per reader, and how to read it from a path with a label.
struct Reader {
  std::string name, valid;
  std::function<void(const std::string& path, const std::string& label)> read;
};

std::vector<Reader> readers() {
  return {
      {"stdmet", "#YY MM DD hh mm WVHT DPD APD\n2021 1 1 0 0 1.0 8.0 6.0\n",
       [](const std::string& p, const std::string& l) {
         EXPECT_EQ(read_stdmet(p, l).valid_waves(), 1u);
       }},
      {"swden", "#YY MM DD hh mm .05 .10\n2019 2 6 0 0 1.0 2.0\n",
       [](const std::string& p, const std::string& l) {
         EXPECT_EQ(read_swden(p, l).frequency.size(), 2u);
       }},
      {"record", record_text(),
       [](const std::string& p, const std::string& l) {
         EXPECT_EQ(read_elevation_record(p, l).t.size(), 16u);
       }},
      {"tension", "t,tension\n0,1000\n0.1,1200\n",
       [](const std::string& p, const std::string& l) {
         EXPECT_EQ(read_tension_csv(p, l).t.size(), 2u);
       }},
      {"experiments",
       "name,amplitude_m,frequency_hz,inertia_kgm2,mean_power_w\nA,0.1,0.3,0.05,12.5\n",
       [](const std::string& p, const std::string& l) {
         EXPECT_EQ(read_experiments(p, l).size(), 1u);
       }},
      {"matrix", kMatrixHeader + "0.75,5.5,120,3,1520,0.08,0.08,1\n",
       [](const std::string& p, const std::string& l) {
         EXPECT_EQ(read_power_matrix(p, l).power.size(), 1u);
       }},
  };
}

TEST(Readers, EveryReaderAcceptsAUtf8Bom) {
  const fs::path d = scratch_dir("bom");
  for (const Reader& r : readers()) {
    SCOPED_TRACE(r.name);
    const fs::path p = d / (r.name + ".txt");
    write(p, "\xEF\xBB\xBF" + r.valid);
    EXPECT_NO_THROW(r.read(p.string(), "--input"));
  }
  EXPECT_EQ(read_text_input((d / "stdmet.txt").string()).substr(0, 3), "#YY");
}

// A directory, a missing file or an unreadable one is bad input (ConfigError, exit 2) that names
// the option it was given with, not "empty file" nor a file error.
TEST(Readers, EveryReaderRefusesADirectoryOrAMissingFileNamingTheOption) {
  const fs::path d = scratch_dir("dir");
  for (const Reader& r : readers()) {
    SCOPED_TRACE(r.name);
    try {
      r.read(d.string(), "--input");
      ADD_FAILURE() << "a directory was read";
    } catch (const ConfigError& e) {
      EXPECT_EQ(std::string(e.what()), "--input " + d.string() + ": is a directory");
    }
    const std::string missing = (d / "missing.txt").string();
    try {
      r.read(missing, "wave.record_file");
      ADD_FAILURE() << "a missing file was read";
    } catch (const ConfigError& e) {
      EXPECT_TRUE(
          std::string(e.what()).starts_with("wave.record_file " + missing + ": cannot read"))
          << e.what();
    }
  }
}

// Locations are file:line:column, the column that of the offending cell.
TEST(Readers, EveryReaderNamesTheColumnOfTheOffendingCell) {
  const auto where = [](const std::function<void()>& f) -> std::string {
    try {
      f();
    } catch (const ConfigError& e) {
      return e.where().str();
    }
    return "no error";
  };
  EXPECT_EQ(where([] {
              (void)parse_stdmet("#YY MM DD hh mm WVHT DPD APD\n2021 1 1 0 0 1.0 x 6\n", "f");
            }),
            "f:2:18");
  EXPECT_EQ(where([] { (void)parse_swden("#YY MM DD hh mm .05 .10\n2019 2 6 0 0 1.0 y\n", "f"); }),
            "f:2:18");
  EXPECT_EQ(where([] { (void)parse_elevation_record("t,eta\n0,0\n1,zz\n", "f"); }), "f:3:3");
  EXPECT_EQ(where([] { (void)parse_tension_csv("t,tension\n0,1\n0.5,  x\n", "f"); }), "f:3:7");
  EXPECT_EQ(where([] {
              (void)parse_experiments(
                  "name,amplitude_m,frequency_hz,inertia_kgm2,mean_power_w\nA,0.1,0.3,-1,2\n", "f");
            }),
            "f:2:11");
  EXPECT_EQ(
      where([] { (void)parse_power_matrix_csv(kMatrixHeader + "0.75,5.5,nan,3,1,1,1,1\n", "f"); }),
      "f:2:10");
}

// Issue #23 §5: a tension row with more cells than the header was read; an experiment named
// twice (with other values) was accepted; a subnormal measurement gave "+inf %".
TEST(Readers, RowsMatchTheirHeaderNamesAreUniqueAndValuesNormal) {
  const auto error = [](const std::function<void()>& f) -> std::string {
    try {
      f();
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "no error";
  };
  std::string e = error([] { (void)parse_tension_csv("t,tension\n0,1\n0.5,2,9\n1,3\n", "f"); });
  EXPECT_NE(e.find("f:3:7: expected 2 cells as in the header, got 3"), std::string::npos) << e;
  // A line '""' is one empty cell, not a blank line (fuzz_tension found it skipped as blank).
  e = error([] { (void)parse_tension_csv("tension,t\n\"\"\r\n9,0\n10,0.2\n", "f"); });
  EXPECT_NE(e.find("f:2:1: expected 2 cells as in the header, got 1"), std::string::npos) << e;
  const std::string head = "name,amplitude_m,frequency_hz,inertia_kgm2,mean_power_w,mean_rpm\n";
  e = error([&] { (void)parse_experiments(head + "A,0.1,0.3,0.1,2,\nA,0.1,0.3,0.1,3,\n", "f"); });
  EXPECT_NE(e.find("f:3:1: experiment 'A' is given twice (first at line 2)"), std::string::npos)
      << e;
  // A record value beyond any sea is bad input naming the file (it was a numerical failure).
  std::string rec = "t,eta\n";
  for (int i = 0; i < 10; ++i) rec += std::to_string(0.1 * i) + (i == 4 ? ",1e308\n" : ",0.5\n");
  e = error([&] { (void)parse_elevation_record(rec, "f"); });
  EXPECT_NE(e.find("f:6:"), std::string::npos) << e;
  EXPECT_NE(e.find("not a sea surface elevation"), std::string::npos) << e;
  e = error([&] { (void)parse_experiments(head + "A,0.1,0.3,0.1,,1e-310\n", "f"); });
  EXPECT_NE(e.find("f:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("mean_rpm"), std::string::npos) << e;
}

}  // namespace
}  // namespace wavebuoy
