// The sea kernels (sea_kernel.hpp) for the baseline x86-64 (SSE2) or whatever the target's base
// instruction set is.
#define WAVEBUOY_SEA_KERNELS baseline_kernels
#define WAVEBUOY_SEA_KERNEL_LABEL "baseline"
#include "sea_kernel.inc"
