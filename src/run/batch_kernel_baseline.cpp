// The batch kernel for the baseline x86-64 (SSE2), four lanes, and the choice between the
// compilations at run time.
#define WAVEBUOY_KERNEL_NAME rk4_step_baseline
#define WAVEBUOY_KERNEL_LANES 4
#include "batch_kernel.inc"

#include <atomic>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/model/simd.hpp"

namespace wavebuoy::batch_kernel {

namespace {

std::atomic<int> forced{-1};  // a Variant, or -1

// WAVEBUOY_SIMD (simd.hpp: a ConfigError for an unknown variant, the same choice as the sea's
// kernels).
Variant from_environment() {
  const std::string s = simd_from_environment();
  if (s.empty()) return best_variant();
  for (Variant v : {Variant::baseline, Variant::avx2, Variant::avx512}) {
    if (s != name(v)) continue;
    if (!supported(v)) {
      throw ConfigError(SourceLocation{"WAVEBUOY_SIMD=" + s}, "",
                        "this CPU does not run that variant of the batch kernel");
    }
    return v;
  }
  return best_variant();
}

}  // namespace

const char* name(Variant v) {
  switch (v) {
    case Variant::avx512:
      return "avx512";
    case Variant::avx2:
      return "avx2";
    case Variant::baseline:
      break;
  }
  return "baseline";
}

bool supported(Variant v) {
#if defined(__x86_64__) || defined(__i386__)
  switch (v) {
    case Variant::avx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
             __builtin_cpu_supports("avx512vl");
    case Variant::avx2:
      return __builtin_cpu_supports("avx2");
    case Variant::baseline:
      break;
  }
  return true;
#else
  return v == Variant::baseline;
#endif
}

Variant best_variant() {
  static const Variant best = supported(Variant::avx512) ? Variant::avx512
                              : supported(Variant::avx2) ? Variant::avx2
                                                         : Variant::baseline;
  return best;
}

Variant active_variant() {
  const int f = forced.load(std::memory_order_relaxed);
  if (f >= 0) return static_cast<Variant>(f);
  static const Variant env = from_environment();
  return env;
}

void force_variant(std::optional<Variant> v) {
  if (v && !supported(*v)) {
    throw std::runtime_error(std::string("batch kernel: this CPU does not run ") + name(*v));
  }
  forced.store(v ? static_cast<int>(*v) : -1, std::memory_order_relaxed);
}

}  // namespace wavebuoy::batch_kernel
