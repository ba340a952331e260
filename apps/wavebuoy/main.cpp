// wavebuoy command-line program: parses, calls the library, writes results. Every error is caught
// here once and turned into one message and an exit code (2 bad input, 3 numerical failure,
// 4 file error, 130 interrupted, 1 anything else).
#include <CLI/CLI.hpp>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <new>
#include <string>

#include "commands.hpp"
#include "mpi_transport.hpp"
#include "wavebuoy/errors.hpp"
#include "wavebuoy/model/simd.hpp"
#include "wavebuoy/version.hpp"

namespace {

enum ExitCode : int {
  ok = 0,
  failure = 1,
  bad_input = 2,
  numerical = 3,
  file_error = 4,
  interrupted = 130
};

int fail(int code, const std::string& message) {
  std::cout.flush();
  // Under mpirun, rank 0 speaks for every rank and then stops them all.
  if (wavebuoy::cli::mpi_rank() != 0) {
    wavebuoy::cli::mpi_finalize();
    return code;
  }
  std::cerr << "wavebuoy: error: " << message << '\n';
  // Bad input is found by every rank alike, before any case runs: all stop cleanly. Anything
  // else may leave other ranks computing: stop them.
  if (wavebuoy::cli::mpi_active() && code != bad_input) wavebuoy::cli::mpi_abort(code);
  wavebuoy::cli::mpi_finalize();
  return code;
}

// Everything a command printed has reached standard output: std::cout and the C stdout (which
// fmt::print writes to) flushed, and neither saw a write error. Throws IoError otherwise, so that
// a full disk or a closed pipe is exit 4, not a silent exit 0.
void finish_stdout() {
  errno = 0;
  std::cout.flush();
  const bool cout_failed = std::cout.fail();
  int err = errno;
  if (std::fflush(stdout) != 0) err = errno;
  if (cout_failed || std::ferror(stdout) != 0) {
    std::clearerr(stdout);
    std::cout.clear();
    throw wavebuoy::IoError(std::string("cannot write to standard output: ") +
                            (err != 0 ? std::strerror(err) : "write error"));
  }
}

}  // namespace

int main(int argc, char** argv) {
  // A closed pipe on standard output is a write error (EPIPE), reported as exit 4 by
  // finish_stdout, not a death by SIGPIPE (rc 141) that says nothing.
  std::signal(SIGPIPE, SIG_IGN);
  CLI::App app{
      "wavebuoy: wave power buoy with a mechanical power take-off (clutch, flywheel, "
      "generator): simulation and design"};
  app.set_version_flag("--version", std::string("wavebuoy ") + wavebuoy::version_string);
  app.require_subcommand(1);
  wavebuoy::cli::add_simulate_command(app);
  wavebuoy::cli::add_config_command(app);
  wavebuoy::cli::add_bench_command(app);
  wavebuoy::cli::add_calibrate_commands(app);
  wavebuoy::cli::add_sweep_command(app);
  wavebuoy::cli::add_optimize_command(app);
  wavebuoy::cli::add_pareto_command(app);
  wavebuoy::cli::add_study_command(app);
  wavebuoy::cli::add_matrix_commands(app);
  wavebuoy::cli::add_hydro_command(app);
  wavebuoy::cli::add_hull_command(app);
  wavebuoy::cli::add_report_command(app);
  wavebuoy::cli::add_contour_command(app);
  wavebuoy::cli::add_extremes_command(app);
  wavebuoy::cli::add_loads_command(app);
  wavebuoy::cli::add_survival_commands(app);
  try {
    try {
      // The environment's choices first: a bad WAVEBUOY_SIMD is refused before any command
      // runs (it failed inside the first batch, with a sweep's journal half-written).
      (void)wavebuoy::simd_from_environment();
      app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
      app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
      app.exit(e);
    } catch (const CLI::CallForVersion& e) {
      app.exit(e);
    }
    finish_stdout();
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return bad_input;
  } catch (const wavebuoy::ConfigError& e) {
    return fail(bad_input, e.what());
  } catch (const wavebuoy::NumericalError& e) {
    return fail(numerical, e.what());
  } catch (const wavebuoy::IoError& e) {
    return fail(file_error, e.what());
  } catch (const wavebuoy::Interrupted& e) {
    return fail(interrupted, e.what());
  } catch (const std::bad_alloc&) {
    // Exit 1, not 2 or 3: the machine ran out of memory, which says nothing about the input (the
    // inputs that would need too much, like a too fine time series, are refused up front).
    return fail(failure,
                "out of memory: the run needs more memory than this machine can give it (try "
                "fewer threads, a shorter run or a coarser --output-dt)");
  } catch (const std::exception& e) {
    return fail(failure, e.what());
  }
  wavebuoy::cli::mpi_finalize();
  return ok;
}
