// The body of the batch kernel (batch_kernel.hpp), included by batch_kernel_avx512.cpp,
// batch_kernel_avx2.cpp and batch_kernel_baseline.cpp with WAVEBUOY_KERNEL_NAME set to the
// function's name and WAVEBUOY_KERNEL_LANES to its lane count. Everything here has internal
// linkage, so the compilations never mix.
//
// It does, lane by lane, exactly the floating-point operations of BuoySystem's fast path
// (buoy_system.hpp: net_force with hydro::submerged_volume, fk_antiderivative, psi_chi,
// projected_area; operator() for the modes of the fixed-step scheme) and of Boost.Odeint's
// runge_kutta4_classic (x + (dt/2) k1, x + (dt/2) k2, x + dt k3; x + dt/6 k1 + dt/3 k2 + dt/3 k3 +
// dt/6 k4), in the same order; tests/unit/test_batch.cpp checks the results bit for bit against
// simulate().
#include <cmath>
#include <cstdint>
#include <numbers>

#include "../model/sea_simd.hpp"
#include "batch_kernel.hpp"

#pragma GCC diagnostic ignored "-Wpsabi"  // vector arguments of internal functions only

namespace wavebuoy::batch_kernel {

namespace {

constexpr std::size_t lanes = WAVEBUOY_KERNEL_LANES;
using Constants = ConstantsT<lanes>;
using StepState = StepStateT<lanes>;

using V = double __attribute__((vector_size(lanes * sizeof(double))));
using M = std::int64_t __attribute__((vector_size(lanes * sizeof(double))));
using Vec9 = V[state_size];

enum : std::size_t { iz, iv, iw, ie_abs, iq_cw2, iq_w2, iq_w, iq_tension, iq_load };

constexpr double pi = std::numbers::pi;

#include "batch_forces.inc"

inline M select_m(M m, M a, M b) {
  return (m & a) | (~m & b);
}
inline bool all(M m) {
  std::int64_t r = -1;
  for (std::size_t l = 0; l < lanes; ++l) r &= m[l];
  return r == -1;
}

struct Lanes {
  V R, sphere, pi_rr, rho_g, weight, fk_scale, drag_scale, inv_m, inv_inertia, inv_coupled_mass, k,
      T0, G, inertia, friction, back, start;
  M fk_on;
  M stuck, free, coupled, spinning;
  V c;
};

constexpr double rpm_per_rad_s = 60.0 / (2.0 * pi);  // drivetrain.hpp

// BuoySystem::operator() for the modes of the fixed-step scheme; each lane takes its own.
inline void rhs(const Lanes& p, const Vec9& x, V F, Vec9& dx) {
  const V zero = splat(0.0);
  const V v = x[iv], w = x[iw], c = p.c;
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
}

inline V stage_force(const Lanes& p, const Vec9& x, V eta) {
  return net_force(p, eta, x[iz], select(p.stuck, splat(0.0), x[iv]));
}

inline M splat_m(std::int64_t a) {
  return M{} + a;
}
inline void store(double (&a)[lanes], V v) {
  for (std::size_t l = 0; l < lanes; ++l) a[l] = v[l];
}
inline void store(std::int64_t (&a)[lanes], M v) {
  for (std::size_t l = 0; l < lanes; ++l) a[l] = v[l];
}

// PeakTracker::add at t where `in` (with PeakTracker::refined, the same operations),
// reset_history() where `out`, the others unchanged.
inline void track_peak(PeaksT<lanes>& q, M in, M out, V t, V value, M mode) {
  const M n0 = load(q.n);
  const V t1 = load(q.t1), t2 = load(q.t2), v1 = load(q.v1), v2 = load(q.v2);
  const M n1 = select_m((n0 > 0) & ((t == t2) | (mode != load(q.m2))), splat_m(0), n0);
  const M n2 = select_m(n1 < 3, n1 + 1, n1);
  const M local = in & (n2 == 3) & (v2 >= v1) & (v2 >= value);
  store(q.n, select_m(in, n2, select_m(out, splat_m(0), n0)));
  const V T0 = select(in, t1, load(q.t0)), V0 = select(in, v1, load(q.v0));
  const V T1 = select(in, t2, t1), V1 = select(in, v2, v1);
  const V T2 = select(in, t, t2), V2 = select(in, value, v2);
  store(q.t0, T0);
  store(q.v0, V0);
  store(q.t1, T1);
  store(q.v1, V1);
  store(q.t2, T2);
  store(q.v2, V2);
  store(q.m2, select_m(in, mode, load(q.m2)));
  const V peak = load(q.peak);
  V P = select(in & (value > peak), value, peak);
  // Only where the three points are not level (else d1 = d2 = 0, a = 0: no refinement), so that a
  // constant tension or RPM (free, stuck) costs no division.
  const M candidates = local & ((V1 > V0) | (V2 < V1)) & (T1 - T0 > 0.0) & (T2 - T1 > 0.0);
  if (any(candidates)) {
    // PeakTracker::refined where the middle point is a local maximum.
    const V h1 = T1 - T0, h2 = T2 - T1;
    const V d1 = (V1 - V0) / h1, d2 = (V2 - V1) / h2;
    const V a = (d2 - d1) / (h1 + h2);
    const V b = d1 - a * (T0 + T1);
    const V tv = -b / (2.0 * a);
    const V cand = V0 + (tv - T0) * (d1 + a * (tv - T1));
    const M refine = candidates & (a < 0.0) & (tv > T0) & (tv < T2) & (P < cand);
    P = select(refine, cand, P);
  }
  store(q.peak, P);
}

}  // namespace

std::size_t WAVEBUOY_KERNEL_NAME(const Constants& k, StepState& s, double (&xa)[state_size][lanes],
                                 const RunT& run, StepOutT<lanes>& out, TrackT<lanes>& tr) {
  Lanes p{load(k.R),
          load(k.sphere),
          load(k.pi_rr),
          load(k.rho_g),
          load(k.weight),
          load(k.fk_scale),
          load(k.drag_scale),
          load(k.inv_m),
          load(k.inv_inertia),
          load(k.inv_coupled_mass),
          load(k.k),
          load(k.T0),
          load(k.G),
          load(k.inertia),
          load(k.friction),
          load(k.back),
          load(k.start),
          load(k.fk_on),
          load(s.stuck),
          load(s.free),
          load(s.coupled),
          load(s.spinning),
          load(s.c)};
  const V amp = load(s.amplitude), rc = load(s.rotor_cos), rs = load(s.rotor_sin);
  V s0 = load(s.s0), c0 = load(s.c0);
  V ramp0 = load(s.ramp[0]), ramp1 = load(s.ramp[1]), ramp2 = load(s.ramp[2]);
  Vec9 x, xt, acc, kx;
  for (std::size_t j = 0; j < state_size; ++j) x[j] = load(xa[j]);
  M chattering = load(s.chattering);
  M switched_on = splat_m(0), switched_off = splat_m(0);
  const double dt = run.h, half = dt / 2.0, dt6 = dt / 6.0, dt3 = dt / 3.0;
  // The stage states of z, z' and omega only: the right-hand side reads no other component.
  constexpr std::size_t motion = iw + 1;
  // The last step's values, written out after the loop.
  V eta0, eta1, eta2, s2, c2, f_end, tension, f0 = load(s.cached_force);
  M steady;
  const M fresh = ~load(s.cached);
  std::size_t step = 0;
  for (;;) {
    // BuoySystem::prepare_fixed_step, one component: the rotation by h/2 from the phase at t.
    const V s1 = s0 * rc + c0 * rs;
    const V c1 = c0 * rc - s0 * rs;
    s2 = s1 * rc + c1 * rs;
    c2 = c1 * rc - s1 * rs;
    eta0 = 0.0 + ramp0 * amp * s0;
    eta1 = 0.0 + ramp1 * amp * s1;
    eta2 = 0.0 + ramp2 * amp * s2;
    // The start force: the cached one, or (first step only) F at eta(t) where fresh.
    if (step == 0 && any(fresh)) f0 = select(fresh, stage_force(p, x, eta0), f0);
    // The classic form's final sum x + dt/6 k1 + dt/3 k2 + dt/3 k3 + dt/6 k4, left to right, is
    // accumulated stage by stage (the same operations in the same order, fewer live vectors).
    rhs(p, x, f0, kx);
    for (std::size_t j = 0; j < state_size; ++j) acc[j] = 1.0 * x[j] + dt6 * kx[j];
    for (std::size_t j = 0; j < motion; ++j) xt[j] = 1.0 * x[j] + half * kx[j];
    rhs(p, xt, stage_force(p, xt, eta1), kx);
    for (std::size_t j = 0; j < state_size; ++j) acc[j] = acc[j] + dt3 * kx[j];
    for (std::size_t j = 0; j < motion; ++j) xt[j] = 1.0 * x[j] + half * kx[j];
    rhs(p, xt, stage_force(p, xt, eta1), kx);
    for (std::size_t j = 0; j < state_size; ++j) acc[j] = acc[j] + dt3 * kx[j];
    for (std::size_t j = 0; j < motion; ++j) xt[j] = 1.0 * x[j] + dt * kx[j];
    rhs(p, xt, stage_force(p, xt, eta2), kx);
    for (std::size_t j = 0; j < state_size; ++j) x[j] = acc[j] + dt6 * kx[j];
    f_end = stage_force(p, x, eta2);
    // BuoySystem::after_fixed_step where the mode holds. Coupled: omega = G z', and the clutch
    // still pulls (with the load before the relay's decision); free: the shaft keeps turning (or
    // stays at rest) and the clutch stays open; stuck: the static-friction rule holds it. Then the
    // relay (LoadRelay::next on the new RPM) and, coupled, the chatter rule of §5.1
    // (update_chatter) where the relay switched or chattered: a bare threshold and 0 < c* < 1
    // (sliding_load_fraction).
    const V v = x[iv];
    const V w_coupled = p.G * v;
    const V m = load(k.m);
    const V tau = (p.c * p.back + p.friction) * w_coupled + p.start;
    const V pull = p.G * (p.inertia * p.G * f_end + m * tau) * p.inv_coupled_mass;
    x[iw] = select(p.coupled, w_coupled, x[iw]);
    const V w = x[iw];
    const V rpm = w * rpm_per_rad_s;
    const M on = p.c == 1.0;
    const M on_next = (on & ~(rpm < load(k.off_rpm))) | (~on & (rpm >= load(k.on_rpm)));
    const M stopped = p.free & ~p.spinning;
    const M free_holds = (stopped | (w > 0.0)) & ~((v > 0.0) & (w_coupled >= w));
    const M stuck_holds = ~(f_end > p.G * p.start) & ~(f_end < -load(k.rest_tolerance));
    const M coupled_holds = (v > 0.0) & (pull > 0.0);
    const M finite = (fabs_v(x[iz]) <= load(k.z_bound)) & (fabs_v(v) <= 1e3) & (fabs_v(w) <= 1e6) &
                     (fabs_v(x[ie_abs]) <= 1e300) & (fabs_v(x[iq_tension]) <= 1e300);
    // The lanes that ask for F at the new state (coupled and moving, stuck) take the scalar
    // re-decision unless the kernel's end force is its F (RunT::end_is_stage).
    const M asks = p.stuck | (p.coupled & (v > 0.0));
    const M end_ok = splat_m(run.end_is_stage[step] ? -1 : 0);
    steady = finite & ~(asks & ~end_ok) &
             ((p.free & free_holds) | (p.stuck & stuck_holds) | (p.coupled & coupled_holds));
    const V omega_L = load(k.omega_L);
    const V cs = (f_end / p.G - p.friction * omega_L - p.start) / (p.back * omega_L);
    const M chatter = select_m(chattering | (on_next != on),
                               load(k.bare_threshold) & (cs > 0.0) & (cs < 1.0), chattering);
    // BuoySystem::probe with the new load: coupled, T0 + the clutch force, or the sliding
    // solution's T0 + G tau(omega_L, c*) while the relay chatters; stuck T0 + F; free T0.
    const V c_next = select(on_next, splat(1.0), splat(0.0));
    const V pull_next =
        p.G * (p.inertia * p.G * f_end + m * ((c_next * p.back + p.friction) * w + p.start)) *
        p.inv_coupled_mass;
    const V pull_sliding = p.G * ((cs * p.back + p.friction) * omega_L + p.start);
    tension = select(p.coupled, p.T0 + select(chatter, pull_sliding, pull_next),
                     select(p.stuck, p.T0 + f_end, p.T0));
    // WindowObserver::point of the steady lanes (their mode unchanged, so the interval's mode is
    // it; a chattering relay's tension lies on the sliding solution's curve).
    {
      const V t = splat(run.t_end[step]);
      const V ws = load(tr.ws), we = load(tr.we), last_t = load(tr.last_t);
      const V a = select(last_t < ws, ws, last_t);  // std::max(last_t, ws)
      const V b = select(we < t, we, t);            // std::min(t, we)
      const V spent = select(steady & (b > a), b - a, splat(0.0));
      const M mode = select_m(p.coupled, splat_m(2), select_m(p.free, splat_m(1), splat_m(0)));
      for (std::size_t i = 0; i < 3; ++i) {
        store(tr.mode_time[i], load(tr.mode_time[i]) +
                                   select(mode == static_cast<std::int64_t>(i), spent, splat(0.0)));
      }
      store(tr.last_t, select(steady, t, last_t));
      const M in = steady & ~((t < ws) | (t > we));
      const M out_of_window = steady & ~in;
      track_peak(tr.tension, in, out_of_window, t, tension,
                 select_m(chatter & p.coupled, splat_m(3), mode));
      track_peak(tr.rpm, in, out_of_window, t, rpm, mode);
      const V speed = fabs_v(v), peak_speed = load(tr.peak_speed);
      store(tr.peak_speed, select(in & (peak_speed < speed), speed, peak_speed));
    }
    // BuoySystem::after_fixed_step's relay (set_load, its events counted) and, coupled, its chatter
    // flag for the steady lanes; their next step starts from F at the new state.
    switched_on -= steady & on_next & ~on;
    switched_off -= steady & ~on_next & on;
    p.c = select(steady, c_next, p.c);
    chattering = select_m(steady & p.coupled, chatter, chattering);
    ++step;
    if (step == run.n || !all(steady)) break;
    // The next step: every lane starts from F at the new state and the wave, whose rotation
    // continues, unscaled.
    f0 = f_end;
    s0 = s2;
    c0 = c2;
    ramp0 = ramp1 = ramp2 = splat(1.0);
  }
  for (std::size_t j = 0; j < state_size; ++j) store(xa[j], x[j]);
  store(s.c, p.c);
  store(s.chattering, chattering);
  store(s.cached, select_m(steady, splat_m(-1), load(s.cached)));
  store(s.cached_force, select(steady, f_end, load(s.cached_force)));
  store(out.steady, steady);
  store(out.tension, tension);
  store(out.stage_eta[0], eta0);
  store(out.stage_eta[1], eta1);
  store(out.stage_eta[2], eta2);
  store(out.s_end, s2);
  store(out.c_end, c2);
  store(out.end_force, f_end);
  store(out.switched_on, switched_on);
  store(out.switched_off, switched_off);
  return step;
}

}  // namespace wavebuoy::batch_kernel
