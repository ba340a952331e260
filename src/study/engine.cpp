// The evaluation engine (README "Layout"): every study's cases run here, on a pool of threads,
// results stored by index so that the outcome is the same for any thread count.
#include "wavebuoy/study/engine.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/study/problem.hpp"

namespace wavebuoy {

namespace {
std::atomic<bool> g_stop{false};
}  // namespace

void request_stop() {
  g_stop.store(true);
}
void clear_stop() {
  g_stop.store(false);
}
bool stop_requested() {
  return g_stop.load(std::memory_order_relaxed);
}

unsigned effective_threads(unsigned threads, std::size_t n) {
  unsigned t = threads > 0 ? threads : std::max(1u, std::thread::hardware_concurrency());
  return static_cast<unsigned>(std::min<std::size_t>(t, std::max<std::size_t>(1, n)));
}

bool run_chunks(std::size_t n, std::size_t chunk, unsigned threads,
                const std::function<void(std::size_t, std::size_t)>& work,
                const EngineHooks& hooks) {
  chunk = std::max<std::size_t>(1, chunk);
  const std::size_t chunks = (n + chunk - 1) / chunk;
  const unsigned nt = effective_threads(threads, n);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mu;
  std::condition_variable cv;
  std::deque<std::size_t> finished;  // first index of each finished chunk
  std::size_t finished_count = 0;
  std::exception_ptr failure;
  auto worker = [&] {
    for (;;) {
      const std::size_t c = next.fetch_add(1);
      if (c >= chunks || stop.load() || stop_requested()) break;
      const std::size_t first = c * chunk;
      try {
        work(first, std::min(chunk, n - first));
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mu);
        if (!failure) failure = std::current_exception();
        stop = true;
      }
      {
        const std::lock_guard<std::mutex> lock(mu);
        finished.push_back(first);
      }
      cv.notify_one();
    }
    cv.notify_one();
  };
  std::vector<std::thread> pool;
  pool.reserve(nt);
  for (unsigned t = 0; t < nt && chunks > 0; ++t) pool.emplace_back(worker);

  bool completed = true;
  std::exception_ptr hook_failure;
  try {
    for (;;) {
      std::deque<std::size_t> batch;
      {
        std::unique_lock<std::mutex> lock(mu);
        cv.wait_for(lock, hooks.tick, [&] { return !finished.empty() || stop.load(); });
        batch.swap(finished);
        if (failure) break;
      }
      if (stop_requested()) {
        completed = false;
        break;
      }
      for (const std::size_t first : batch) {
        ++finished_count;
        if (hooks.on_chunk && !hooks.on_chunk(first, std::min(chunk, n - first))) {
          completed = false;
          break;
        }
      }
      if (!completed) break;
      if (hooks.idle && !hooks.idle()) {
        completed = false;
        break;
      }
      if (finished_count == chunks) break;
    }
  } catch (...) {
    hook_failure = std::current_exception();
  }
  stop = true;
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  if (hook_failure) std::rethrow_exception(hook_failure);
  return completed;
}

bool parallel_for(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& f,
                  const std::function<bool(std::size_t, std::size_t)>& progress) {
  const unsigned nt = effective_threads(threads, n);
  if (nt <= 1 && !progress) {  // in the calling thread (nested parallelism, one core)
    for (std::size_t i = 0; i < n; ++i) {
      if (stop_requested()) throw Interrupted("interrupted");
      f(i);
    }
    return true;
  }
  std::size_t done = 0, reported = 0;
  EngineHooks hooks;
  hooks.tick = std::chrono::milliseconds(100);
  hooks.on_chunk = [&](std::size_t, std::size_t count) {
    done += count;
    return true;
  };
  if (progress) {
    hooks.idle = [&] {
      if (done == reported || done >= n) return true;
      reported = done;
      return progress(done, n);
    };
  }
  const bool completed = run_chunks(
      n, 1, nt, [&](std::size_t first, std::size_t) { f(first); }, hooks);
  if (!completed && stop_requested()) throw Interrupted("interrupted");
  if (completed && progress) progress(n, n);
  return completed;
}

bool evaluate_parallel(const SimulationProblem& problem, std::size_t n,
                       const std::function<std::vector<double>(std::size_t)>& point,
                       unsigned threads, std::vector<Evaluation>& out, const EngineHooks& hooks) {
  out.assign(n, Evaluation{});
  return run_chunks(
      n, engine_chunk, threads,
      [&](std::size_t first, std::size_t count) {
        std::vector<std::vector<double>> xs;
        xs.reserve(count);
        for (std::size_t j = first; j < first + count; ++j) xs.push_back(point(j));
        std::vector<Evaluation> es = problem.evaluate_designs(xs);
        for (std::size_t j = 0; j < count; ++j) out[first + j] = std::move(es[j]);
      },
      hooks);
}

}  // namespace wavebuoy
