// The sea kernels (sea_kernel.hpp) compiled for AVX-512 (-mavx512f -mavx512dq -mno-fma
// -ffp-contract=off: no contraction, the same results as the baseline build; src/CMakeLists.txt).
#define WAVEBUOY_SEA_KERNELS avx512_kernels
#define WAVEBUOY_SEA_KERNEL_LABEL "avx512"
#include "sea_kernel.inc"
