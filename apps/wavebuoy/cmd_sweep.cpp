// `wavebuoy sweep`: an N-D grid over any numeric config keys, on all cores, resumable.
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "commands.hpp"
#include "wavebuoy/sweep.hpp"

namespace wavebuoy::cli {

namespace {

struct SweepCommandOptions {
  ConfigOptions config;
  std::vector<std::string> vary;
  std::string out = "sweep.csv";
  unsigned threads = 0;
  bool resume = false;
};

// A progress bar with rate and ETA on a terminal; nothing when stderr is not a TTY.
class ProgressBar {
 public:
  ProgressBar() : tty_(::isatty(2) != 0), start_(std::chrono::steady_clock::now()) {}
  bool operator()(std::size_t done, std::size_t total, std::size_t computed) {
    if (!tty_) return true;
    const auto now = std::chrono::steady_clock::now();
    if (done != total && now - last_ < std::chrono::milliseconds(100)) return true;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0.0 ? static_cast<double>(computed) / elapsed : 0.0;
    const double eta = rate > 0.0 ? static_cast<double>(total - done) / rate : 0.0;
    constexpr int width = 30;
    const int filled = static_cast<int>(width * static_cast<double>(done) /
                                        static_cast<double>(std::max<std::size_t>(1, total)));
    std::fprintf(stderr, "\r[%s%s] %5.1f %% %zu/%zu cases, %.0f cases/s, ETA %.0f s ",
                 std::string(static_cast<std::size_t>(filled), '#').c_str(),
                 std::string(static_cast<std::size_t>(width - filled), '.').c_str(),
                 100.0 * static_cast<double>(done) / static_cast<double>(total), done, total, rate,
                 eta);
    if (done == total) std::fprintf(stderr, "\n");
    std::fflush(stderr);
    return true;
  }

 private:
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_{};
};

void run_sweep_command(const SweepCommandOptions& o) {
  Grid grid;
  for (const auto& spec : o.vary) grid.axes.push_back(parse_axis(spec));
  const Config base = o.config.build();
  SweepOptions options;
  options.out = o.out;
  options.threads = o.threads;
  options.resume = o.resume;
  auto bar = std::make_shared<ProgressBar>();
  options.progress = [bar](std::size_t d, std::size_t t, std::size_t c) { return (*bar)(d, t, c); };
  const SweepReport r = run_sweep(base, grid, options);
  if (r.already_complete) {
    fmt::print("{}: all {} cases already done, nothing to do\n", o.out, r.cases);
    return;
  }
  fmt::print(
      "{}: {} cases ({} computed now, {} from the journal) in {:.2f} s on {} threads; "
      "manifest {}.json\n",
      o.out, r.cases, r.computed, r.cases - r.computed, r.wall_s, r.manifest.value("threads", 0),
      o.out);
}

}  // namespace

void add_sweep_command(CLI::App& app) {
  auto o = std::make_shared<SweepCommandOptions>();
  auto* sub = app.add_subcommand(
      "sweep", "Evaluate a full N-D grid over numeric config keys on all cores (resumable)");
  o->config.add_to(*sub);
  sub->add_option("--vary", o->vary, "KEY=LO:HI:STEP or KEY=v1,v2,... (repeatable: N-D grid)")
      ->required();
  sub->add_option("-o,--out", o->out, "Output CSV (journal FILE.partial, manifest FILE.json)")
      ->capture_default_str();
  sub->add_option("-j,--threads", o->threads, "Worker threads (0 = all cores)")
      ->capture_default_str();
  sub->add_flag("--resume", o->resume,
                "Continue an interrupted sweep from its journal (does nothing if it finished)");
  sub->callback([o] { run_sweep_command(*o); });
}

}  // namespace wavebuoy::cli
