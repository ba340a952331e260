// The files of a sweep (one sink): journal, CSV and manifest, tied to one sweep by a fingerprint.
#include "wavebuoy/study/sweep_files.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/io/files.hpp"

namespace wavebuoy {

namespace {

// FNV-1a: a stable fingerprint of what a journal belongs to.
std::string fnv1a(std::string_view text) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return fmt::format("{:016x}", h);
}

// One line of numbers "v1,v2,...\n" (exactly `width` finite numbers) into `out`; false if not.
bool parse_numbers(std::string_view line, std::size_t width, double* out) {
  std::size_t k = 0, pos = 0;
  while (pos <= line.size()) {
    std::size_t end = line.find(',', pos);
    if (end == std::string_view::npos) end = line.size();
    if (k == width) return false;
    const char* first = line.data() + pos;
    const char* last = line.data() + end;
    const auto [p, ec] = std::from_chars(first, last, out[k]);
    if (ec != std::errc() || p != last || first == last || !std::isfinite(out[k])) return false;
    ++k;
    pos = end + 1;
  }
  return k == width;
}

// The rows of a sweep text (journal lines "index,row" or CSV lines "row") into the table.
// `with_index`: journal lines; else row i of the CSV is case i. Returns the rows read.
void read_rows(const std::string& text, std::size_t start, int first_line, bool with_index,
               const std::string& origin, const Grid& grid, SweepTable& table,
               std::vector<bool>& done) {
  std::size_t pos = start, next_row = 0;
  int line_no = first_line;
  std::vector<double> cells(table.width() + 1);
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) {
      if (with_index) break;  // a row cut by the interruption: computed again
      throw ConfigError(SourceLocation{origin, line_no, 1}, "", "the last line is not complete");
    }
    const std::string_view line(text.data() + pos, nl - pos);
    pos = nl + 1;
    const std::size_t n = table.width() + (with_index ? 1 : 0);
    std::size_t index = next_row++;
    bool ok = parse_numbers(line, n, cells.data());
    if (ok && with_index) {
      ok = cells[0] >= 0.0 && cells[0] < static_cast<double>(table.rows) &&
           cells[0] == std::floor(cells[0]);
      index = ok ? static_cast<std::size_t>(cells[0]) : 0;
    }
    const double* row = cells.data() + (with_index ? 1 : 0);
    if (ok && index < table.rows) {
      const std::vector<double> x = grid.point(index);
      for (std::size_t k = 0; k < x.size() && ok; ++k) ok = row[k] == x[k];
    } else {
      ok = false;
    }
    if (!ok) {
      throw ConfigError(SourceLocation{origin, line_no, 1}, "",
                        fmt::format("corrupt {} line (expected {} numbers matching the grid): {}",
                                    with_index ? "journal" : "sweep", n, std::string(line)));
    }
    std::copy(row, row + table.width(), table.row(index).begin());
    done[index] = true;
    ++line_no;
  }
}

}  // namespace

namespace {

SweepTable empty_table(const Grid& grid, const CaseEvaluator* evaluator) {
  return evaluator ? SweepTable(grid, 0, evaluator->columns) : SweepTable(grid, 0);
}

}  // namespace

std::string sweep_fingerprint(const Grid& grid, const Config& base,
                              const CaseEvaluator* evaluator) {
  std::string what = sweep_csv_header(empty_table(grid, evaluator)) + config_to_json(base).dump();
  if (evaluator) what += "\n" + evaluator->identity;
  for (const auto& a : grid.axes) {
    what += '\n';
    what += a.key;
    for (double v : a.values) {
      what += ',';
      fmt::format_to(std::back_inserter(what), "{}", v);
    }
  }
  return fnv1a(what);
}

SweepFiles::SweepFiles(std::string out, const Grid& grid, const Config& base,
                       const CaseEvaluator* evaluator)
    : out_(std::move(out)),
      journal_(out_ + ".partial"),
      manifest_path_(out_ + ".json"),
      grid_(grid) {
  header_ = sweep_csv_header(empty_table(grid, evaluator));
  print_ = sweep_fingerprint(grid, base, evaluator);
  magic_ = "# wavebuoy sweep journal " + print_ + "\n";
}

SweepFiles::~SweepFiles() {
  close();
}

void SweepFiles::close() {
  if (jf_ != nullptr) std::fclose(jf_);
  jf_ = nullptr;
}

namespace {

// A journal or CSV as the sweep wrote it: a UTF-8 BOM dropped and CRLF line ends made LF (an
// editor or a Windows copy adds them; the content is the same sweep's).
std::string as_written(std::string text) {
  text = std::string(without_bom(text));
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\r' && i + 1 < text.size() && text[i + 1] == '\n') continue;
    out += text[i];
  }
  return out;
}

}  // namespace

SweepFiles::Resumed SweepFiles::open(bool resume, SweepTable& table) {
  namespace fs = std::filesystem;
  if (!lock_) {
    lock_.emplace(out_);
    // Holding the lock, no other process writes these files: every other temporary is stale.
    for (const std::string* p : {&out_, &journal_, &manifest_path_}) {
      remove_stale_temporaries(*p, true);
    }
  }
  Resumed r;
  r.done.assign(table.rows, false);
  if (resume) {
    if (!fs::exists(journal_) && fs::exists(out_) && fs::exists(manifest_path_)) {
      const nlohmann::json m = nlohmann::json::parse(read_file(manifest_path_), nullptr, false);
      if (!m.is_discarded() && m.value("fingerprint", "") == print_) {
        const std::string csv = as_written(read_file(out_));
        if (csv.compare(0, header_.size(), header_) != 0) {
          throw ConfigError(SourceLocation{out_, 1, 1}, "",
                            "this CSV does not have the sweep's columns: delete it or run "
                            "without resume");
        }
        read_rows(csv, header_.size(), 2, false, out_, grid_, table, r.done);
        for (std::size_t i = 0; i < table.rows; ++i) {
          if (!r.done[i]) {
            throw ConfigError(SourceLocation{out_}, "",
                              fmt::format("the finished sweep's CSV lacks case {}", i));
          }
        }
        r.complete = true;
        r.manifest = m;
        return r;
      }
    }
    if (fs::exists(journal_)) {
      const std::string text = as_written(read_file(journal_));
      if (text.compare(0, magic_.size(), magic_) != 0 ||
          text.compare(magic_.size(), header_.size(), header_) != 0) {
        throw ConfigError(SourceLocation{journal_}, "",
                          "this journal belongs to another sweep (other grid, keys or base "
                          "configuration): delete it or run without resume");
      }
      read_rows(text, magic_.size() + header_.size(), 3, true, journal_, grid_, table, r.done);
    }
  }
  std::string text = magic_ + header_;
  for (std::size_t i = 0; i < table.rows; ++i) {
    if (r.done[i]) text += std::to_string(i) + "," + sweep_csv_row(table.row(i));
  }
  write_file_atomic(journal_, text);
  jf_ = std::fopen(journal_.c_str(), "ab");
  if (jf_ == nullptr) {
    throw IoError(fmt::format("cannot append to '{}': {}", journal_, std::strerror(errno)));
  }
  return r;
}

void SweepFiles::append(std::size_t index, std::span<const double> row) {
  const std::string line = std::to_string(index) + "," + sweep_csv_row(row);
  if (jf_ == nullptr || std::fwrite(line.data(), 1, line.size(), jf_) != line.size()) {
    throw IoError(fmt::format("cannot append to '{}': {}", journal_,
                              jf_ == nullptr ? "the journal is closed" : std::strerror(errno)));
  }
}

void SweepFiles::flush() {
  if (jf_ != nullptr && std::fflush(jf_) != 0) {
    throw IoError(fmt::format("cannot append to '{}': {}", journal_, std::strerror(errno)));
  }
}

void SweepFiles::finish(const SweepTable& table, const nlohmann::json& manifest) {
  flush();
  close();
  write_file_atomic(out_, sweep_csv(table));
  write_file_atomic(manifest_path_, manifest.dump(2) + "\n");
  std::filesystem::remove(journal_);
}

}  // namespace wavebuoy
