// Atomic file output and CSV formatting.
#include "wavebuoy/io/io.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "wavebuoy/errors.hpp"

namespace wavebuoy {

namespace {
std::string errno_text() {
  return std::strerror(errno);
}
}  // namespace

void write_file_atomic(const std::string& path, std::string_view content) {
  static std::atomic<unsigned> counter{0};
  if (path.empty()) throw IoError("cannot write: empty output path");
  const std::filesystem::path target(path);
  const std::string tmp =
      fmt::format("{}.tmp.{}.{}", path, static_cast<long>(::getpid()), counter.fetch_add(1));
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) throw IoError(fmt::format("cannot write '{}': {}", path, errno_text()));
  bool ok = std::fwrite(content.data(), 1, content.size(), f) == content.size();
  ok = (std::fflush(f) == 0) && ok;
  ok = (::fsync(::fileno(f)) == 0) && ok;
  const std::string reason = ok ? std::string() : errno_text();
  ok = (std::fclose(f) == 0) && ok;
  if (!ok) {
    std::remove(tmp.c_str());
    throw IoError(
        fmt::format("cannot write '{}': {}", path, reason.empty() ? errno_text() : reason));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = errno_text();
    std::remove(tmp.c_str());
    throw IoError(fmt::format("cannot write '{}': {}", path, why));
  }
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(fmt::format("cannot read '{}': {}", path, errno_text()));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw IoError(fmt::format("cannot read '{}': {}", path, errno_text()));
  return ss.str();
}

std::string_view without_bom(std::string_view text) {
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
  return text;
}

std::string read_text_input(const std::string& path, const std::string& label) {
  const SourceLocation where{label.empty() ? path : label + " " + path};
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw ConfigError(where, "", "is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(where, "", fmt::format("cannot read: {}", errno_text()));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw ConfigError(where, "", fmt::format("cannot read: {}", errno_text()));
  std::string text = ss.str();
  if (without_bom(text).size() != text.size()) text.erase(0, 3);
  return text;
}

std::string timeseries_to_csv(const TimeSeries& s) {
  fmt::memory_buffer out;
  fmt::format_to(std::back_inserter(out), "t,eta,z,zdot,omega,rpm,tension,p_e,mode,load\n");
  for (std::size_t i = 0; i < s.size(); ++i) {
    fmt::format_to(std::back_inserter(out),
                   "{:.6f},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{},{:.9g}\n", s.t[i],
                   s.eta[i], s.z[i], s.zdot[i], s.omega[i], s.rpm[i], s.tension[i], s.power[i],
                   mode_name(s.mode[i]), s.load[i]);
  }
  return fmt::to_string(out);
}

std::vector<std::vector<std::string>> csv_rows(std::string_view csv) {
  std::vector<std::vector<std::string>> rows;
  std::size_t pos = 0;
  while (pos < csv.size()) {
    std::size_t nl = csv.find('\n', pos);
    if (nl == std::string_view::npos) nl = csv.size();
    const std::string_view line = csv.substr(pos, nl - pos);
    pos = nl + 1;
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::size_t s = 0;
    for (;;) {
      const std::size_t c = line.find(',', s);
      cells.emplace_back(
          line.substr(s, c == std::string_view::npos ? std::string_view::npos : c - s));
      if (c == std::string_view::npos) break;
      s = c + 1;
    }
    rows.push_back(std::move(cells));
  }
  return rows;
}

}  // namespace wavebuoy
