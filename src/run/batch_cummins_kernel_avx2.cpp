// The Cummins batch kernel (batch_cummins_kernel.hpp) compiled for avx2, 4 lanes (the flags of the
// paper's kernel, src/CMakeLists.txt: no FMA).
#define WAVEBUOY_KERNEL_NAME rk4_step_avx2
#define WAVEBUOY_KERNEL_LANES 4
#include "batch_cummins_kernel.inc"
