// The subcommands of the wavebuoy program, one registration function each (cmd_*.cpp).
// A command's callback runs the library and writes results; errors propagate as exceptions to
// main(), which turns them into one message and an exit code.
#pragma once

#include <CLI/CLI.hpp>

namespace wavebuoy::cli {

void add_simulate_command(CLI::App& app);    // cmd_simulate.cpp
void add_config_command(CLI::App& app);      // cmd_simulate.cpp
void add_bench_command(CLI::App& app);       // cmd_bench.cpp
void add_calibrate_commands(CLI::App& app);  // cmd_calibrate.cpp: calibrate, validate
void add_sweep_command(CLI::App& app);       // cmd_sweep.cpp
void add_optimize_command(CLI::App& app);    // cmd_optimize.cpp
void add_pareto_command(CLI::App& app);      // cmd_optimize.cpp
void add_study_command(CLI::App& app);       // cmd_study.cpp
void add_matrix_commands(CLI::App& app);     // cmd_matrix.cpp: matrix, aep
void add_hydro_command(CLI::App& app);       // cmd_hydro.cpp
void add_hull_command(CLI::App& app);        // cmd_hull.cpp
void add_report_command(CLI::App& app);      // cmd_report.cpp
void add_contour_command(CLI::App& app);     // cmd_contour.cpp
void add_extremes_command(CLI::App& app);    // cmd_extremes.cpp
void add_loads_command(CLI::App& app);       // cmd_loads.cpp
void add_survival_commands(CLI::App& app);   // cmd_survival.cpp: survival (and loads --ndbc)

}  // namespace wavebuoy::cli
