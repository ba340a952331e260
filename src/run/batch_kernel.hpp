// The vector kernel of the batch of fixed-step runs (batch.cpp): RK4 steps of a few lanes of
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

// The lanes' discrete state during the run (docs/model.md §4) and the wave's inputs. The
// fixed-step scheme has no sliding mode (its relay chatters instead; BuoySystem::after_fixed_step).
// The kernel updates c, chattering, cached and cached_force of the lanes that stay steady.
template <std::size_t lanes>
struct StepStateT {
  std::int64_t stuck[lanes], free[lanes], coupled[lanes], spinning[lanes];
  double c[lanes];  // load fraction
  // docs/model.md §2 (BuoySystem::prepare_fixed_step, one component): the amplitude, the sine and
  // cosine of the phase at the run's start, the rotation by h/2, the ramp at the first step's stage
  // times (the run's later steps have none: RunT).
  double amplitude[lanes], s0[lanes], c0[lanes], rotor_cos[lanes], rotor_sin[lanes];
  double ramp[3][lanes];
  // The start force: the lanes marked `cached` take cached_force (BuoySystem::net_force's cache
  // held it), the others F at eta(t), z and z' (0 when stuck).
  std::int64_t cached[lanes];
  double cached_force[lanes];
  std::int64_t chattering[lanes];  // BuoySystem::chattering() (docs/model.md §5.1)
};

// The steps the kernel may take in one call (BuoyLanes::Of::run plans them): n steps of size h on
// the grid, the k-th ending at t_end[k]; end_is_stage[k]: that end is the step's last stage time
// to BuoySystem::wave_at, so that the kernel's end force is the one the scalar re-decision would
// compute (else the lanes that ask for it are not steady). After the first step the wave's rotation
// continues (prepare_fixed_step's rotor) and no ramp scales it.
inline constexpr std::size_t max_run = 64;
struct RunT {
  double h = 0.0;
  std::size_t n = 0;
  double t_end[max_run];
  bool end_is_stage[max_run];
};

// What the last step taken gives back besides the state: the wave at its stage times t, t + h/2,
// t + h, the sine and cosine of the phase at t + h (the next step's rotation start), and F at
// t + h, the new state and eta(t + h) (z' taken as 0 when stuck). Then the re-decision after the
// step (BuoySystem::after_fixed_step) where the mode holds: `steady` lanes keep their mode (a
// coupled lane's shaft speed is set in x) and pass the runaway check; their relay and chatter flag
// are set in StepStateT, and their observer saw `tension` and the shaft speed x[sx::w]
// (BuoySystem::probe). The other lanes take the scalar re-decision. switched_on, switched_off: the
// relay's switches of the steady lanes over the run (DiscreteState::set_load's events).
template <std::size_t lanes>
struct StepOutT {
  double stage_eta[3][lanes];
  double s_end[lanes], c_end[lanes];
  double end_force[lanes];
  std::int64_t steady[lanes];
  double tension[lanes];
  std::int64_t switched_on[lanes], switched_off[lanes];
};

// The observer's point after each step for the steady lanes (WindowObserver::point, its
// PointTracking in run_window.hpp, structure of arrays): PeakTracker's data for the tension and the
// RPM, the peak speed, the last point's time, the time per mode (stuck, free, coupled), the
// averaging window.
template <std::size_t lanes>
struct PeaksT {
  double t0[lanes], t1[lanes], t2[lanes], v0[lanes], v1[lanes], v2[lanes], peak[lanes];
  std::int64_t m2[lanes], n[lanes];
};
template <std::size_t lanes>
struct TrackT {
  PeaksT<lanes> tension, rpm;
  double peak_speed[lanes], last_t[lanes], mode_time[3][lanes], ws[lanes], we[lanes];
};

// x[j][l]: component j (sx order) of lane l. Takes the run's steps while every lane stays steady:
// returns the number taken, k (1 <= k <= run.n); after the k-th, x, s, out and track hold what
// follows it (out.steady: the lanes that stayed steady in it; all did in the steps before).
template <std::size_t lanes>
using StepFnT = std::size_t (*)(const ConstantsT<lanes>&, StepStateT<lanes>&,
                                double (&x)[state_size][lanes], const RunT& run,
                                StepOutT<lanes>& out, TrackT<lanes>& track);
std::size_t rk4_step_avx512(const ConstantsT<8>& k, StepStateT<8>& s, double (&x)[state_size][8],
                            const RunT& run, StepOutT<8>& out, TrackT<8>& track);
std::size_t rk4_step_avx2(const ConstantsT<4>& k, StepStateT<4>& s, double (&x)[state_size][4],
                          const RunT& run, StepOutT<4>& out, TrackT<4>& track);
std::size_t rk4_step_baseline(const ConstantsT<4>& k, StepStateT<4>& s, double (&x)[state_size][4],
                              const RunT& run, StepOutT<4>& out, TrackT<4>& track);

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
// WAVEBUOY_SIMD (baseline, avx2 or avx512; ConfigError if unknown or not supported by this
// CPU, model/simd.hpp), else best_variant().
Variant active_variant();
// Tests and benchmarks: force a variant (std::runtime_error if not supported), or std::nullopt to
// go back to the default.
void force_variant(std::optional<Variant> v);

}  // namespace wavebuoy::batch_kernel
