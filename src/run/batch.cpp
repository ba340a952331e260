// docs/model.md §5.3 (the paper's RK4) for four or eight runs at once, across SIMD lanes. The lanes
// do exactly the floating-point operations of BuoySystem's fast path (buoy_system.hpp: net_force,
// operator()) and of Boost.Odeint's runge_kutta4_classic, in the same order, so every lane's result
// is bit-for-bit the one simulate() gives; each run keeps its own discrete state, switching rules
// and observer.
#include "wavebuoy/run/batch.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <utility>

#include "batch_cummins.hpp"
#include "batch_kernel.hpp"
#include "batch_lanes.hpp"
#include "run_window.hpp"
#include "simulate_detail.hpp"
#include "wavebuoy/model/integrate.hpp"
#include "wavebuoy/run/inputs.hpp"

namespace wavebuoy {

// BuoySystem's constants and discrete state for the kernel (batch_kernel.hpp), read as its friend
// (Of<lanes>, a member of BuoyLanes (batch_lanes.hpp), shares the friendship).

template <std::size_t lanes>
class BuoyLanes::Of {
 public:
  using StepFn = batch_kernel::StepFnT<lanes>;
  Of(const std::array<BuoySystem*, lanes>& sys, StepFn kernel) : sys_(sys), step_(kernel) {
    for (std::size_t l = 0; l < lanes; ++l) {
      const BuoySystem& s = *sys[l];
      const Drivetrain& d = s.p_.drive;
      k_.R[l] = s.p_.R;
      k_.sphere[l] = hydro::sphere_volume(s.p_.R);
      k_.pi_rr[l] = hydro::pi * s.p_.R * s.p_.R;
      k_.rho_g[l] = s.rho_g_;
      k_.weight[l] = s.weight_;
      k_.fk_scale[l] = s.fk_scale_;
      k_.drag_scale[l] = s.drag_scale_;
      k_.inv_m[l] = s.inv_m_;
      k_.inv_inertia[l] = s.inv_inertia_;
      k_.inv_coupled_mass[l] = s.inv_coupled_mass_;
      k_.k[l] = s.k0_;
      k_.T0[l] = s.p_.T0;
      k_.G[l] = d.G;
      k_.inertia[l] = d.inertia;
      k_.friction[l] = d.friction;
      k_.back[l] = d.back_torque;
      k_.start[l] = d.start_torque;
      k_.fk_on[l] = s.p_.froude_krylov ? -1 : 0;
    }
  }

  // One step of every lane from t: BuoySystem::prepare_fixed_step's bookkeeping (its rotation
  // and wave in the kernel), the discrete state, the start force (BuoySystem::net_force's cached
  // value where its cache holds it, else the kernel's), the kernel; then what the systems would
  // hold after the scalar step: the wave at the stage times, and for the lanes whose re-decision
  // (after_fixed_step) asks for F at the new state, that F in the cache.
  void step(double t, double h, double t_end, double (&x)[batch_kernel::state_size][lanes]) {
    batch_kernel::StepStateT<lanes> st;
    // BuoySystem::prepare_fixed_step, the same decisions: the lanes share the step grid.
    if (h != rotor_h_) {
      for (std::size_t l = 0; l < lanes; ++l) {
        const WaveComponent& c = sys_[l]->p_.sea.components[0];
        rotor_cos_[l] = std::cos(c.omega * (0.5 * h));
        rotor_sin_[l] = std::sin(c.omega * (0.5 * h));
      }
      rotor_h_ = h;
    }
    const std::array<double, 3> times{t, t + 0.5 * h, t + 1.0 * h};
    const bool continue_rotation =
        rotor_steps_ < 32 && h == rotor_h_ && std::abs(t - rotor_t_end_) <= 1e-15 * (1.0 + t);
    rotor_steps_ = continue_rotation ? rotor_steps_ + 1 : 0;
    for (std::size_t l = 0; l < lanes; ++l) {
      BuoySystem& s = *sys_[l];
      const Sea& sea = s.p_.sea;
      const WaveComponent& c = sea.components[0];
      st.amplitude[l] = c.amplitude;
      st.rotor_cos[l] = rotor_cos_[l];
      st.rotor_sin[l] = rotor_sin_[l];
      if (continue_rotation) {
        st.s0[l] = s_end_[l];
        st.c0[l] = c_end_[l];
      } else {
        const double ph = c.omega * t + c.phase;
        st.s0[l] = std::sin(ph);
        st.c0[l] = std::cos(ph);
      }
      const bool ramping = sea.ramp.duration > 0.0 && t < sea.ramp.duration;
      for (std::size_t j = 0; j < 3; ++j) st.ramp[j][l] = ramping ? sea.ramp.value(times[j]) : 1.0;
      const Mode mode = s.mode_;
      if (mode == Mode::sliding) throw std::logic_error("batch: sliding in the fixed-step scheme");
      st.stuck[l] = mode == Mode::stuck ? -1 : 0;
      st.free[l] = mode == Mode::free ? -1 : 0;
      st.coupled[l] = mode == Mode::coupled ? -1 : 0;
      st.spinning[l] = mode == Mode::free && !s.shaft_stopped_ ? -1 : 0;
      st.c[l] = s.load_ ? 1.0 : 0.0;
      const double z = x[sx::z][l], v = mode == Mode::stuck ? 0.0 : x[sx::v][l];
      const bool cached = t == s.cache_t_ && z == s.cache_z_ && v == s.cache_v_;
      st.cached[l] = cached ? -1 : 0;
      st.cached_force[l] = cached ? s.cache_net_ : 0.0;
    }
    batch_kernel::StepOutT<lanes> out;
    step_(k_, st, x, h, out);
    rotor_t_end_ = times[2];
    // The re-decision's wave_at(t_end) finds the last stage time (BuoySystem::wave_at).
    const bool end_is_stage = std::abs(t_end - times[2]) <= 1e-15 * (1.0 + std::abs(t_end));
    for (std::size_t l = 0; l < lanes; ++l) {
      BuoySystem& s = *sys_[l];
      s_end_[l] = out.s_end[l];
      c_end_[l] = out.c_end[l];
      s.stage_t_ = times;
      s.stage_eta_ = {out.stage_eta[0][l], out.stage_eta[1][l], out.stage_eta[2][l]};
      s.wave_t_ = std::numeric_limits<double>::quiet_NaN();
      // after_fixed_step asks for F at the new state: coupled and moving (the clutch force), or
      // stuck (the static-friction rule, z' = 0).
      const double v = x[sx::v][l];
      const bool asks = s.mode_ == Mode::stuck || (s.mode_ == Mode::coupled && v > 0.0);
      if (end_is_stage && asks) {
        s.cache_t_ = t_end;
        s.cache_z_ = x[sx::z][l];
        s.cache_v_ = s.mode_ == Mode::stuck ? 0.0 : v;
        s.cache_net_ = out.end_force[l];
      }
    }
  }

 private:
  std::array<BuoySystem*, lanes> sys_;
  batch_kernel::ConstantsT<lanes> k_{};
  StepFn step_;
  // BuoySystem::prepare_fixed_step's rotation state (rotor_*), for every lane.
  double rotor_cos_[lanes]{}, rotor_sin_[lanes]{}, s_end_[lanes]{}, c_end_[lanes]{};
  double rotor_h_ = std::numeric_limits<double>::quiet_NaN();
  double rotor_t_end_ = std::numeric_limits<double>::quiet_NaN();
  int rotor_steps_ = 32;
};

namespace {

using Observer = detail::WindowObserver<BuoySystem, BuoyState>;

struct Lane {
  const Config* config;
  BuoySystem sys;
  BuoyState x;
  detail::RunWindow window;
  std::array<double, 2> marks;
  IntegrationOptions opt;
  Observer obs;
  IntegrationStats stats;

  Lane(const Config& c, BuoyParams params)
      : config(&c),
        sys(std::move(params)),
        x(sys.initial_state()),
        window(detail::run_window(c)),
        marks{window.start, window.end},
        obs(sys, window.start, window.end, nullptr, sx::v) {
    opt.t0 = 0.0;
    opt.t1 = window.duration;
    opt.dt = std::min(c.sim.dt, window.duration);
    opt.marks = marks;
  }
  Lane(const Lane&) = delete;
  Lane& operator=(const Lane&) = delete;
};

// Four or eight runs of the same step grid through integrate_fixed_rk4's loop, the RK4 steps on
// lanes.
template <std::size_t lanes>
void integrate_lanes(const std::array<Lane*, lanes>& ls, batch_kernel::StepFnT<lanes> step) {
  std::array<BuoySystem*, lanes> sys{};
  for (std::size_t l = 0; l < lanes; ++l) sys[l] = &ls[l]->sys;
  BuoyLanes::Of<lanes> lanes_of(sys, step);
  const detail::FixedGrid grid(ls[0]->opt);  // the lanes share t0, t1 and dt
  std::array<std::optional<detail::MarkCursor>, lanes> marks;
  std::array<IntegrationStats, lanes> stats{};
  for (std::size_t l = 0; l < lanes; ++l) {
    marks[l].emplace(ls[l]->opt);
    ls[l]->obs.point(grid.t0, ls[l]->x);
    marks[l]->report(grid.t0, ls[l]->x, ls[l]->obs);
  }
  double x[batch_kernel::state_size][lanes];
  for (std::size_t i = 1; i <= grid.n; ++i) {
    const double t_prev = grid.t_prev(i), t = grid.t(i), h = grid.h(i);
    for (std::size_t l = 0; l < lanes; ++l) {
      for (std::size_t j = 0; j < sx::count; ++j) x[j][l] = ls[l]->x[j];
    }
    lanes_of.step(t_prev, h, t, x);
    for (std::size_t l = 0; l < lanes; ++l) {
      Lane& lane = *ls[l];
      for (std::size_t j = 0; j < sx::count; ++j) lane.x[j] = x[j][l];
      detail::after_fixed_step(lane.sys, lane.x, grid, i, t, lane.obs, *marks[l], stats[l]);
    }
  }
  for (std::size_t l = 0; l < lanes; ++l) {
    stats[l].rhs_evaluations = 4 * stats[l].steps;
    ls[l]->stats = stats[l];
  }
}

}  // namespace

namespace {

// The configuration parts of batchable(); the rest is BuoyParams::has_fast_path().
// The batch kernel implements the paper's generator law only (docs/model.md §15).
bool fixed_step_threshold(const Config& c) {
  return c.sim.scheme == Scheme::rk4 && c.control.policy == LoadPolicy::threshold &&
         c.generator.model == GeneratorModel::paper &&
         !(c.pto.chain_stiffness > 0.0);  // docs/model.md §16: the compliant chain's own system
}

// BuoyParams::has_fast_path() of the configuration's sea, without loading it: a regular wave is
// one component at wave.depth.
bool fast_path(const Config& c) {
  return c.wave.type == WaveType::regular && c.wave.depth <= 0.0 &&
         c.hydro.drag_model != DragModel::relative;
}

}  // namespace

namespace {

// The cases order[k, end) (at most `lanes`, one step grid) as one group; empty lanes repeat the
// group's first case, their results are dropped.
template <std::size_t lanes>
void run_group(std::span<const Config> configs, const std::vector<std::size_t>& order,
               const std::vector<std::optional<BuoyParams>>& params, std::size_t k, std::size_t end,
               batch_kernel::StepFnT<lanes> step, std::vector<Summary>& out) {
  std::array<std::unique_ptr<Lane>, lanes> owned;
  std::array<Lane*, lanes> ls{};
  for (std::size_t l = 0; l < lanes; ++l) {
    const std::size_t i = order[k + l < end ? k + l : k];
    owned[l] = std::make_unique<Lane>(configs[i], *params[i]);
    ls[l] = owned[l].get();
  }
  integrate_lanes<lanes>(ls, step);
  for (std::size_t l = 0; k + l < end; ++l) {
    const Lane& lane = *ls[l];
    Summary& s = out[order[k + l]];
    detail::fill_window_summary<detail::BuoyIdx>(s, lane.obs, lane.sys.params().drive, *lane.config,
                                                 lane.window.start, lane.window.end, lane.stats);
    s.events = lane.sys.event_counts();
    detail::finish_summary(*lane.config, lane.sys, lane.x, lane.obs.peak_speed(), s);
  }
}

// The batchable cases (order, grouped by step grid) in groups of `lanes`, the last one of each grid
// maybe partly empty; a group of at most four cases goes through `step4` (four lanes) if given.
template <std::size_t lanes>
void run_groups(std::span<const Config> configs, const std::vector<std::size_t>& order,
                const std::vector<std::optional<BuoyParams>>& params,
                batch_kernel::StepFnT<lanes> step, batch_kernel::StepFnT<4> step4,
                std::vector<Summary>& out) {
  auto grid_key = [&](std::size_t i) {
    return std::pair{configs[i].sim.duration, configs[i].sim.dt};
  };
  std::size_t k = 0;
  while (k < order.size()) {
    std::size_t end = k + 1;
    while (end < order.size() && end - k < lanes && grid_key(order[end]) == grid_key(order[k])) {
      ++end;
    }
    if (step4 != nullptr && end - k <= 4) {
      run_group<4>(configs, order, params, k, end, step4, out);
    } else {
      run_group<lanes>(configs, order, params, k, end, step, out);
    }
    k = end;
  }
}

}  // namespace

bool batchable(const Config& c) {
  // §14.7: the Cummins runs of the same case (Froude-Krylov, nonlinear hydrostatics, the chain)
  // have a batch of their own (batch_cummins.cpp).
  return fixed_step_threshold(c) && fast_path(c) &&
         (!cummins_active(c) || detail::cummins_batchable(c));
}

std::vector<Summary> simulate_summaries(std::span<const Config> configs) {
  SeaCache seas;
  return simulate_summaries(configs, seas);
}

std::vector<Summary> simulate_summaries(std::span<const Config> configs, SeaCache& seas) {
  std::vector<Summary> out(configs.size());
  std::vector<std::size_t> order;                                 // the batchable cases
  std::vector<std::size_t> cummins;                               // those of §14.7's batch
  std::vector<std::optional<BuoyParams>> params(configs.size());  // derived once per case
  for (std::size_t i = 0; i < configs.size(); ++i) {
    detail::check_buoy_policy(configs[i]);
    BuoyParams p = buoy_params(configs[i], *seas.get(configs[i]));
    const bool is_cummins = cummins_active(configs[i]);
    if (!fixed_step_threshold(configs[i]) ||
        (is_cummins && !detail::cummins_batchable(configs[i]))) {
      out[i] = detail::simulate_params(configs[i], std::move(p), {}).summary;
      continue;
    }
    if (p.has_fast_path()) {
      params[i] = std::move(p);
      (is_cummins ? cummins : order).push_back(i);
    } else {
      out[i] = detail::simulate_params(configs[i], std::move(p), {}).summary;
    }
  }
  // Lanes share the step grid: group by (duration, dt), stably, so the grouping is fixed.
  auto grid_key = [&](std::size_t i) {
    return std::pair{configs[i].sim.duration, configs[i].sim.dt};
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return grid_key(a) < grid_key(b); });
  switch (const batch_kernel::Variant v = batch_kernel::active_variant()) {
    case batch_kernel::Variant::avx512:
      // A group of at most four cases: AVX2's four lanes (AVX-512 VL CPUs have AVX2).
      run_groups<8>(configs, order, params, batch_kernel::rk4_step_avx512,
                    batch_kernel::supported(batch_kernel::Variant::avx2)
                        ? batch_kernel::rk4_step_avx2
                        : nullptr,
                    out);
      break;
    case batch_kernel::Variant::avx2:
    case batch_kernel::Variant::baseline:
      run_groups<4>(configs, order, params,
                    v == batch_kernel::Variant::avx2 ? batch_kernel::rk4_step_avx2
                                                     : batch_kernel::rk4_step_baseline,
                    nullptr, out);
      break;
  }
  if (!cummins.empty()) detail::run_cummins_batch(configs, std::move(cummins), params, out);
  return out;
}

}  // namespace wavebuoy
