// The batch kernel for the baseline x86-64 (SSE2), and the choice between the two at run time.
#define WAVEBUOY_KERNEL_NAME rk4_step_baseline
#include "batch_kernel.inc"

namespace wavebuoy::batch_kernel {

StepFn best_step() {
#if defined(__x86_64__) || defined(__i386__)
  static const StepFn best = __builtin_cpu_supports("avx2") ? rk4_step_avx2 : rk4_step_baseline;
  return best;
#else
  return rk4_step_baseline;
#endif
}

}  // namespace wavebuoy::batch_kernel
