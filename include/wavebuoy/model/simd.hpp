// WAVEBUOY_SIMD: which compilation of the SIMD kernels a run uses, for every kernel (the SIMD
// batch of fixed-step runs, run/batch.hpp, and the sea's per-component kernels): unset or empty
// for the fastest this CPU runs, else baseline, avx2 or avx512. Every compilation gives the same
// bits; the choice is for benchmarks and for checking that.
#pragma once

#include <string>

namespace wavebuoy {

// The variant WAVEBUOY_SIMD names: "" (unset or empty), "baseline", "avx2" or "avx512". Throws
// ConfigError (bad input) for any other value and for a variant this CPU does not run. The
// program calls it before any command runs, so a bad value writes nothing.
std::string simd_from_environment();

}  // namespace wavebuoy
