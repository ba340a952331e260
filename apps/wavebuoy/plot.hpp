// Figures of a run, drawn by gnuplot (pngcairo or svg terminal, chosen by the file extension).
#pragma once

#include <string>
#include <vector>

#include "wavebuoy/run/simulate.hpp"
#include "wavebuoy/study/sweep.hpp"

namespace wavebuoy::cli {

// Draws `data` (whitespace-separated columns) with the gnuplot commands `script_body`, which read
// the data file as DATA, into `path` (.png or .svg, 1200x900). The image goes to `path` through
// write_file_atomic only when gnuplot succeeded. Throws ConfigError for a bad extension, IoError
// otherwise.
void run_gnuplot(const std::string& data, const std::string& script_body, const std::string& path);
// A string as a gnuplot single-quoted literal.
std::string gnuplot_quote(const std::string& s);
// A string as a gnuplot double-quoted literal, newlines kept (multi-line titles).
std::string gnuplot_text(const std::string& s);

// A buoy run: wave elevation and buoy height, shaft RPM, cable tension, electrical power.
void plot_simulation(const TimeSeries& series, const std::string& path, const std::string& title);
// A bench run (the analogue of the paper's Figure 5): shaft RPM and platform position over the
// last `cycles` platform cycles, with the load state.
void plot_bench(const TimeSeries& series, double frequency_hz, int cycles, const std::string& path,
                const std::string& title);

// A sweep (`wavebuoy sweep --plot`), drawn from the text of its CSV (header + rows).
struct SweepPlot {
  std::vector<std::string> axes;         // the varied keys, 1 or 2, in grid order
  std::vector<std::string> axis_labels;  // with units, one per axis
  std::vector<std::string> y;            // summary columns, one panel each
  std::vector<std::string> y_labels;     // with units, one per y
  bool heatmap = false;                  // 2-D: colour map instead of one curve per 2nd value
  std::string title;                     // may have several lines
};
// 1-D: each y against the varied key. 2-D: one curve per value of the second key over the first
// (or a heat map: first key across, second key up, y as colour). Throws ConfigError for a column
// the CSV does not have, IoError if gnuplot fails.
void plot_sweep(const SweepTable& table, const SweepPlot& plot, const std::string& path);

}  // namespace wavebuoy::cli
