// One run of the buoy model (docs/model.md §5) and its outputs (docs/model.md §6, §9).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/control/controller.hpp"
#include "wavebuoy/model/types.hpp"
#include "wavebuoy/model/waves.hpp"
#include "wavebuoy/run/summary.hpp"

namespace wavebuoy {

// docs/model.md §9: the physical bounds of the configuration's regular wave.
PhysicalBounds regular_wave_bounds(const Config& config);

// A streaming consumer of a run's samples on the output grid (docs/model.md §19.4): given in
// RunOptions::sink, the samples go to it instead of into the time series, so that a long run's
// statistics need not hold the whole series (run/responses.hpp's ResponseCollector).
class SampleSink {
 public:
  virtual ~SampleSink() = default;
  virtual void push(const Sample& s) = 0;
};

// Time series of docs/model.md §6 on the output grid.
struct TimeSeries {
  std::vector<double> t, eta, z, zdot, omega, rpm, tension, power, load;
  std::vector<Mode> mode;
  // docs/model.md §14: a run of the Cummins dynamics also records F_mem and the linear PTO's force
  // (CSV columns f_rad, f_pto after the others).
  bool cummins = false;
  std::vector<double> radiation_force, pto_force;
  static constexpr std::size_t bytes_per_sample = 9 * sizeof(double) + sizeof(Mode);
  // With the two columns of the Cummins dynamics.
  [[nodiscard]] std::size_t sample_bytes() const {
    return bytes_per_sample + (cummins ? 2 * sizeof(double) : 0);
  }
  // The most a recorded time series may take (2 GiB): a run that would need more is refused
  // before it starts (ConfigError naming sim.output_dt, or sim.dt when that is the interval).
  static constexpr double memory_budget_bytes = 2.0 * 1024 * 1024 * 1024;
  [[nodiscard]] std::size_t size() const { return t.size(); }
  // Not null: push() hands each sample to it and keeps nothing (RunOptions::sink).
  SampleSink* sink = nullptr;
  void reserve(std::size_t n);
  void push(const Sample& s);
};

struct RunOptions {
  bool record_timeseries = false;
  // Not null: the samples of the output grid go to it (not owned), and Result::series stays
  // empty.
  SampleSink* sink = nullptr;
  // docs/model.md §17.3: a user-defined controller of the linear PTO (not owned; nullptr: the
  // configuration's control.policy). It runs every control.dt (0: sim.dt) and needs pto.type =
  // "linear" with control.policy at its default and pto.damping = pto.stiffness = 0.
  control::Controller* controller = nullptr;
};

struct Result {
  Summary summary;
  TimeSeries series;
};

// Runs the configuration (which must be valid: use ConfigBuilder). Throws NumericalError.
Result simulate(const Config& config, const RunOptions& options = {});
// Same, with the configuration's sea already loaded (a study's SeaCache, run/inputs.hpp).
Result simulate(const Config& config, const Sea& sea, const RunOptions& options = {});

}  // namespace wavebuoy
