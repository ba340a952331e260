// The evaluation engine: the one place where the cases of a study (a sweep, a grid search, an
// optimizer's batch, a power matrix) are spread over threads. Cases are taken in chunks (eight
// designs: one SIMD batch of fixed-step runs of eight lanes, or two of four, run/batch.hpp),
// results are stored by index, so the outcome is the same bytes for any thread count.
#pragma once

#include <chrono>
#include <cstddef>
#include <functional>
#include <vector>

namespace wavebuoy {

class SimulationProblem;
struct Evaluation;

// The designs of one SIMD batch of the widest kernel (AVX-512's eight lanes; two batches of the
// four-lane kernels).
inline constexpr std::size_t engine_chunk = 8;

// The thread count the engine uses for `threads` (0 = all cores) and n tasks.
unsigned effective_threads(unsigned threads, std::size_t n);

// A cooperative stop for the whole process (the Python package's Ctrl-C): request_stop() asks
// every running study to stop. The engine polls it before each chunk and at each wake-up of the
// calling thread (at most `EngineHooks::tick` apart), the NLopt route before each evaluation;
// a stopped study ends with Interrupted (a sweep keeps its journal). clear_stop() resets it.
void request_stop();
void clear_stop();
[[nodiscard]] bool stop_requested();

// What the calling thread does while the workers compute (every callback runs on the calling
// thread, never on a worker; one that returns false stops the run, one that throws stops it and
// the exception is rethrown after the workers have stopped).
struct EngineHooks {
  // A chunk [first, first + count) has finished (in completion order).
  std::function<bool(std::size_t first, std::size_t count)> on_chunk;
  // After each wake-up of the calling thread (finished chunks, or `tick` without any).
  std::function<bool()> idle;
  std::chrono::milliseconds tick{200};
};

// Runs work(first, count) for the chunks [0, chunk), [chunk, 2 chunk), ... of [0, n) on
// `threads` threads (0 = all cores), each chunk once. Returns false if a hook or
// request_stop() stopped it. The
// first exception thrown by `work` or a hook is rethrown after the workers stop.
bool run_chunks(std::size_t n, std::size_t chunk, unsigned threads,
                const std::function<void(std::size_t first, std::size_t count)>& work,
                const EngineHooks& hooks = {});

// Calls f(i) for every i in [0, n) on `threads` threads (0 = all cores); callers store results by
// index. progress(done, n) is called from the calling thread; returning false stops early and
// parallel_for returns false. With one thread and no progress, f runs in the calling thread
// (nested parallelism). request_stop() makes it throw Interrupted (its callers need every i).
bool parallel_for(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& f,
                  const std::function<bool(std::size_t, std::size_t)>& progress = {});

// The designs point(0), ..., point(n - 1) of `problem`, evaluated in chunks of engine_chunk (one
// SIMD batch each, SimulationProblem::evaluate_designs) on `threads` threads: out[i] is the
// evaluation of point(i), whatever the thread count. `hooks` as in run_chunks (on_chunk sees the
// chunk's evaluations in `out`). Returns false if a hook stopped it.
bool evaluate_parallel(const SimulationProblem& problem, std::size_t n,
                       const std::function<std::vector<double>(std::size_t)>& point,
                       unsigned threads, std::vector<Evaluation>& out,
                       const EngineHooks& hooks = {});

}  // namespace wavebuoy
