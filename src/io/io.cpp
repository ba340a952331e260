// Atomic file output and CSV formatting.
#include "wavebuoy/io/io.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <utility>

#include "wavebuoy/errors.hpp"

namespace wavebuoy {

namespace {

namespace fs = std::filesystem;

std::string errno_text(int err = errno) {
  return std::strerror(err);
}

// Where and how write_file_atomic writes `path`.
struct OutputTarget {
  std::string file;  // the file renamed over (a symlink's target), or the path written in place
  bool in_place = false;
};

// The file a missing `path` names: `path` itself, or, when it is a dangling symlink (a chain of
// them), the file its last link points to, which is then created (as a symlink to an existing
// file has that file replaced). Throws IoError for a loop of links.
std::string dangling_target(const std::string& path) {
  fs::path p = path;
  for (int depth = 0; depth < 40; ++depth) {
    std::error_code ec;
    const fs::file_status st = fs::symlink_status(p, ec);
    if (ec || !fs::is_symlink(st)) return p.string();
    const fs::path to = fs::read_symlink(p, ec);
    if (ec) return p.string();
    p = to.is_absolute() ? to : p.parent_path() / to;
  }
  throw IoError(fmt::format("cannot write '{}': too many levels of symbolic links", path));
}

// A device, FIFO or socket, and anything under /dev or /proc (/dev/stdout is a symlink to the
// process's own descriptor, which may be a regular file the shell opened), is written in place;
// a directory is refused; a regular file is replaced through its symlinks, if any.
OutputTarget output_target(const std::string& path) {
  if (path.empty()) throw IoError("cannot write: empty output path");
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    const int err = errno;
    if (err == ENOENT) return {dangling_target(path), false};  // a new file
    throw IoError(fmt::format("cannot write '{}': {}", path, errno_text(err)));
  }
  if (S_ISDIR(st.st_mode)) throw IoError(fmt::format("cannot write '{}': it is a directory", path));
  std::error_code ec;
  const std::string absolute = fs::absolute(path, ec).lexically_normal().string();
  const bool system_file =
      !ec && (absolute.rfind("/dev/", 0) == 0 || absolute.rfind("/proc/", 0) == 0);
  if (!S_ISREG(st.st_mode) || system_file) return {path, true};
  struct stat lst {};
  if (::lstat(path.c_str(), &lst) == 0 && S_ISLNK(lst.st_mode)) {
    const fs::path real = fs::canonical(path, ec);
    if (!ec) return {real.string(), false};
  }
  return {path, false};
}

// Opens and writes (appending: a device or FIFO has no length, and a regular file reached
// through /dev/stdout keeps what the shell put there); no temporary, no rename, no fsync.
void write_in_place(const std::string& path, const ContentProducer& produce) {
  int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) throw IoError(fmt::format("cannot write '{}': {}", path, errno_text()));
  // The program's own standard output or error given as a file (/dev/stdout redirected to a
  // file): written through that descriptor, after what is buffered for it, so that the two
  // streams do not overwrite each other in the file.
  struct stat st {
  }, std_st{};
  if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode)) {
    for (const int std_fd : {STDOUT_FILENO, STDERR_FILENO}) {
      if (::fstat(std_fd, &std_st) == 0 && std_st.st_dev == st.st_dev &&
          std_st.st_ino == st.st_ino) {
        std::fflush(std_fd == STDOUT_FILENO ? stdout : stderr);
        const int dup = ::fcntl(std_fd, F_DUPFD_CLOEXEC, 0);
        if (dup >= 0) {
          ::close(fd);
          fd = dup;
        }
        break;
      }
    }
  }
  auto sink = [&](std::string_view content) {
    std::size_t done = 0;
    while (done < content.size()) {
      const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        const std::string why = n < 0 ? errno_text() : std::string("nothing written");
        throw IoError(fmt::format("cannot write '{}': {}", path, why));
      }
      done += static_cast<std::size_t>(n);
    }
  };
  try {
    produce(sink);
  } catch (...) {
    ::close(fd);
    throw;
  }
  if (::close(fd) != 0 && errno != EINTR) {
    throw IoError(fmt::format("cannot write '{}': {}", path, errno_text()));
  }
}

// The folder a new file `file` goes in.
fs::path folder_of(const std::string& file) {
  const fs::path folder = fs::path(file).parent_path();
  return folder.empty() ? fs::path(".") : folder;
}

}  // namespace

namespace {

// The lock files this process holds (OutputLock), so that its own writes of a locked output
// need no second lock (flock locks of one process on two descriptors would exclude each other).
// (By pid: a forked child inherits the set, not the locks' ownership.)
std::mutex g_held_mu;
std::multiset<std::pair<long, std::string>> g_held;

std::pair<long, std::string> held_key(const std::string& lock_path) {
  return {static_cast<long>(::getpid()), lock_path};
}

bool held_here(const std::string& lock_path) {
  const std::lock_guard<std::mutex> lock(g_held_mu);
  return g_held.count(held_key(lock_path)) > 0;
}

// The lock file of an output: beside the file written (a symlink's target), "<file>.lock".
std::string lock_file_of(const std::string& path) {
  return output_target(path).file + ".lock";
}

struct LockAttempt {
  int fd = -1;        // >= 0: held
  int err = 0;        // the errno of a failure (0 with holder: another process holds it)
  bool busy = false;  // another process holds it
  long holder = 0;    // its pid, if the lock file says
};

LockAttempt try_lock(const std::string& lock_path) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd < 0) return {-1, errno, false, 0};
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      if (err == EWOULDBLOCK) {
        char buf[32] = {};
        const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
        ::close(fd);
        return {-1, 0, true, n > 0 ? std::strtol(buf, nullptr, 10) : 0};
      }
      ::close(fd);
      return {-1, err, false, 0};
    }
    // The previous owner may have removed the file between our open and our flock: then this
    // lock is on a file nobody else sees, and we try again.
    struct stat held {
    }, named{};
    if (::fstat(fd, &held) == 0 && ::stat(lock_path.c_str(), &named) == 0 &&
        held.st_dev == named.st_dev && held.st_ino == named.st_ino) {
      const std::string pid = fmt::format("{}\n", static_cast<long>(::getpid()));
      if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) < 0) {
        const int err = errno;
        ::close(fd);
        return {-1, err, false, 0};
      }
      return {fd, 0, false, 0};
    }
    ::close(fd);
  }
  return {-1, EAGAIN, false, 0};
}

std::string busy_message(const std::string& path, long pid) {
  return fmt::format("'{}' is being written by another wavebuoy process{}", path,
                     pid > 0 ? fmt::format(" (pid {})", pid) : std::string());
}

}  // namespace

std::string temporary_name(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  return fmt::format("{}.tmp.{}.{}", path, static_cast<long>(::getpid()), counter.fetch_add(1));
}

std::size_t remove_stale_temporaries(const std::string& path, bool all_others) {
  if (path.empty()) return 0;
  const std::string prefix = fs::path(path).filename().string() + ".tmp.";
  const long self = static_cast<long>(::getpid());
  std::size_t removed = 0;
  std::error_code ec;
  for (fs::directory_iterator it(folder_of(path), ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    // "<pid>." then anything: the pid of the process that made it.
    std::size_t k = prefix.size();
    long pid = 0;
    while (k < name.size() && k - prefix.size() < 9 && name[k] >= '0' && name[k] <= '9') {
      pid = pid * 10 + (name[k++] - '0');
    }
    if (k == prefix.size() || k + 1 >= name.size() || name[k] != '.' || pid <= 0) continue;
    if (pid == self) continue;
    const bool gone = ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
    if (!gone && !all_others) continue;
    std::error_code e2;
    if (!fs::is_regular_file(it->symlink_status(e2)) || e2) continue;
    if (fs::remove(it->path(), e2) && !e2) ++removed;
  }
  return removed;
}

bool written_in_place(const std::string& path) {
  return output_target(path).in_place;
}

void check_output_file(const std::string& path) {
  const OutputTarget t = output_target(path);
  if (t.in_place) {
    if (::access(t.file.c_str(), W_OK) != 0) {
      throw IoError(fmt::format("cannot write '{}': {}", path, errno_text()));
    }
    return;
  }
  const fs::path folder = folder_of(t.file);
  struct stat st {};
  if (::stat(folder.c_str(), &st) != 0) {
    const int err = errno;
    if (err == ENOENT) {
      throw IoError(
          fmt::format("cannot write '{}': the folder '{}' does not exist", path, folder.string()));
    }
    throw IoError(fmt::format("cannot write '{}': {}: {}", path, folder.string(), errno_text(err)));
  }
  if (!S_ISDIR(st.st_mode)) {
    throw IoError(fmt::format("cannot write '{}': '{}' is not a folder", path, folder.string()));
  }
  if (::access(folder.c_str(), W_OK | X_OK) != 0) {
    throw IoError(
        fmt::format("cannot write '{}': the folder '{}': {}", path, folder.string(), errno_text()));
  }
}

void write_file_atomic(const std::string& path, std::string_view content) {
  write_file_atomic(path, [content](const ContentSink& sink) { sink(content); });
}

void write_file_atomic(const std::string& path, const ContentProducer& produce) {
  const OutputTarget target = output_target(path);
  if (target.in_place) {
    write_in_place(path, produce);
    return;
  }
  // Another process's sweep or matrix writing this file holds its lock: refused (exit 4),
  // whichever command this is. The write itself holds the lock for its duration.
  struct WriteLock {
    std::string lock_path;
    int fd = -1;
    ~WriteLock() {
      if (fd < 0) return;
      {
        const std::lock_guard<std::mutex> lock(g_held_mu);
        g_held.erase(g_held.find(held_key(lock_path)));
      }
      ::unlink(lock_path.c_str());
      ::close(fd);
    }
  } guard{target.file + ".lock"};
  if (!held_here(guard.lock_path)) {
    const LockAttempt a = try_lock(guard.lock_path);
    if (a.busy) throw IoError(busy_message(path, a.holder));
    if (a.fd < 0) throw IoError(fmt::format("cannot write '{}': {}", path, errno_text(a.err)));
    const std::lock_guard<std::mutex> lock(g_held_mu);
    g_held.insert(held_key(guard.lock_path));
    guard.fd = a.fd;
  }
  remove_stale_temporaries(target.file);
  const std::string tmp = temporary_name(target.file);
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) throw IoError(fmt::format("cannot write '{}': {}", path, errno_text()));
  bool ok = true;
  try {
    produce([&](std::string_view content) {
      if (ok) ok = std::fwrite(content.data(), 1, content.size(), f) == content.size();
    });
  } catch (...) {
    std::fclose(f);
    std::remove(tmp.c_str());
    throw;
  }
  ok = (std::fflush(f) == 0) && ok;
  ok = (::fsync(::fileno(f)) == 0) && ok;
  const std::string reason = ok ? std::string() : errno_text();
  ok = (std::fclose(f) == 0) && ok;
  if (!ok) {
    std::remove(tmp.c_str());
    throw IoError(
        fmt::format("cannot write '{}': {}", path, reason.empty() ? errno_text() : reason));
  }
  if (std::rename(tmp.c_str(), target.file.c_str()) != 0) {
    const std::string why = errno_text();
    std::remove(tmp.c_str());
    throw IoError(fmt::format("cannot write '{}': {}", path, why));
  }
}

OutputLock::OutputLock(const std::string& path) : path_(path), lock_path_(lock_file_of(path)) {
  const LockAttempt a = try_lock(lock_path_);
  if (a.busy) throw IoError(busy_message(path_, a.holder));
  if (a.fd < 0) {
    throw IoError(fmt::format(
        "cannot lock '{}' (lock file '{}'): {}", path_, lock_path_,
        a.err == EAGAIN ? std::string("its lock file keeps changing") : errno_text(a.err)));
  }
  fd_ = a.fd;
  const std::lock_guard<std::mutex> lock(g_held_mu);
  g_held.insert(held_key(lock_path_));
}

OutputLock::~OutputLock() {
  if (fd_ < 0) return;
  {
    const std::lock_guard<std::mutex> lock(g_held_mu);
    const auto it = g_held.find(held_key(lock_path_));
    if (it != g_held.end()) g_held.erase(it);
  }
  ::unlink(lock_path_.c_str());  // while still holding it: the next owner sees a new file
  ::close(fd_);
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(fmt::format("cannot read '{}': {}", path, errno_text()));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw IoError(fmt::format("cannot read '{}': {}", path, errno_text()));
  return ss.str();
}

// A CSV line's cells (split_csv_cells in files.hpp).
namespace {

std::string_view trim_view(std::string_view s) {
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && space(s.front())) s.remove_prefix(1);
  while (!s.empty() && space(s.back())) s.remove_suffix(1);
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
  return s;
}

}  // namespace

std::vector<std::string_view> split_csv_cells(std::string_view line) {
  std::vector<std::string_view> cells;
  for (;;) {
    const auto comma = line.find(',');
    cells.push_back(trim_view(line.substr(0, comma)));
    if (comma == std::string_view::npos) break;
    line.remove_prefix(comma + 1);
  }
  return cells;
}

std::string_view without_bom(std::string_view text) {
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
  return text;
}

CsvPairEnd read_csv_column_pair(std::string_view text, const std::string& origin,
                                const std::string& key, const char* x, const char* y,
                                const char* x_order,
                                const std::function<void(const CsvPairRow&)>& row) {
  const auto fail = [&](int line, const std::string& msg, int column = 1) -> ConfigError {
    return ConfigError(SourceLocation{origin, line, column}, key, msg);
  };
  std::size_t col_x = 0, col_y = 0, needed = 0;
  bool have_header = false, have_row = false;
  double last_x = 0.0;
  CsvPairEnd end;
  std::string_view rest = without_bom(text);
  while (!rest.empty()) {
    const auto nl = rest.find('\n');
    const std::string_view raw = rest.substr(0, nl);
    rest = nl == std::string_view::npos ? std::string_view{} : rest.substr(nl + 1);
    ++end.line;
    // A blank line is whitespace only: a line '""' is a row of one (empty) cell, not blank.
    if (raw.find_first_not_of(" \t\r") == std::string_view::npos) continue;
    const std::vector<std::string_view> cells = split_csv_cells(raw);
    if (!have_header) {
      const auto find = [&](std::string_view name) {
        return static_cast<std::size_t>(std::find(cells.begin(), cells.end(), name) -
                                        cells.begin());
      };
      col_x = find(x);
      col_y = find(y);
      if (col_x == cells.size() || col_y == cells.size()) {
        throw fail(end.line, fmt::format("the header must name the columns '{}' and '{}' "
                                         "(missing '{}')",
                                         x, y, col_x == cells.size() ? x : y));
      }
      needed = cells.size();
      have_header = true;
      continue;
    }
    // Every row has the header's cells: a row with more is a shifted or merged row, not data.
    if (cells.size() != needed) {
      throw fail(
          end.line, fmt::format("expected {} cells as in the header, got {}", needed, cells.size()),
          cells.size() > needed ? static_cast<int>(cells[needed].data() - raw.data()) + 1 : 1);
    }
    const auto column_of = [&](std::size_t col) {
      return static_cast<int>(cells[col].data() - raw.data()) + 1;
    };
    const auto number = [&](std::size_t col, const char* name) {
      const std::string_view cell = cells[col];
      double v = 0.0;
      const auto res = std::from_chars(cell.data(), cell.data() + cell.size(), v);
      if (res.ec != std::errc() || res.ptr != cell.data() + cell.size()) {
        throw fail(end.line, fmt::format("column '{}': '{}' is not a number", name, cell),
                   column_of(col));
      }
      if (!std::isfinite(v)) {
        throw fail(end.line, fmt::format("column '{}': value '{}' is not finite", name, cell),
                   column_of(col));
      }
      return v;
    };
    CsvPairRow r;
    r.line = end.line;
    r.x = number(col_x, x);
    r.y = number(col_y, y);
    r.column_x = column_of(col_x);
    r.column_y = column_of(col_y);
    if (have_row && !(r.x > last_x)) {
      throw fail(end.line,
                 fmt::format("{} = {} is not {} ({} = {}): {} must be strictly increasing", x, r.x,
                             x_order, x, last_x, x),
                 r.column_x);
    }
    row(r);
    have_row = true;
    last_x = r.x;
    end.last_row_line = end.line;
  }
  if (!have_header) {
    throw fail(std::max(end.line, 1), fmt::format("empty file: expected a header '{},{}'", x, y));
  }
  return end;
}

std::string read_text_input(const std::string& path, const std::string& label) {
  const SourceLocation where{label.empty() ? path : label + " " + path};
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw ConfigError(where, "", "is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(where, "", fmt::format("cannot read: {}", errno_text()));
  // Bounded memory: read in blocks, never more than the budget (a device like /dev/zero, a FIFO
  // or a huge file is refused once the budget is passed, before the parser sees anything).
  std::string text;
  constexpr std::size_t kBlock = 1 << 20;
  for (;;) {
    const std::size_t at = text.size();
    text.resize(at + kBlock);
    in.read(text.data() + at, static_cast<std::streamsize>(kBlock));
    text.resize(at + static_cast<std::size_t>(in.gcount()));
    if (in.bad()) throw ConfigError(where, "", fmt::format("cannot read: {}", errno_text()));
    if (text.size() > kMaxTextInputBytes) {
      throw ConfigError(where, "",
                        fmt::format("the file is larger than the input budget of {} MiB",
                                    kMaxTextInputBytes >> 20));
    }
    if (in.eof() || in.gcount() == 0) break;
  }
  if (without_bom(text).size() != text.size()) text.erase(0, 3);
  return text;
}

namespace {

// The CSV of timeseries_to_csv, handed to `sink` in blocks of about 1 MiB.
void timeseries_csv_blocks(const TimeSeries& s, const ContentSink& sink) {
  fmt::memory_buffer out;
  fmt::format_to(std::back_inserter(out), "t,eta,z,zdot,omega,rpm,tension,p_e,mode,load{}\n",
                 s.cummins ? ",f_rad,f_pto" : "");
  for (std::size_t i = 0; i < s.size(); ++i) {
    fmt::format_to(std::back_inserter(out),
                   "{:.6f},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{},{:.9g}", s.t[i],
                   s.eta[i], s.z[i], s.zdot[i], s.omega[i], s.rpm[i], s.tension[i], s.power[i],
                   mode_name(s.mode[i]), s.load[i]);
    if (s.cummins) {  // docs/model.md §14
      fmt::format_to(std::back_inserter(out), ",{:.9g},{:.9g}", s.radiation_force[i],
                     s.pto_force[i]);
    }
    out.push_back('\n');
    if (out.size() >= (1u << 20)) {
      sink(std::string_view(out.data(), out.size()));
      out.clear();
    }
  }
  sink(std::string_view(out.data(), out.size()));
}

}  // namespace

std::string timeseries_to_csv(const TimeSeries& s) {
  std::string csv;
  timeseries_csv_blocks(s, [&](std::string_view block) { csv += block; });
  return csv;
}

void write_timeseries_csv(const std::string& path, const TimeSeries& s) {
  write_file_atomic(path, [&](const ContentSink& sink) { timeseries_csv_blocks(s, sink); });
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
