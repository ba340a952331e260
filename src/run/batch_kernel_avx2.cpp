// The batch kernel compiled for AVX2 (-mavx2, no FMA: see batch_kernel.hpp).
#define WAVEBUOY_KERNEL_NAME rk4_step_avx2
#include "batch_kernel.inc"
