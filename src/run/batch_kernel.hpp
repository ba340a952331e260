// The vector kernel of the batch of fixed-step runs (batch.cpp): one RK4 step of four lanes of
// BuoySystem's fast path. Plain data in and out, so that it can be compiled twice, for AVX2 and
// for the baseline x86-64, and chosen at run time (the two give identical results: neither may
// contract a * b + c into an FMA).
#pragma once

#include <cstddef>
#include <cstdint>

namespace wavebuoy::batch_kernel {

inline constexpr std::size_t lanes = 4;
inline constexpr std::size_t state_size = 9;  // sx::count

// Per-lane constants of BuoySystem (docs/model.md §1, §3, §4).
struct Constants {
  double R[lanes], sphere[lanes], pi_rr[lanes], rho_g[lanes], weight[lanes], fk_scale[lanes],
      drag_scale[lanes], inv_m[lanes], inv_inertia[lanes], inv_coupled_mass[lanes], k[lanes],
      T0[lanes], G[lanes], inertia[lanes], friction[lanes], back[lanes], start[lanes];
  std::int64_t fk_on[lanes];  // -1: Froude-Krylov term on
};

// The lanes' discrete state during the step (docs/model.md §4) and the wave at the stage times. The
// fixed-step scheme has no sliding mode (its relay chatters instead; BuoySystem::after_fixed_step).
struct StepState {
  std::int64_t stuck[lanes], free[lanes], coupled[lanes], spinning[lanes];
  double c[lanes];             // load fraction
  double stage_eta[3][lanes];  // eta at t, t + h/2, t + h
  double start_force[lanes];   // F at the step's start (BuoySystem::net_force, maybe cached)
};

// x[j][l]: component j (sx order) of lane l, advanced by one RK4 step of size dt.
using StepFn = void (*)(const Constants&, const StepState&, double (&x)[state_size][lanes],
                        double dt);
void rk4_step_avx2(const Constants& k, const StepState& s, double (&x)[state_size][lanes],
                   double dt);
void rk4_step_baseline(const Constants& k, const StepState& s, double (&x)[state_size][lanes],
                       double dt);
// The fastest one this CPU runs.
StepFn best_step();

}  // namespace wavebuoy::batch_kernel
