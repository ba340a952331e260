// The vector kernel of the batch of fixed-step runs (batch.cpp): one RK4 step of a few lanes of
// BuoySystem's fast path. Plain data in and out, so that it can be compiled three times, for
// AVX-512 (8 lanes), AVX2 (4 lanes) and the baseline x86-64 (4 lanes), and chosen at run time (all
// give identical results: none may contract a * b + c into an FMA).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>

namespace wavebuoy::batch_kernel {

inline constexpr std::size_t max_lanes = 8;
inline constexpr std::size_t state_size = 9;  // sx::count

// Per-lane constants of BuoySystem (docs/model.md §1, §3, §4).
template <std::size_t lanes>
struct ConstantsT {
  double R[lanes], sphere[lanes], pi_rr[lanes], rho_g[lanes], weight[lanes], fk_scale[lanes],
      drag_scale[lanes], inv_m[lanes], inv_inertia[lanes], inv_coupled_mass[lanes], k[lanes],
      T0[lanes], G[lanes], inertia[lanes], friction[lanes], back[lanes], start[lanes];
  std::int64_t fk_on[lanes];  // -1: Froude-Krylov term on
  // The re-decision after the step (BuoySystem::after_fixed_step, check): the buoy's mass, the
  // relay's thresholds, the static-friction tolerance, the runaway bound on |z|, the threshold
  // speed omega_L, whether the relay is a bare threshold (on, no hysteresis: it may chatter).
  double m[lanes], on_rpm[lanes], off_rpm[lanes], rest_tolerance[lanes], z_bound[lanes],
      omega_L[lanes];
  std::int64_t bare_threshold[lanes];
};

// The lanes' discrete state during the step (docs/model.md §4) and the wave's inputs. The
// fixed-step scheme has no sliding mode (its relay chatters instead; BuoySystem::after_fixed_step).
template <std::size_t lanes>
struct StepStateT {
  std::int64_t stuck[lanes], free[lanes], coupled[lanes], spinning[lanes];
  double c[lanes];  // load fraction
  // docs/model.md §2 (BuoySystem::prepare_fixed_step, one component): the amplitude, the sine and
  // cosine of the phase at the step's start, the rotation by h/2, the ramp at the stage times.
  double amplitude[lanes], s0[lanes], c0[lanes], rotor_cos[lanes], rotor_sin[lanes];
  double ramp[3][lanes];
  // The start force: the lanes marked `cached` take cached_force (BuoySystem::net_force's cache
  // held it), the others F at eta(t), z and z' (0 when stuck).
  std::int64_t cached[lanes];
  double cached_force[lanes];
  std::int64_t chattering[lanes];  // BuoySystem::chattering() (docs/model.md §5.1)
};

// What the step gives back besides the state: the wave at the stage times t, t + h/2, t + h, the
// sine and cosine of the phase at t + h (the next step's rotation start), and F at t + h, the new
// state and eta(t + h) (z' taken as 0 when stuck). Then the re-decision after the step
// (BuoySystem::after_fixed_step) where the mode holds: `steady` lanes keep their mode (a coupled
// lane's shaft speed is set in x) and pass the runaway check; their relay takes load_on, a coupled
// lane's chatter flag `chattering`, and their observer sees `tension` and the shaft speed x[sx::w]
// (BuoySystem::probe). The other lanes take the scalar re-decision.
template <std::size_t lanes>
struct StepOutT {
  double stage_eta[3][lanes];
  double s_end[lanes], c_end[lanes];
  double end_force[lanes];
  std::int64_t steady[lanes], load_on[lanes], chattering[lanes];
  double tension[lanes];
};

// The observer's point after the step for the steady lanes (WindowObserver::point, its
// PointTracking in run_window.hpp, structure of arrays): PeakTracker's data for the tension and the
// RPM, the peak speed, the last point's time, the time per mode (stuck, free, coupled), the
// averaging window. `end_is_stage`: the step's end t_end is its last stage time to
// BuoySystem::wave_at, so that the kernel's end_force is the one the scalar re-decision would
// compute (else the lanes that ask for it are not steady).
template <std::size_t lanes>
struct PeaksT {
  double t0[lanes], t1[lanes], t2[lanes], v0[lanes], v1[lanes], v2[lanes], peak[lanes];
  std::int64_t m2[lanes], n[lanes];
};
template <std::size_t lanes>
struct TrackT {
  PeaksT<lanes> tension, rpm;
  double peak_speed[lanes], last_t[lanes], mode_time[3][lanes], ws[lanes], we[lanes];
  double t_end;
  bool end_is_stage;
};

// x[j][l]: component j (sx order) of lane l, advanced by one RK4 step of size dt.
template <std::size_t lanes>
using StepFnT = void (*)(const ConstantsT<lanes>&, const StepStateT<lanes>&,
                         double (&x)[state_size][lanes], double dt, StepOutT<lanes>& out,
                         TrackT<lanes>& track);
void rk4_step_avx512(const ConstantsT<8>& k, const StepStateT<8>& s, double (&x)[state_size][8],
                     double dt, StepOutT<8>& out, TrackT<8>& track);
void rk4_step_avx2(const ConstantsT<4>& k, const StepStateT<4>& s, double (&x)[state_size][4],
                   double dt, StepOutT<4>& out, TrackT<4>& track);
void rk4_step_baseline(const ConstantsT<4>& k, const StepStateT<4>& s, double (&x)[state_size][4],
                       double dt, StepOutT<4>& out, TrackT<4>& track);

// The compilations of the kernel, and the lane count of each.
enum class Variant { baseline, avx2, avx512 };
constexpr std::size_t lane_count(Variant v) {
  return v == Variant::avx512 ? 8 : 4;
}
const char* name(Variant v);
// Whether this CPU runs the variant.
bool supported(Variant v);
// The fastest variant this CPU runs.
Variant best_variant();
// The variant the batch uses: the one forced by force_variant(), else the environment's
// WAVEBUOY_SIMD (baseline, avx2 or avx512; std::runtime_error if unknown or not supported by this
// CPU), else best_variant().
Variant active_variant();
// Tests and benchmarks: force a variant (std::runtime_error if not supported), or std::nullopt to
// go back to the default.
void force_variant(std::optional<Variant> v);

}  // namespace wavebuoy::batch_kernel
