// The sea kernels (sea_kernel.hpp) compiled for AVX2 (-mavx2 -mno-fma -ffp-contract=off: no
// contraction, the same results as the baseline build; src/CMakeLists.txt).
#define WAVEBUOY_SEA_KERNELS avx2_kernels
#define WAVEBUOY_SEA_KERNEL_LABEL "avx2"
#include "sea_kernel.inc"
