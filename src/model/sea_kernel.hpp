// docs/model.md §2.2, §3: the per-component work of a sea of several components (the wave rotation
// at the RK4 stages, the wave at an adaptive step's time, the deep-water Froude-Krylov sum),
// across components: plain rows in and out (structure of arrays, padded to a multiple of `lanes`
// with zero-amplitude components), so that the kernels can be compiled once per instruction set
// (sea_kernel_baseline.cpp, _avx2.cpp, _avx512.cpp) and chosen at run time (private header).
//
// Every variant, and the scalar reference (sea_kernel.cpp), does the same operations in the same
// order: component i into partial sum i mod 8, the eight sums reduced in a fixed tree
// (sea_simd::reduce8), no FMA, its own expm1 (sea_simd::expm1). They give the same bits;
// tests/unit/test_sea_kernel.cpp checks every variant this CPU runs against the reference.
#pragma once

#include <cstddef>

namespace wavebuoy::sea_kernel {

inline constexpr std::size_t lanes = 8;
inline constexpr std::size_t padded(std::size_t n) {
  return (n + lanes - 1) / lanes * lanes;
}

// docs/model.md §2.2, fixed step: rotate each component's (sin, cos) in s, c twice by (rc, rs)
// (the rotation by omega_i h / 2), writing the elevations ramp[j] a_i sin(phase_j) of the stage
// times t, t + h/2, t + h into rows[j * stride + i] and their sums into eta[j]; s, c become the
// step's end. n components (their rows padded to padded(n)).
using StageFn = void (*)(std::size_t n, const double* amp, const double* rc, const double* rs,
                         double* s, double* c, const double (&ramp)[3], double* rows,
                         std::size_t stride, double (&eta)[3]);
// docs/model.md §2.2, adaptive: the elevation ramp a_i sin(omega_i t + phi_i) of each component
// into row (by the rotation of (bs, bc), its phase at the step's start, by d = omega_i since_base
// where |d| <= 1/2, by its sine otherwise); returns their sum.
using RowFn = double (*)(std::size_t n, const double* amp, const double* omega, const double* phase,
                         const double* bs, const double* bc, double t, double since_base,
                         double ramp, double* row);
// docs/model.md §3, deep water: scale sum_i eta_i [G_k(u_t, w_t) - G_k(u_b, w_b)], G_k(u, w) =
// x (u w psi(x) - u^2 chi(x)), x = k_i u (G = 0 for u = 0); inv_k[i] = 1 / k_i; k_min[b], k_max[b]
// the least and largest k of block b (components 8b to 8b + 7), which tell the kernels which
// branch of psi and chi a block needs without looking at its lanes (u < 0: |k u| grows with k).
using FkDeepFn = double (*)(std::size_t n, const double* k, const double* inv_k,
                            const double* k_min, const double* k_max, const double* eta_i,
                            double scale, double u_t, double w_t, double u_b, double w_b);

// docs/model.md §2.2: s[i], c[i] = sin and cos of omega_i t + phi_i (sea_simd::sincos), for the
// rotation's restarts and the adaptive step's start.
using PhasesFn = void (*)(std::size_t n, const double* omega, const double* phase, double t,
                          double* s, double* c);

struct Kernels {
  PhasesFn phases;
  StageFn stage;
  RowFn row;
  FkDeepFn fk_deep;
  const char* name;
};

enum class Isa { scalar, baseline, avx2, avx512 };

// The kernels of an instruction set (scalar: the reference) and whether this CPU runs them.
const Kernels& kernels(Isa isa);
bool supported(Isa isa);
// The fastest kernels this CPU runs, unless set_override has replaced them (for tests: every
// BuoySystem constructed afterwards uses the override; nullptr restores the default).
const Kernels& active();
void set_override(const Kernels* k);

}  // namespace wavebuoy::sea_kernel
