// Files, at the bottom of the layers. Every output goes through write_file_atomic: a regular file
// (or a new one) is written to a temporary file "<path>.tmp.<pid>.<n>" in the same folder, then
// renamed, so a failed or interrupted run never leaves a half-written result; a device or FIFO
// (/dev/null, /dev/stdout, a named pipe) is written in place; a directory is refused. Nothing
// ever renames over something that is not a regular file.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace wavebuoy {

// Writes `content` to `path` as above, first removing the temporaries of `path` left by
// processes that no longer run. Throws IoError naming `path` (never a temporary) and the reason.
void write_file_atomic(const std::string& path, std::string_view content);
// The same for content made in blocks (bounded memory: a large CSV is never held whole):
// `produce` calls its sink with each block in order.
using ContentSink = std::function<void(std::string_view)>;
using ContentProducer = std::function<void(const ContentSink&)>;
void write_file_atomic(const std::string& path, const ContentProducer& produce);

// Whether write_file_atomic(path, ...) can succeed, checked without writing anything: not a
// directory, the folder exists and is writable (or the device/FIFO is writable). Throws IoError
// naming `path` and the reason.
void check_output_file(const std::string& path);

// Whether write_file_atomic writes `path` in place (a device, a FIFO, anything under /dev or
// /proc) rather than through a temporary and a rename. Throws IoError for a directory.
bool written_in_place(const std::string& path);

// The name of a new temporary of `path`: "<path>.tmp.<pid>.<n>" (unique in this process).
std::string temporary_name(const std::string& path);

// Removes the temporaries "<path>.tmp.<pid>.*" of processes that no longer run; with
// `all_others`, those of every other process (for a caller that holds the path's OutputLock).
// Returns how many were removed. Never throws.
std::size_t remove_stale_temporaries(const std::string& path, bool all_others = false);

// An exclusive lock on an output that several steps write (a sweep's journal, CSV and manifest):
// the file "<path>.lock" holding the owner's pid, locked with flock for the lock's lifetime and
// removed when released. The kernel drops the lock of a killed process, so a stale lock file
// never blocks. Throws IoError "'<path>' is being written by another wavebuoy process (pid N)".
class OutputLock {
 public:
  explicit OutputLock(const std::string& path);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;
  [[nodiscard]] const std::string& lock_path() const { return lock_path_; }

 private:
  std::string path_, lock_path_;
  int fd_ = -1;
};

// A simple CSV text (no quoting, as wavebuoy writes it) as rows of cells; empty lines skipped.
std::vector<std::vector<std::string>> csv_rows(std::string_view csv);

// Reads a whole text file. Throws IoError.
std::string read_file(const std::string& path);

// The largest data file a user may give (read_text_input): 256 MiB. (A day of a 100 Hz
// elevation record is about 170 MB; the largest file in tests/data is a few MB.)
inline constexpr std::size_t kMaxTextInputBytes = std::size_t{256} << 20;

// Reads a whole input file given by the user (every reader of data files goes through it): a
// leading UTF-8 byte-order mark is dropped; a path that is a directory, missing or unreadable is
// bad input (ConfigError "LABEL PATH: is a directory" / "LABEL PATH: cannot read: REASON"), where
// `label` names where the path was given (an option or a configuration key; may be empty). A file
// larger than kMaxTextInputBytes is bad input too (read up to the budget only).
std::string read_text_input(const std::string& path, const std::string& label = "");

// The cells of one line of a data CSV (the bench's tension record, the chain drive's load table):
// split at every comma, each trimmed of blanks and of one pair of enclosing double quotes. The
// views point into `line` (a cell's column is its data() - line.data() + 1).
std::vector<std::string_view> split_csv_cells(std::string_view line);

// `text` without a leading UTF-8 byte-order mark.
std::string_view without_bom(std::string_view text);

// One data row of a two-column data CSV (read_csv_column_pair): its line, the two values and
// their columns (1-based, for the caller's own checks).
struct CsvPairRow {
  int line = 0;
  double x = 0.0, y = 0.0;
  int column_x = 1, column_y = 1;
};
// Where read_csv_column_pair stopped: the last line read and the last data row's line.
struct CsvPairEnd {
  int line = 0, last_row_line = 0;
};
// A data CSV (the bench's tension record, the chain drive's load table) with a header naming the
// columns `x` and `y` among others; blank (whitespace-only) lines skipped; every row with the
// header's cells; both values finite numbers; x strictly increasing (`x_order`: the message's
// words after "x = V is not ", e.g. "after the previous sample"). Calls `row` for every data row
// (which may throw its own checks). Bad input is ConfigError(origin:line:column, key, ...),
// including an empty file ("empty file: expected a header 'x,y'").
CsvPairEnd read_csv_column_pair(std::string_view text, const std::string& origin,
                                const std::string& key, const char* x, const char* y,
                                const char* x_order,
                                const std::function<void(const CsvPairRow&)>& row);

}  // namespace wavebuoy
