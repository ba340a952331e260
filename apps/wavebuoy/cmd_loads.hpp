// The series mode of `wavebuoy loads` (cmd_loads.cpp), for the commands that call it around
// (the site mode `loads --ndbc`, survival): its options, its computation and its JSON.
#pragma once

#include <CLI/CLI.hpp>

#include <cstddef>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "wavebuoy/stats/fatigue.hpp"

namespace wavebuoy::cli {

struct LoadsSeriesOptions {
  std::string series, column;
  double m = std::numeric_limits<double>::quiet_NaN();  // the S-N slope (required)
  std::size_t bins = 100;
  double data_length_s = std::numeric_limits<double>::quiet_NaN();
  double equivalent_frequency_hz = 1.0;
  double sn_k = std::numeric_limits<double>::quiet_NaN();  // N(S) = k S^-m; NaN: no Miner sum
};

struct LoadsSeriesResult {
  std::size_t samples = 0;
  double del = 0.0, cycle_count = 0.0, max_range = 0.0, miner = 0.0;
  std::vector<stats::Cycle> cycles;
};

// --series, --column, --m, --bins, --data-length, --equivalent-frequency, --sn-k into `g`.
void add_loads_series_options(CLI::Option_group& g, LoadsSeriesOptions& o);
// Reads the column and computes (ConfigError for bad input, as the library's).
LoadsSeriesResult loads_of_series(const LoadsSeriesOptions& o);
nlohmann::json loads_series_json(const LoadsSeriesOptions& o, const LoadsSeriesResult& r);

}  // namespace wavebuoy::cli
