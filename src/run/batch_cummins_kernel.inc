// The body of the Cummins batch kernel (batch_cummins_kernel.hpp), included by
// batch_cummins_kernel_{avx512,avx2,baseline}.cpp with WAVEBUOY_KERNEL_NAME set to the function's
// name and WAVEBUOY_KERNEL_LANES to its lane count. Everything here has internal linkage, so the
// compilations never mix.
//
// It does, lane by lane, exactly the floating-point operations of BasicBuoySystem<NX>'s fast path
// (buoy_system.hpp: net_force with hydro::submerged_volume, fk_antiderivative, psi_chi,
// projected_area; rhs_cummins with memory_rhs for the modes of the fixed-step scheme and the chain
// PTO) and of Boost.Odeint's runge_kutta4_classic over the state x[sx::count + NX] (x + (dt/2) k1,
// x + (dt/2) k2, x + dt k3; x + dt/6 k1 + dt/3 k2 + dt/3 k3 + dt/6 k4), in the same order;
// tests/unit/test_batch_cummins.cpp checks the results bit for bit against simulate().
#include <cmath>
#include <cstdint>
#include <numbers>

#include "../model/sea_simd.hpp"
#include "batch_cummins_kernel.hpp"

#pragma GCC diagnostic ignored "-Wpsabi"  // vector arguments of internal functions only

namespace wavebuoy::batch_cummins_kernel {

namespace {

constexpr std::size_t lanes = WAVEBUOY_KERNEL_LANES;
using Constants = ConstantsT<lanes>;
using StepState = StepStateT<lanes>;

using V = double __attribute__((vector_size(lanes * sizeof(double))));
using M = std::int64_t __attribute__((vector_size(lanes * sizeof(double))));
using VecX = V[max_state];

// sx, then sxc (buoy_system.hpp).
enum : std::size_t {
  iz,
  iv,
  iw,
  ie_abs,
  iq_cw2,
  iq_w2,
  iq_w,
  iq_tension,
  iq_load,
  ie_net,
  ie_rad,
  ie_pto,
  irad0
};

constexpr double pi = std::numbers::pi;

#include "batch_forces.inc"

struct Lanes {
  V R, sphere, pi_rr, rho_g, weight, fk_scale, drag_scale, inv_m, inv_inertia, inv_coupled_mass, k,
      T0, G, inertia, friction, back, start;
  M fk_on;
  M stuck, free, coupled, spinning;
  V c;
  // The radiation realisation (ConstantsT).
  V osc_sigma[max_order], osc_omega[max_order], osc_c1[max_order], osc_c2[max_order],
      real_sigma[max_order], real_c1[max_order];
  std::size_t n_osc, n_real, n_state;
};

// BasicBuoySystem::memory_rhs (docs/model.md §14): F_mem and the radiation states' derivatives for
// the heave velocity u; the components past the realisation's (room of the instantiation) get 0.
inline V memory_rhs(const Lanes& p, const VecX& x, V u, VecX& dx) {
  const V* r = x + irad0;
  V* d = dx + irad0;
  V f = splat(0.0);
  for (std::size_t i = 0; i < p.n_osc; ++i) {
    const V a = r[2 * i], b = r[2 * i + 1];
    const V s = p.osc_sigma[i], w = p.osc_omega[i];
    f += p.osc_c1[i] * a + p.osc_c2[i] * b;
    d[2 * i] = s * a - w * b + u;
    d[2 * i + 1] = w * a + s * b;
  }
  const V* q = r + 2 * p.n_osc;
  V* e = d + 2 * p.n_osc;
  for (std::size_t i = 0; i < p.n_real; ++i) {
    f += p.real_c1[i] * q[i];
    e[i] = p.real_sigma[i] * q[i] + u;
  }
  for (std::size_t j = irad0 + 2 * p.n_osc + p.n_real; j < p.n_state; ++j) dx[j] = splat(0.0);
  return f;
}

// BasicBuoySystem::rhs_cummins with the chain PTO (pto_force 0) for the modes of the fixed-step
// scheme, F of §3 given (Fn); each lane takes its own mode.
inline void rhs(const Lanes& p, const VecX& x, V Fn, VecX& dx) {
  const V zero = splat(0.0);
  const V v = x[iv], w = x[iw], c = p.c;
  const V u = select(p.stuck, zero, v);
  const V Fm = memory_rhs(p, x, u, dx);
  const V F = Fn - Fm - 0.0;
  const V G = p.G;
  const V dw_free = -((c * p.back + p.friction) * w + p.start) * p.inv_inertia;
  const V wc = G * v;
  const V tau = (c * p.back + p.friction) * wc + p.start;
  const V a = (F - G * tau) * p.inv_coupled_mass;
  const V pull_c = G * (p.inertia * G * a + tau);
  dx[iz] = select(p.stuck, zero, v);
  dx[iv] = select(p.free, F * p.inv_m, select(p.coupled, a, zero));
  dx[iw] = select(p.spinning, dw_free, select(p.coupled, G * a, zero));
  dx[ie_abs] = select(p.coupled, pull_c * v, zero);
  dx[iq_cw2] = select(p.spinning, c * w * w, select(p.coupled, c * wc * wc, zero));
  dx[iq_w2] = select(p.spinning, w * w, select(p.coupled, wc * wc, zero));
  dx[iq_w] = select(p.spinning, w, select(p.coupled, wc, zero));
  dx[iq_tension] = select(p.stuck, p.T0 + F, select(p.free, p.T0, p.T0 + pull_c));
  dx[iq_load] = c;
  dx[ie_net] = select(p.stuck, zero, Fn * v);
  dx[ie_rad] = select(p.stuck, zero, Fm * v);
  dx[ie_pto] = zero;
}

// The velocity net_force takes: z' = 0 when stuck (net_force_at_rest).
inline V force_v(const Lanes& p, const VecX& x) {
  return select(p.stuck, splat(0.0), x[iv]);
}

}  // namespace

void WAVEBUOY_KERNEL_NAME(const Constants& k, const StepState& s, double (&xa)[max_state][lanes],
                          double dt, StepOutT<lanes>& out) {
  Lanes p{};
  p.R = load(k.R);
  p.sphere = load(k.sphere);
  p.pi_rr = load(k.pi_rr);
  p.rho_g = load(k.rho_g);
  p.weight = load(k.weight);
  p.fk_scale = load(k.fk_scale);
  p.drag_scale = load(k.drag_scale);
  p.inv_m = load(k.inv_m);
  p.inv_inertia = load(k.inv_inertia);
  p.inv_coupled_mass = load(k.inv_coupled_mass);
  p.k = load(k.k);
  p.T0 = load(k.T0);
  p.G = load(k.G);
  p.inertia = load(k.inertia);
  p.friction = load(k.friction);
  p.back = load(k.back);
  p.start = load(k.start);
  p.fk_on = load(k.fk_on);
  p.stuck = load(s.stuck);
  p.free = load(s.free);
  p.coupled = load(s.coupled);
  p.spinning = load(s.spinning);
  p.c = load(s.c);
  p.n_osc = k.n_osc;
  p.n_real = k.n_real;
  p.n_state = k.n_state;
  for (std::size_t i = 0; i < p.n_osc; ++i) {
    p.osc_sigma[i] = load(k.osc_sigma[i]);
    p.osc_omega[i] = load(k.osc_omega[i]);
    p.osc_c1[i] = load(k.osc_c1[i]);
    p.osc_c2[i] = load(k.osc_c2[i]);
  }
  for (std::size_t i = 0; i < p.n_real; ++i) {
    p.real_sigma[i] = load(k.real_sigma[i]);
    p.real_c1[i] = load(k.real_c1[i]);
  }
  const std::size_t n = p.n_state;
  const V eta0 = load(s.eta0), eta1 = load(s.eta_mid), eta2 = load(s.eta_end);
  VecX x, xt, k1, k2, k3, k4;
  for (std::size_t j = 0; j < n; ++j) x[j] = load(xa[j]);
  V f0 = load(s.f0);
  const M fresh = ~load(s.cached);
  if (any(fresh)) f0 = select(fresh, net_force(p, eta0, x[iz], force_v(p, x)), f0);
  const double half = dt / 2.0, dt6 = dt / 6.0, dt3 = dt / 3.0;
  rhs(p, x, f0, k1);
  for (std::size_t j = 0; j < n; ++j) xt[j] = 1.0 * x[j] + half * k1[j];
  rhs(p, xt, net_force(p, eta1, xt[iz], force_v(p, xt)), k2);
  for (std::size_t j = 0; j < n; ++j) xt[j] = 1.0 * x[j] + half * k2[j];
  rhs(p, xt, net_force(p, eta1, xt[iz], force_v(p, xt)), k3);
  for (std::size_t j = 0; j < n; ++j) xt[j] = 1.0 * x[j] + dt * k3[j];
  const V z4 = xt[iz], v4 = force_v(p, xt);
  const V f4 = net_force(p, eta2, z4, v4);
  rhs(p, xt, f4, k4);
  for (std::size_t j = 0; j < n; ++j) {
    x[j] = 1.0 * x[j] + dt6 * k1[j] + dt3 * k2[j] + dt3 * k3[j] + dt6 * k4[j];
    for (std::size_t l = 0; l < lanes; ++l) xa[j][l] = x[j][l];
  }
  // after_fixed_step asks for F at the new state: stuck (the static-friction rule, z' = 0), or
  // coupled and moving up (the clutch force).
  const M asks = p.stuck | (p.coupled & (x[iv] > 0.0));
  V f_end = splat(0.0);
  if (any(asks)) f_end = select(asks, net_force(p, eta2, x[iz], force_v(p, x)), f_end);
  for (std::size_t l = 0; l < lanes; ++l) {
    out.asks[l] = asks[l];
    out.f_end[l] = f_end[l];
    out.z4[l] = z4[l];
    out.v4[l] = v4[l];
    out.f4[l] = f4[l];
  }
}

}  // namespace wavebuoy::batch_cummins_kernel
