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

#include "wavebuoy/config.hpp"
#include "wavebuoy/simulate.hpp"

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

// A problem in the sense of pagmo's user-defined problems: the design variables are config keys,
// fitness(x) is the simulated summary's mean electrical power (negated: minimisation), bounds()
// come from the grid or are given. Sweeps, grids and optimizers all evaluate this type.
class SimulationProblem {
 public:
  SimulationProblem(Config base, std::vector<std::string> keys, std::vector<double> lower = {},
                    std::vector<double> upper = {});
  [[nodiscard]] std::pair<std::vector<double>, std::vector<double>> bounds() const;
  [[nodiscard]] std::vector<double> fitness(const std::vector<double>& x) const;
  [[nodiscard]] Config configure(const std::vector<double>& x) const;
  [[nodiscard]] Summary evaluate(const std::vector<double>& x) const;
  [[nodiscard]] const std::vector<std::string>& keys() const { return keys_; }
  [[nodiscard]] const Config& base() const { return base_; }

 private:
  Config base_;
  std::vector<std::string> keys_;
  std::vector<double> lower_, upper_;
};

// The summary columns of a sweep row, in order (the scalar keys of `simulate --json`).
const std::vector<std::string>& sweep_summary_columns();
// One CSV row: the varied values, then the summary columns (shortest round-trip numbers).
std::string sweep_row(const std::vector<double>& x, const Summary& summary, const Config& config);
std::string sweep_header(const Grid& grid);

struct SweepOptions {
  unsigned threads = 0;  // 0 = all cores
  std::string out;       // CSV path; its journal is out + ".partial", its manifest out + ".json"
  bool resume = false;
  // Called from the writing thread after each finished case (done, total, newly computed);
  // returning false stops the sweep cleanly (the journal keeps every finished case).
  std::function<bool(std::size_t, std::size_t, std::size_t)> progress;
};

struct SweepReport {
  std::size_t cases = 0;
  std::size_t computed = 0;  // this run (the rest came from the journal)
  double wall_s = 0.0;
  bool already_complete = false;
  bool interrupted = false;  // stopped by the progress callback: no CSV yet, resume later
  nlohmann::json manifest;
};

// Runs the grid. Every finished case is appended to the journal (flushed), so an interrupted
// sweep (Ctrl-C, kill -9) continues with `resume` without recomputing or losing a row; the CSV
// and manifest are written atomically at the end and the journal removed. Throws ConfigError for
// a journal that belongs to another sweep, IoError for files.
SweepReport run_sweep(const Config& base, const Grid& grid, const SweepOptions& options);

}  // namespace wavebuoy
