// Inputs of the loads-statistics commands (contour, extremes, loads): a time series column of a
// CSV file (gzip accepted), located errors for its non-finite values.
#pragma once

#include <string>
#include <vector>

namespace wavebuoy::cli {

struct Series {
  std::vector<double> t, x;
};

// The columns `time_column` and `column` of the CSV `path` (read_text_input_gz, header names;
// `wavebuoy simulate --timeseries` writes t,eta,z,zdot,omega,rpm,tension,p_e,mode,load). A
// missing or non-finite value is bad input naming its file:line:column (`flag` names the option).
Series read_series(const std::string& path, const std::string& column,
                   const std::string& time_column, const std::string& flag);

// The column `column` alone (no time), same checks.
std::vector<double> read_series_column(const std::string& path, const std::string& column,
                                       const std::string& flag);

}  // namespace wavebuoy::cli
