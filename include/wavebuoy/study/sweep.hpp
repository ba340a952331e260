// Parameter sweeps over any numeric configuration key: an N-D grid evaluated on all cores, rows
// in grid order and identical for any thread count, resumable after an interruption.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/run/simulate.hpp"
#include "wavebuoy/study/problem.hpp"

namespace wavebuoy {

// One varied key: "pto.inertia=0.05:0.5:0.01" (LO:HI:STEP, both ends included) or
// "pto.gear_ratio=1,2.2,3" (a list).
struct Axis {
  std::string key;
  std::vector<double> values;
  std::string spec;  // as given
};
Axis parse_axis(std::string_view spec);

// The full grid: row-major, the last axis varies fastest.
struct Grid {
  std::vector<Axis> axes;
  [[nodiscard]] std::size_t size() const;
  [[nodiscard]] std::vector<double> point(std::size_t index) const;
};

// The summary columns of a sweep row, in order (the scalar keys of `simulate --json`).
const std::vector<std::string>& sweep_summary_columns();
// One CSV row: the varied values, then the summary columns (shortest round-trip numbers).
std::string sweep_row(const std::vector<double>& x, const Summary& summary);
std::string sweep_header(const Grid& grid);

// How the cases of one sweep are shared between processes (MPI ranks, say): rank r computes every
// size-th case still to do, the root (rank 0) keeps the journal and writes the CSV and manifest,
// which are the same bytes as a single process writes. The library knows no MPI: the program
// implements this (apps/wavebuoy/mpi_transport.cpp). Only the calling thread calls it.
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
  // A non-root rank's finished row, or its failure, or its end, to the root.
  virtual void send_row(std::size_t index, const std::string& row) = 0;
  virtual void send_failure(int kind, const std::string& message) = 0;  // kind: see SweepFailure
  virtual void send_done() = 0;
  // Root: one message from another rank if one is waiting (non-blocking).
  struct Message {
    enum class Type { none, row, failure, done } type = Type::none;
    std::size_t index = 0;
    std::string text;  // the row, or the failure's message
    int kind = 0;
  };
  virtual Message poll() = 0;
};

// What a failure on another rank was (to rethrow it as the same type on the root).
enum class SweepFailure : int { config = 1, numerical = 2, io = 3, other = 4 };

struct SweepOptions {
  unsigned threads = 0;  // 0 = all cores
  std::string out;       // CSV path; its journal is out + ".partial", its manifest out + ".json"
  bool resume = false;
  // Called from the writing thread after each finished case (done, total, newly computed);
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
  nlohmann::json manifest;
};

// Runs the grid. Every finished case is appended to the journal (flushed), so an interrupted
// sweep (Ctrl-C, kill -9) continues with `resume` without recomputing or losing a row; the CSV
// and manifest are written atomically at the end and the journal removed. Throws ConfigError for
// a journal that belongs to another sweep, IoError for files.
SweepReport run_sweep(const Config& base, const Grid& grid, const SweepOptions& options);

}  // namespace wavebuoy
