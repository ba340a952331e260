// The Cummins batch kernel (batch_cummins_kernel.hpp) compiled for avx512, 8 lanes (the flags of
// the paper's kernel, src/CMakeLists.txt: no FMA).
#define WAVEBUOY_KERNEL_NAME rk4_step_avx512
#define WAVEBUOY_KERNEL_LANES 8
#include "batch_cummins_kernel.inc"
