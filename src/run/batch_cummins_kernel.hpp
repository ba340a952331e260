// The vector kernel of the batch of fixed-step Cummins runs (batch_cummins.cpp, docs/model.md
// §14): the forces, the four stages and the update of one RK4 step of a few lanes of
// BasicBuoySystem<NX> with the fast net force (one deep-water component, Froude-Krylov excitation,
// nonlinear hydrostatics, drag on the buoy velocity) and the chain PTO. Plain data in and out,
// compiled three times like the paper's kernel (batch_kernel.hpp: AVX-512 8 lanes, AVX2 and the
// baseline 4 lanes, no FMA), all with identical results.
#pragma once

#include <cstddef>
#include <cstdint>

namespace wavebuoy::batch_cummins_kernel {

inline constexpr std::size_t max_order = 16;  // radiation states (the largest NX - 3)
inline constexpr std::size_t max_state = 9 + 3 + max_order;  // sx::count + sxc::integrals + 16

// Per-lane constants of BasicBuoySystem<NX> (docs/model.md §1, §3, §4, §14: inv_m and
// inv_coupled_mass with m + A_inf), and the radiation realisation: n_osc oscillating modes, then
// n_real real ones, the same shape on every lane; n_state components of the state.
template <std::size_t lanes>
struct ConstantsT {
  double R[lanes], sphere[lanes], pi_rr[lanes], rho_g[lanes], weight[lanes], fk_scale[lanes],
      drag_scale[lanes], inv_m[lanes], inv_inertia[lanes], inv_coupled_mass[lanes], k[lanes],
      T0[lanes], G[lanes], inertia[lanes], friction[lanes], back[lanes], start[lanes];
  std::int64_t fk_on[lanes];  // -1: Froude-Krylov term on
  double osc_sigma[max_order][lanes], osc_omega[max_order][lanes], osc_c1[max_order][lanes],
      osc_c2[max_order][lanes], real_sigma[max_order][lanes], real_c1[max_order][lanes];
  std::size_t n_osc, n_real, n_state;
};

// The lanes' discrete state during the step (docs/model.md §4; no sliding in the fixed-step
// scheme) and the wave at the stage times t, t + h/2, t + h (BuoySystem::prepare_fixed_step on the
// host). The first stage's F of §3: the lanes marked `cached` take f0 (BuoySystem::net_force's
// cache held it), the others F at eta(t), z and z' (0 when stuck).
template <std::size_t lanes>
struct StepStateT {
  std::int64_t stuck[lanes], free[lanes], coupled[lanes], spinning[lanes];
  double c[lanes];  // load fraction
  std::int64_t cached[lanes];
  double f0[lanes];
  double eta0[lanes], eta_mid[lanes], eta_end[lanes];
};

// The last stage's F of §3 and the (z, z') it took (z' = 0 when stuck): what
// BasicBuoySystem::net_force's cache holds after the scalar step; and F at t + h, the new state
// and eta(t + h) for the lanes whose re-decision (after_fixed_step) asks for it (`asks`: stuck, or
// coupled and moving up; 0 elsewhere).
template <std::size_t lanes>
struct StepOutT {
  double z4[lanes], v4[lanes], f4[lanes];
  std::int64_t asks[lanes];
  double f_end[lanes];
};

// x[j][l]: component j (sx, sxc order) of lane l, advanced by one RK4 step of size dt.
template <std::size_t lanes>
using StepFnT = void (*)(const ConstantsT<lanes>&, const StepStateT<lanes>&,
                         double (&x)[max_state][lanes], double dt, StepOutT<lanes>& out);
void rk4_step_avx512(const ConstantsT<8>& k, const StepStateT<8>& s, double (&x)[max_state][8],
                     double dt, StepOutT<8>& out);
void rk4_step_avx2(const ConstantsT<4>& k, const StepStateT<4>& s, double (&x)[max_state][4],
                   double dt, StepOutT<4>& out);
void rk4_step_baseline(const ConstantsT<4>& k, const StepStateT<4>& s, double (&x)[max_state][4],
                       double dt, StepOutT<4>& out);

}  // namespace wavebuoy::batch_cummins_kernel
