// Atomic output files and CSV formatting.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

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
    // The user's path, never an internal temporary name.
    EXPECT_EQ(std::string(e.what()).find(".tmp."), std::string::npos) << e.what();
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

// The atomic writer never renames over something that is not a regular file: a device or FIFO is
// written in place, a directory refused (and check_output_file says so before anything runs).
TEST(Io, SpecialFilesAreWrittenInPlaceAndDirectoriesRefused) {
  const fs::path d = scratch_dir("special");
  // A directory: refused, and left as it was.
  const std::string dir = (d / "folder").string();
  fs::create_directories(dir);
  try {
    write_file_atomic(dir, "x");
    FAIL() << "no IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("'" + dir + "': it is a directory"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(check_output_file(dir), IoError);
  EXPECT_TRUE(fs::is_directory(dir));
  EXPECT_EQ(fs::directory_iterator(d)->path(), fs::path(dir));  // nothing else was created

  // A FIFO: written in place (a reader gets the bytes), still a FIFO afterwards.
  const std::string fifo = (d / "pipe").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string received;
  std::thread reader([&] {
    std::ifstream in(fifo, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    received = ss.str();
  });
  check_output_file(fifo);
  write_file_atomic(fifo, "through the pipe\n");
  reader.join();
  EXPECT_EQ(received, "through the pipe\n");
  EXPECT_TRUE(fs::is_fifo(fifo));

  // A character device of our own (the null device's numbers): still a device afterwards.
  const std::string dev = (d / "null").string();
  if (::mknod(dev.c_str(), S_IFCHR | 0666, ::makedev(1, 3)) == 0) {
    check_output_file(dev);
    write_file_atomic(dev, "discarded\n");
    EXPECT_TRUE(fs::is_character_file(dev));
  }
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(d)) ++files;
  EXPECT_LE(files, 3u);  // no temporaries
  fs::remove_all(d);
}

// Through a symlink, the file it points to is replaced; the link stays a link.
TEST(Io, SymlinkedOutputReplacesItsTarget) {
  const fs::path d = scratch_dir("symlink");
  fs::create_directories(d / "data");
  write_file_atomic((d / "data" / "real.csv").string(), "old\n");
  fs::create_symlink(d / "data" / "real.csv", d / "link.csv");
  write_file_atomic((d / "link.csv").string(), "new\n");
  EXPECT_TRUE(fs::is_symlink(d / "link.csv"));
  EXPECT_EQ(read_file((d / "data" / "real.csv").string()), "new\n");
  fs::remove_all(d);
}

TEST(Io, CheckOutputFileWritesNothingAndNamesTheFolder) {
  const fs::path d = scratch_dir("check");
  check_output_file((d / "new.csv").string());
  EXPECT_FALSE(fs::exists(d / "new.csv"));
  try {
    check_output_file((d / "missing" / "x.csv").string());
    FAIL() << "no IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find((d / "missing").string()), std::string::npos);
  }
  write_file_atomic((d / "plain").string(), "x");
  EXPECT_THROW(check_output_file((d / "plain" / "x.csv").string()), IoError);
  EXPECT_THROW(check_output_file(""), IoError);
  fs::remove_all(d);
}

// A pid that is certainly not running: a child that has exited and been reaped.
long gone_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return static_cast<long>(child);
}

TEST(Io, TemporariesOfGoneProcessesAreRemovedByTheNextWrite) {
  const fs::path d = scratch_dir("stale");
  const std::string path = (d / "out.csv").string();
  const long gone = gone_pid();
  const long self = static_cast<long>(::getpid());
  auto touch = [](const std::string& p) { std::ofstream(p) << "half"; };
  touch(path + ".tmp." + std::to_string(gone) + ".0");       // killed mid-write
  touch(path + ".tmp." + std::to_string(gone) + ".7.png");   // a killed plot's image
  touch(path + ".tmp." + std::to_string(self) + ".999999");  // this process's own: in use
  touch(path + ".tmp.1.0");                                  // a live process's (pid 1)
  touch((d / "other.csv.tmp.").string() + std::to_string(gone) + ".0");  // another file's
  write_file_atomic(path, "done\n");
  EXPECT_EQ(read_file(path), "done\n");
  EXPECT_FALSE(fs::exists(path + ".tmp." + std::to_string(gone) + ".0"));
  EXPECT_FALSE(fs::exists(path + ".tmp." + std::to_string(gone) + ".7.png"));
  EXPECT_TRUE(fs::exists(path + ".tmp." + std::to_string(self) + ".999999"));
  EXPECT_TRUE(fs::exists(path + ".tmp.1.0"));
  EXPECT_TRUE(fs::exists((d / "other.csv.tmp.").string() + std::to_string(gone) + ".0"));
  // The holder of the output's lock removes every other process's temporaries.
  EXPECT_EQ(remove_stale_temporaries(path, true), 1u);
  EXPECT_FALSE(fs::exists(path + ".tmp.1.0"));
  EXPECT_TRUE(fs::exists(path + ".tmp." + std::to_string(self) + ".999999"));
  fs::remove_all(d);
}

TEST(Io, OutputLockIsExclusiveNamesItsHolderAndLeavesNoFile) {
  const fs::path d = scratch_dir("lock");
  const std::string path = (d / "sweep.csv").string();
  {
    const OutputLock lock(path);
    EXPECT_TRUE(fs::exists(path + ".lock"));
    try {
      const OutputLock second(path);  // flock: a second open file conflicts, even in-process
      FAIL() << "no IoError";
    } catch (const IoError& e) {
      EXPECT_EQ(std::string(e.what()), "'" + path +
                                           "' is being written by another wavebuoy process (pid " +
                                           std::to_string(static_cast<long>(::getpid())) + ")");
    }
  }
  EXPECT_FALSE(fs::exists(path + ".lock"));
  // A lock file left by a killed process does not block.
  std::ofstream(path + ".lock") << "12345\n";
  { const OutputLock again(path); }
  EXPECT_FALSE(fs::exists(path + ".lock"));
  fs::remove_all(d);
}

}  // namespace
// Issue #23 §4: a dangling symlink keeps its promise, the file it points to is written (it was
// replaced by a regular file); a chain of links too.
TEST(Io, DanglingSymlinkWritesTheFileItPointsTo) {
  const fs::path d = scratch_dir("dangling");
  fs::create_directories(d / "data");
  fs::create_symlink(d / "data" / "new.csv", d / "link.csv");
  fs::create_symlink("link.csv", d / "link2.csv");
  check_output_file((d / "link2.csv").string());
  write_file_atomic((d / "link2.csv").string(), "x\n");
  EXPECT_TRUE(fs::is_symlink(d / "link.csv"));
  EXPECT_TRUE(fs::is_symlink(d / "link2.csv"));
  EXPECT_EQ(read_file((d / "data" / "new.csv").string()), "x\n");
  // A link into a missing folder names that folder.
  fs::create_symlink(d / "nowhere" / "f.csv", d / "bad.csv");
  EXPECT_THROW(check_output_file((d / "bad.csv").string()), IoError);
  fs::remove_all(d);
}

// Issue #23 §4: the lock of a sweep or matrix holds across commands: any write of its output by
// another process is refused while it runs (a matrix on a sweep's --out wrote over it).
TEST(Io, AnotherProcessesLockRefusesEveryWriteOfTheFile) {
  const fs::path d = scratch_dir("lock_writes");
  const std::string out = (d / "s.csv").string();
  const OutputLock mine(out);
  write_file_atomic(out, "ours\n");  // this process holds it: written
  EXPECT_EQ(read_file(out), "ours\n");
  const pid_t child = ::fork();
  if (child == 0) {
    int code = 0;
    try {
      write_file_atomic(out, "theirs\n");
      code = 1;
    } catch (const IoError& e) {
      code = std::string(e.what()).find("being written by another wavebuoy process") !=
                     std::string::npos
                 ? 0
                 : 2;
    }
    ::_exit(code);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  EXPECT_EQ(read_file(out), "ours\n");
  fs::remove_all(d);
}

// Issue #23 §3: no text reader takes more than its budget (/dev/zero reached 1.4 GB).
TEST(Io, TextInputsAreReadWithinTheirBudget) {
  try {
    (void)read_text_input("/dev/zero", "--tension-input");
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--tension-input /dev/zero"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("256 MiB"), std::string::npos) << e.what();
  }
}

// Issue #23 §3: the time series is written in blocks, the same bytes as timeseries_to_csv.
TEST(Io, TimeSeriesWrittenInBlocksIsTheSameCsv) {
  const fs::path d = scratch_dir("ts_blocks");
  TimeSeries s;
  for (int i = 0; i < 30000; ++i) {
    Sample x{};
    x.t = 0.01 * i;
    x.z = std::sin(x.t);
    s.push(x);
  }
  write_timeseries_csv((d / "ts.csv").string(), s);
  EXPECT_EQ(read_file((d / "ts.csv").string()), timeseries_to_csv(s));
  fs::remove_all(d);
}

}  // namespace wavebuoy
