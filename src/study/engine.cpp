// The evaluation engine (README "Layout"): every study's cases run here, on a pool of threads,
// results stored by index so that the outcome is the same for any thread count.
#include "wavebuoy/study/engine.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace wavebuoy {

unsigned effective_threads(unsigned threads, std::size_t n) {
  unsigned t = threads > 0 ? threads : std::max(1u, std::thread::hardware_concurrency());
  return static_cast<unsigned>(std::min<std::size_t>(t, std::max<std::size_t>(1, n)));
}

bool parallel_for(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& f,
                  const std::function<bool(std::size_t, std::size_t)>& progress) {
  const unsigned nt = effective_threads(threads, n);
  if (nt <= 1 && !progress) {  // in the calling thread (nested parallelism, one core)
    for (std::size_t i = 0; i < n; ++i) f(i);
    return true;
  }
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::atomic<bool> stop{false};
  std::mutex mu;
  std::condition_variable cv;
  std::exception_ptr failure;
  auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= n || stop.load()) break;
      try {
        f(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mu);
        if (!failure) failure = std::current_exception();
        stop = true;
      }
      done.fetch_add(1);
      cv.notify_one();
    }
    cv.notify_one();
  };
  std::vector<std::thread> pool;
  pool.reserve(nt);
  for (unsigned t = 0; t < nt; ++t) pool.emplace_back(worker);
  bool completed = true;
  if (progress) {
    std::size_t reported = 0;
    for (;;) {
      std::unique_lock<std::mutex> lock(mu);
      cv.wait_for(lock, std::chrono::milliseconds(100),
                  [&] { return done.load() != reported || stop.load(); });
      lock.unlock();
      reported = done.load();
      if (stop.load() || reported >= n) break;
      if (!progress(reported, n)) {
        stop = true;
        completed = false;
        break;
      }
    }
  }
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  if (completed && progress) progress(n, n);
  return completed;
}

}  // namespace wavebuoy
