// Atomic output files and CSV formatting.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/io/io.hpp"

namespace wavebuoy {
namespace {

namespace fs = std::filesystem;

fs::path scratch_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("wavebuoy_test_io_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(Io, AtomicWriteReplacesAndLeavesNoTemporaries) {
  const fs::path d = scratch_dir("replace");
  const std::string path = (d / "out.csv").string();
  write_file_atomic(path, "first\n");
  write_file_atomic(path, "second\n");
  EXPECT_EQ(read_file(path), "second\n");
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(d)) ++files;
  EXPECT_EQ(files, 1u);
  fs::remove_all(d);
}

TEST(Io, UnwritablePathIsAnIoErrorAndLeavesNothing) {
  const fs::path d = scratch_dir("missing");
  const std::string path = (d / "no_such_dir" / "out.csv").string();
  try {
    write_file_atomic(path, "x");
    FAIL() << "no IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_THROW(read_file(path), IoError);
  fs::remove_all(d);
}

TEST(Io, TimeSeriesCsvHasHeaderAndOneRowPerSample) {
  TimeSeries s;
  Sample a;
  a.t = 0.5;
  a.rpm = 120.25;
  a.mode = Mode::coupled;
  a.load = 1.0;
  s.push(a);
  a.t = 1.0;
  a.mode = Mode::free;
  s.push(a);
  const std::string csv = timeseries_to_csv(s);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "t,eta,z,zdot,omega,rpm,tension,p_e,mode,load");
  EXPECT_NE(csv.find("0.500000,0,0,0,0,120.25,0,0,coupled,1\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",free,1\n"), std::string::npos);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
}

}  // namespace
}  // namespace wavebuoy
