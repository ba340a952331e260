// Run output as files: the time series as CSV (and, from files.hpp, the atomic writer, the CSV
// splitter and the file reader).
#pragma once

#include <string>

#include "wavebuoy/io/files.hpp"
#include "wavebuoy/run/simulate.hpp"

namespace wavebuoy {

// docs/model.md §6 time series as CSV: t,eta,z,zdot,omega,rpm,tension,p_e,mode,load.
std::string timeseries_to_csv(const TimeSeries& series);
// The same CSV written to `path` (write_file_atomic) in blocks, never held whole in memory.
void write_timeseries_csv(const std::string& path, const TimeSeries& series);

}  // namespace wavebuoy
