// Prints the design-study figures of the README (issue #3): the paper's full joint grid
// (I 0.05:0.5:0.01 x GR 0.5:5:0.1 x L 0:200:5 = 86,756 rk4 runs of 60 s) as the grid method of
// `optimize`, its wall time, the parallel efficiency on 1 vs N threads (on every 4th value of L,
// to keep it short), and how close the NLopt route gets with at most 500 simulations.
//   build/bench/design_study [--threads N] [--quick]
#include <fmt/format.h>

#include <chrono>
#include <cstring>
#include <string>
#include <thread>

#include "wavebuoy/study/optimize.hpp"

namespace {

double seconds(const std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--threads") == 0 && i + 1 < argc) {
      threads = static_cast<unsigned>(std::stoul(argv[++i]));
    } else if (std::strcmp(argv[i], "--quick") == 0) {
      quick = true;
    } else {
      fmt::print(stderr, "usage: design_study [--threads N] [--quick]\n");
      return 2;
    }
  }
  using namespace wavebuoy;  // NOLINT(google-build-using-namespace): a bench program
  ConfigBuilder b;
  b.apply_override("sim.scheme=rk4");
  const Config base = b.build();
  const std::string l_axis =
      quick ? "control.threshold_rpm=0:200:50" : "control.threshold_rpm=0:200:5";
  const std::vector<DesignParameter> grid_params = {parse_parameter("pto.inertia=0.05:0.5:0.01"),
                                                    parse_parameter("pto.gear_ratio=0.5:5:0.1"),
                                                    parse_parameter(l_axis)};
  const SimulationProblem grid_problem(base, grid_params);

  // Parallel efficiency on a quarter of the grid (L step 20).
  const SimulationProblem part(
      base, {grid_params[0], grid_params[1], parse_parameter("control.threshold_rpm=0:200:20")});
  OptimizeOptions o;
  o.method = "grid";
  o.threads = 1;
  auto t0 = std::chrono::steady_clock::now();
  const OptimizeResult one = optimize(part, o);
  const double t_one = seconds(t0);
  o.threads = threads;
  t0 = std::chrono::steady_clock::now();
  const OptimizeResult many = optimize(part, o);
  const double t_many = seconds(t0);
  const double per_run_ms = 1e3 * t_one / static_cast<double>(one.evaluations);
  fmt::print(
      "parallel efficiency ({} runs): 1 thread {:.2f} s ({:.3f} ms per run), {} threads "
      "{:.2f} s: speed-up {:.2f}, efficiency {:.1f} %\n",
      one.evaluations, t_one, per_run_ms, threads, t_many, t_one / t_many,
      100.0 * t_one / t_many / threads);
  if (one.best.x != many.best.x) {
    fmt::print(stderr, "the best design depends on the thread count\n");
    return 1;
  }

  t0 = std::chrono::steady_clock::now();
  const OptimizeResult grid = optimize(grid_problem, o);
  const double t_grid = seconds(t0);
  fmt::print(
      "joint grid: {} runs in {:.2f} s on {} threads ({:.3f} ms per run per thread); "
      "best {:.2f} W at I = {:g}, GR = {:g}, L = {:g}\n",
      grid.evaluations, t_grid, threads,
      1e3 * t_grid * threads / static_cast<double>(grid.evaluations), grid.best.objective,
      grid.best.x[0], grid.best.x[1], grid.best.x[2]);

  std::vector<DesignParameter> bounds = grid_params;
  for (auto& p : bounds) p.step = 0.0;
  const SimulationProblem nl_problem(base, bounds);
  for (const char* global : {"direct-l", "crs2"}) {
    OptimizeOptions n;
    n.method = "nlopt";
    n.global = global;
    n.max_evaluations = 500;
    t0 = std::chrono::steady_clock::now();
    const OptimizeResult r = optimize(nl_problem, n);
    const double gap = 100.0 * (r.best.objective - grid.best.objective) / grid.best.objective;
    fmt::print(
        "nlopt {} + {}: {} simulations in {:.3f} s, best {:.2f} W at I = {:.4g}, GR = "
        "{:.4g}, L = {:.4g}: {:+.2f} % vs the grid's best\n",
        global, r.stages.back().name, r.evaluations, seconds(t0), r.best.objective, r.best.x[0],
        r.best.x[1], r.best.x[2], gap);
  }
  return 0;
}
