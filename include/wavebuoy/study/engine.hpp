// The evaluation engine: the one place where the cases of a study (a sweep, a grid, an optimizer's
// batch, a power matrix) are spread over threads. Results are stored by index, so that they are
// the same bytes for any thread count.
#pragma once

#include <cstddef>
#include <functional>

namespace wavebuoy {

// Calls f(i) for every i in [0, n) on `threads` threads (0 = all cores), each index once; callers
// store results by index, so the outcome is the same for any thread count. The first exception
// thrown is rethrown after the workers stop. progress(done, n) is called from the calling thread;
// returning false stops early and parallel_for returns false.
bool parallel_for(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& f,
                  const std::function<bool(std::size_t, std::size_t)>& progress = {});
// The thread count parallel_for uses for `threads` (0 = all cores) and n tasks.
unsigned effective_threads(unsigned threads, std::size_t n);

}  // namespace wavebuoy
