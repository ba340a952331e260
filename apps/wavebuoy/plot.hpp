// Figures of a run, drawn by gnuplot (pngcairo or svg terminal, chosen by the file extension).
#pragma once

#include <string>

#include "wavebuoy/simulate.hpp"

namespace wavebuoy::cli {

// A buoy run: wave elevation and buoy height, shaft RPM, cable tension, electrical power.
void plot_simulation(const TimeSeries& series, const std::string& path, const std::string& title);
// A bench run (the analogue of the paper's Figure 5): shaft RPM and platform position over the
// last `cycles` platform cycles, with the load state.
void plot_bench(const TimeSeries& series, double frequency_hz, int cycles, const std::string& path,
                const std::string& title);

}  // namespace wavebuoy::cli
