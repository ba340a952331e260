// The batch kernel compiled for AVX-512 (-mavx512f -mavx512dq -mavx512vl, no FMA: see
// batch_kernel.hpp), eight lanes.
#define WAVEBUOY_KERNEL_NAME rk4_step_avx512
#define WAVEBUOY_KERNEL_LANES 8
#include "batch_kernel.inc"
