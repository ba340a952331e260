// docs/model.md §19.4: the responses whose extremes and fatigue a survival or site-loads study
// takes from a run: chain tension, shaft speed, shaft torque, buoy excursion and speed, on the
// run's output grid.
#pragma once

#include <array>
#include <cstddef>
#include <string_view>
#include <vector>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/run/simulate.hpp"

namespace wavebuoy {

enum class Response : std::size_t { tension, rpm, torque, excursion, speed };
inline constexpr std::size_t kResponses = 5;
inline constexpr std::array<Response, kResponses> all_responses{
    Response::tension, Response::rpm, Response::torque, Response::excursion, Response::speed};

// "tension_n", "rpm", "torque_nm", "excursion_m", "speed_m_s".
std::string_view response_name(Response r);

// The shaft torque the clutch transmits [N m]: (T - T0) / G with G = n GR / r (docs/model.md §4:
// the clutch's power (T - T0) z' = Q omega, omega = G z' while coupled; Q = 0 when the shaft runs
// free, T = T0). It is the torque the flywheel shaft and the clutches are designed for. 0 for a
// PTO without a shaft (pto.type linear or none).
double shaft_torque(const Config& config, double tension);

// The five responses on the run's output grid: T, RPM, Q, |z - z_eq|, |z'|.
struct ResponseSeries {
  std::vector<double> t;
  std::array<std::vector<double>, kResponses> x;
  [[nodiscard]] const std::vector<double>& operator[](Response r) const {
    return x[static_cast<std::size_t>(r)];
  }
};
ResponseSeries response_series(const Config& config, const TimeSeries& series, double z_eq);

// The streaming collector: a run's samples (RunOptions::sink) straight into the responses, without
// the time series' other columns (6 numbers a sample instead of 10 fields and a copy). finish()
// gives exactly response_series() of the recorded series.
class ResponseCollector final : public SampleSink {
 public:
  ResponseCollector(const Config& config, std::size_t expected_samples);
  void push(const Sample& s) override;
  // The responses, with the run's z_eq (Summary::z_equilibrium_m); the collector is then empty.
  ResponseSeries finish(double z_eq);

 private:
  const Config* config_;
  ResponseSeries r_;
};

// One run of `config` through a ResponseCollector.
ResponseSeries run_responses(const Config& config);

}  // namespace wavebuoy
