// The batch kernel compiled for AVX2 (-mavx2, no FMA: see batch_kernel.hpp), four lanes.
#define WAVEBUOY_KERNEL_NAME rk4_step_avx2
#define WAVEBUOY_KERNEL_LANES 4
#include "batch_kernel.inc"
