// Parameter sweeps over any numeric configuration key: an N-D grid evaluated on all cores by the
// evaluation engine, returned as a table of numbers (rows in grid order, identical for any thread
// count), optionally kept in files (journal, CSV, manifest: sweep_files.hpp) so that an
// interrupted sweep resumes.
#pragma once

#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/run/summary.hpp"

namespace wavebuoy {

// One varied key: "pto.inertia=0.05:0.5:0.01" (LO:HI:STEP, both ends included) or
// "pto.gear_ratio=1,2.2,3" (a list).
struct Axis {
  std::string key;
  std::vector<double> values;
  std::string spec;  // as given
  // LO, LO + STEP, ..., HI (HI - LO a whole number of steps; decimal-friendly values: 0.05 + 7 *
  // 0.01 gives 0.12). Throws ConfigError at `spec` otherwise.
  static Axis range(std::string key, double lo, double hi, double step, std::string spec = {});
};
// `label` names where the spec came from in error messages (the program passes "--vary").
Axis parse_axis(std::string_view spec, std::string_view label = "vary");

// The full grid: row-major, the last axis varies fastest.
// Bounded memory: the most cases of a sweep, a matrix's runs or a grid search (their table
// holds about 30 numbers a case: at most 2.4 GB).
inline constexpr double kMaxGridCases = 1e7;

struct Grid {
  std::vector<Axis> axes;
  // The number of cases; ConfigError above kMaxGridCases.
  [[nodiscard]] std::size_t size() const;
  [[nodiscard]] std::vector<double> point(std::size_t index) const;
  [[nodiscard]] std::vector<std::string> keys() const;
};

// The summary columns of a sweep row, in order (the column fields of summary_outputs()).
const std::vector<std::string>& sweep_summary_columns();
// The summary columns' values of one run.
std::vector<double> sweep_values(const Summary& summary);

// A sweep's results as numbers: per row (grid order), the varied keys' values, then the summary
// columns.
struct SweepTable {
  std::vector<std::string> keys;     // the varied keys
  std::vector<std::string> columns;  // sweep_summary_columns()
  std::size_t rows = 0;
  std::vector<double> cells;  // row-major, width() per row

  SweepTable() = default;
  SweepTable(const Grid& grid, std::size_t rows);
  // With other columns than the run summary's (a CaseEvaluator's).
  SweepTable(const Grid& grid, std::size_t rows, std::vector<std::string> columns);
  [[nodiscard]] std::size_t width() const { return keys.size() + columns.size(); }
  [[nodiscard]] std::span<const double> row(std::size_t i) const;
  [[nodiscard]] std::span<double> row(std::size_t i);
  // A column (a varied key or a summary column) by name; throws std::out_of_range if unknown.
  [[nodiscard]] std::size_t column_index(std::string_view name) const;
  [[nodiscard]] std::vector<double> column(std::string_view name) const;
  [[nodiscard]] double at(std::size_t row, std::string_view name) const;
};

// The sweep CSV: a header with the keys and columns, then one row per line (shortest round-trip
// numbers), as `wavebuoy sweep` writes it.
std::string sweep_csv_header(const SweepTable& table);
std::string sweep_csv_row(std::span<const double> row);
std::string sweep_csv(const SweepTable& table);

// How the cases of one sweep are shared between processes (MPI ranks, say): rank r computes every
// size-th case still to do, the root (rank 0) keeps the journal and writes the CSV and manifest,
// which are the same bytes as a single process writes. Rows travel as numbers: the summary
// columns of a case. The library knows no MPI: the program implements this
// (apps/wavebuoy/mpi_transport.cpp). Only the calling thread calls it.
class SweepTransport {
 public:
  virtual ~SweepTransport() = default;
  [[nodiscard]] virtual int rank() const = 0;
  [[nodiscard]] virtual int size() const = 0;
  // Ranks on this machine (for the default thread count).
  [[nodiscard]] virtual int local_size() const = 0;
  // Root -> all: the case indices still to compute; `ok` false means the root failed before
  // the cases could be shared (the others then stop too).
  virtual void broadcast(std::vector<std::size_t>& todo, bool& ok) = 0;
  // A non-root rank's finished case (its summary columns), or its failure, or its end, to the
  // root.
  virtual void send_row(std::size_t index, std::span<const double> values) = 0;
  virtual void send_failure(int kind, const std::string& message) = 0;  // kind: see SweepFailure
  virtual void send_done() = 0;
  // Root: one message from another rank if one is waiting (non-blocking).
  struct Message {
    enum class Type { none, row, failure, done } type = Type::none;
    std::size_t index = 0;
    std::vector<double> values;  // a row's summary columns
    std::string text;            // a failure's message
    int kind = 0;
  };
  virtual Message poll() = 0;
};

// What a failure on another rank was (to rethrow it as the same type on the root).
enum class SweepFailure : int { config = 1, numerical = 2, io = 3, other = 4, interrupted = 5 };

// A study whose cases are not run summaries (survival.hpp: the short-term extremes of a run's
// responses): the grid's axes are then the caller's (they need not be configuration keys, and the
// caller validates the cases), each row is `columns`, computed by `evaluate` from the case's grid
// point on a worker thread (deterministic, thread-safe). `identity` is what else the rows depend
// on (the cases' sea states, the statistics' options): it enters the files' fingerprint, so a
// journal of another study is refused.
struct CaseEvaluator {
  std::vector<std::string> columns;
  std::function<std::vector<double>(const std::vector<double>& point)> evaluate;
  std::string identity;
};

struct SweepOptions {
  // nullptr: each case is the base configuration with the grid's keys set, its row the run
  // summary's columns.
  const CaseEvaluator* evaluator = nullptr;
  unsigned threads = 0;  // 0 = all cores
  // CSV path; its journal is out + ".partial", its manifest out + ".json". Empty: no files (the
  // results are only returned).
  std::string out;
  bool resume = false;
  // Called from the calling thread after each finished case (done, total, newly computed);
  // returning false stops the sweep cleanly (the journal keeps every finished case).
  std::function<bool(std::size_t, std::size_t, std::size_t)> progress;
  // Several processes share the sweep (nullptr: this process does all of it).
  SweepTransport* transport = nullptr;
};

struct SweepReport {
  std::size_t cases = 0;
  std::size_t computed = 0;  // this run (the rest came from the journal)
  double wall_s = 0.0;
  bool already_complete = false;
  bool interrupted = false;  // stopped by the progress callback: no CSV yet, resume later
  bool root = true;          // false on the other ranks of a shared sweep (they write nothing)
  unsigned threads = 0;      // threads of this process
  nlohmann::json manifest;
  SweepTable table;  // every row (the root only; empty if interrupted)
};

// Runs the grid. With an output file, every finished case is appended to the journal (flushed),
// so an interrupted sweep (Ctrl-C, kill -9) continues with `resume` without recomputing or
// losing a row; the CSV and manifest are written atomically at the end and the journal removed.
// Throws ConfigError for a case that is not a valid configuration or a journal that belongs to
// another sweep, IoError for files.
SweepReport run_sweep(const Config& base, const Grid& grid, const SweepOptions& options);

}  // namespace wavebuoy
