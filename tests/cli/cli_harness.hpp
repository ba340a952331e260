// What the command-line tests share: run the program in a scratch folder, read files, check
// images.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace wavebuoy_test {

namespace fs = std::filesystem;

struct CliRun {
  int code = -1;
  std::string out, err;
};

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("wavebuoy_test_cli_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

inline CliRun wavebuoy_cli(const std::string& args, const fs::path& dir) {
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = std::string("cd '") + dir.string() + "' && '" + WAVEBUOY_CLI + "' " +
                          args + " > '" + out.string() + "' 2> '" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}

inline bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

inline std::size_t file_count(const fs::path& d) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(d)) ++n;
  return n;
}

// PNG signature and the IHDR width/height.
inline bool png_of_size(const fs::path& p, unsigned width, unsigned height) {
  const std::string s = slurp(p);
  if (s.size() < 24 || s.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) return false;
  auto be32 = [&](std::size_t i) {
    return (static_cast<unsigned>(static_cast<unsigned char>(s[i])) << 24) |
           (static_cast<unsigned>(static_cast<unsigned char>(s[i + 1])) << 16) |
           (static_cast<unsigned>(static_cast<unsigned char>(s[i + 2])) << 8) |
           static_cast<unsigned>(static_cast<unsigned char>(s[i + 3]));
  };
  return be32(16) == width && be32(20) == height;
}

}  // namespace wavebuoy_test
