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
      set_buoy_constants(k_, l, s);
      k_.m[l] = s.p_.m;
      k_.on_rpm[l] = s.p_.relay.on_rpm;
      k_.off_rpm[l] = s.p_.relay.off_rpm;
      k_.rest_tolerance[l] = s.rest_tolerance_;
      k_.z_bound[l] = s.z_bound_;
      k_.omega_L[l] = s.omega_L_;
      k_.bare_threshold[l] = s.relay_active() && !s.p_.relay.has_hysteresis() ? -1 : 0;
      st_.amplitude[l] = s.p_.sea.components[0].amplitude;
      for (std::size_t j = 0; j < 3; ++j) st_.ramp[j][l] = 1.0;
      resync_[l] = true;
      resync(l);
    }
  }

  // One step of every lane from t (BuoySystem::prepare_fixed_step's bookkeeping here, its rotation
  // and wave in the kernel), and the re-decision after it where the mode holds. Returns the
  // kernel's outputs: the `steady` lanes are done (their relay and chatter flag set; the caller
  // gives their observer its point), the others must call settle() and then the scalar
  // re-decision, after which resync() reads their discrete state back.
  //
  // The start force is the one the scalar step would use: BuoySystem::net_force's cache holds F at
  // the last (t, z, z') asked, and the scalar re-decision of a coupled or stuck lane asks for F at
  // the new state (the kernel's end_force), so the next step starts from it. A free lane starts
  // from F at the new wave: the same F where the rotation continues and no ramp scales the wave.
  const batch_kernel::StepOutT<lanes>& step(double t, double h, double t_end,
                                            double (&x)[batch_kernel::state_size][lanes]) {
    batch_kernel::StepStateT<lanes>& st = st_;
    // BuoySystem::prepare_fixed_step, the same decisions: the lanes share the step grid.
    if (h != rotor_h_) {
      for (std::size_t l = 0; l < lanes; ++l) {
        const WaveComponent& c = sys_[l]->p_.sea.components[0];
        st.rotor_cos[l] = std::cos(c.omega * (0.5 * h));
        st.rotor_sin[l] = std::sin(c.omega * (0.5 * h));
      }
      rotor_h_ = h;
    }
    times_ = {t, t + 0.5 * h, t + 1.0 * h};
    const bool continue_rotation =
        rotor_steps_ < 32 && h == rotor_h_ && std::abs(t - rotor_t_end_) <= 1e-15 * (1.0 + t);
    rotor_steps_ = continue_rotation ? rotor_steps_ + 1 : 0;
    for (std::size_t l = 0; l < lanes; ++l) {
      const BuoySystem& s = *sys_[l];
      const Sea& sea = s.p_.sea;
      if (continue_rotation) {
        st.s0[l] = out_.s_end[l];
        st.c0[l] = out_.c_end[l];
      } else {
        const WaveComponent& c = sea.components[0];
        const double ph = c.omega * t + c.phase;
        st.s0[l] = std::sin(ph);
        st.c0[l] = std::cos(ph);
      }
      const bool unscaled = st.ramp[2][l] == 1.0;  // the last step's wave at its end
      const bool ramping = sea.ramp.duration > 0.0 && t < sea.ramp.duration;
      for (std::size_t j = 0; j < 3; ++j) {
        st.ramp[j][l] = ramping ? sea.ramp.value(times_[j]) : 1.0;
      }
      if (resync_[l]) {
        resync_[l] = false;
        const Mode mode = s.mode_;
        const double z = x[sx::z][l], v = mode == Mode::stuck ? 0.0 : x[sx::v][l];
        const bool cached = t == s.cache_t_ && z == s.cache_z_ && v == s.cache_v_;
        st.cached[l] = cached ? -1 : 0;
        st.cached_force[l] = cached ? s.cache_net_ : 0.0;
      } else if (st.free[l] && !(continue_rotation && unscaled && st.ramp[0][l] == 1.0)) {
        st.cached[l] = 0;  // a free lane whose wave at t differs from the last step's end
      }
    }
    // The re-decision's wave_at(t_end) finds the last stage time (BuoySystem::wave_at).
    end_is_stage_ = std::abs(t_end - times_[2]) <= 1e-15 * (1.0 + std::abs(t_end));
    track_.t_end = t_end;
    track_.end_is_stage = end_is_stage_;
    step_(k_, st, x, h, out_, track_);
    rotor_t_end_ = times_[2];
    for (std::size_t l = 0; l < lanes; ++l) {
      if (!out_.steady[l]) continue;
      // BuoySystem::after_fixed_step's relay and, coupled, its chatter rule (§5.1).
      BuoySystem& s = *sys_[l];
      s.set_load(out_.load_on[l] != 0);
      st.c[l] = s.load_ ? 1.0 : 0.0;
      if (st.coupled[l]) {
        s.chatter_ = out_.chattering[l] != 0;
        st.chattering[l] = out_.chattering[l];
      }
      // The next start force: F at the new state (a free lane's, if its wave is the same).
      st.cached[l] = -1;
      st.cached_force[l] = out_.end_force[l];
    }
    return out_;
  }

  // Before the scalar re-decision of lane l (not steady) after step(): what the system would hold
  // after the scalar step, the wave at the stage times and, where the re-decision asks for F at the
  // new state, that F in BuoySystem::net_force's cache.
  void settle(std::size_t l, const BuoyState& x) {
    BuoySystem& s = *sys_[l];
    s.stage_t_ = times_;
    s.stage_eta_ = {out_.stage_eta[0][l], out_.stage_eta[1][l], out_.stage_eta[2][l]};
    s.wave_t_ = std::numeric_limits<double>::quiet_NaN();
    const double v = x[sx::v];
    if (end_is_stage_ && (st_.stuck[l] || (st_.coupled[l] && v > 0.0))) {
      s.cache_t_ = track_.t_end;
      s.cache_z_ = x[sx::z];
      s.cache_v_ = st_.stuck[l] ? 0.0 : v;
      s.cache_net_ = out_.end_force[l];
    }
    resync_[l] = true;
  }
  // After the scalar re-decision of lane l: its discrete state for the kernel.
  batch_kernel::TrackT<lanes>& track() { return track_; }
  void resync(std::size_t l) {
    const BuoySystem& s = *sys_[l];
    const Mode mode = s.mode_;
    if (mode == Mode::sliding) throw std::logic_error("batch: sliding in the fixed-step scheme");
    st_.stuck[l] = mode == Mode::stuck ? -1 : 0;
    st_.free[l] = mode == Mode::free ? -1 : 0;
    st_.coupled[l] = mode == Mode::coupled ? -1 : 0;
    st_.spinning[l] = mode == Mode::free && !s.shaft_stopped_ ? -1 : 0;
    st_.c[l] = s.load_ ? 1.0 : 0.0;
    st_.chattering[l] = s.chatter_ ? -1 : 0;
  }

 private:
  std::array<BuoySystem*, lanes> sys_;
  batch_kernel::ConstantsT<lanes> k_{};
  StepFn step_;
  batch_kernel::StepStateT<lanes> st_{};
  batch_kernel::StepOutT<lanes> out_{};
  batch_kernel::TrackT<lanes> track_{};
  std::array<bool, lanes> resync_{};
  std::array<double, 3> times_{};
  bool end_is_stage_ = false;
  // BuoySystem::prepare_fixed_step's rotation state (rotor_*), shared by the lanes (s_end, c_end
  // in out_).
  double rotor_h_ = std::numeric_limits<double>::quiet_NaN();
  double rotor_t_end_ = std::numeric_limits<double>::quiet_NaN();
  int rotor_steps_ = 32;
};

namespace {

using Observer = detail::WindowObserver<BuoySystem, BuoyState>;

// A lane's PointTracking (WindowObserver::point's state) in the kernel's layout and back: the
// kernel runs the observer's point of the steady lanes (batch_kernel::TrackT), a lane's own
// WindowObserver holds it around the lane's scalar steps and at the end.
template <std::size_t lanes>
struct TrackingLanes {
  static void load(batch_kernel::TrackT<lanes>& k, std::size_t l, const Observer& obs,
                   const detail::PointTracking& p) {
    k.ws[l] = obs.window_start();
    k.we[l] = obs.window_end();
    load(k.tension, l, p.tension);
    load(k.rpm, l, p.rpm);
    k.peak_speed[l] = p.peak_speed;
    k.last_t[l] = p.last_t;
    for (std::size_t m = 0; m < 3; ++m) k.mode_time[m][l] = p.mode_time[m];
  }
  static void store(const batch_kernel::TrackT<lanes>& k, std::size_t l, detail::PointTracking& p) {
    store(k.tension, l, p.tension);
    store(k.rpm, l, p.rpm);
    p.peak_speed = k.peak_speed[l];
    p.last_t = k.last_t[l];
    for (std::size_t m = 0; m < 3; ++m) p.mode_time[m] = k.mode_time[m][l];
  }

 private:
  static void load(batch_kernel::PeaksT<lanes>& q, std::size_t l, const detail::PeakTracker& p) {
    q.t0[l] = p.t0_, q.t1[l] = p.t1_, q.t2[l] = p.t2_;
    q.v0[l] = p.v0_, q.v1[l] = p.v1_, q.v2[l] = p.v2_;
    q.peak[l] = p.peak_;
    q.m2[l] = static_cast<std::int64_t>(p.m2_);
    q.n[l] = p.n_;
  }
  static void store(const batch_kernel::PeaksT<lanes>& q, std::size_t l, detail::PeakTracker& p) {
    p.t0_ = q.t0[l], p.t1_ = q.t1[l], p.t2_ = q.t2[l];
    p.v0_ = q.v0[l], p.v1_ = q.v1[l], p.v2_ = q.v2[l];
    p.peak_ = q.peak[l];
    p.m2_ = static_cast<Mode>(q.m2[l]);
    p.n_ = static_cast<int>(q.n[l]);
  }
};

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
  // The lanes' states, structure of arrays; a lane's BuoyState is a copy, written back after a
  // scalar re-decision.
  double x[batch_kernel::state_size][lanes];
  for (std::size_t l = 0; l < lanes; ++l) {
    for (std::size_t j = 0; j < sx::count; ++j) x[j][l] = ls[l]->x[j];
  }
  using Tracking = TrackingLanes<lanes>;
  batch_kernel::TrackT<lanes>& track = lanes_of.track();
  for (std::size_t l = 0; l < lanes; ++l)
    Tracking::load(track, l, ls[l]->obs, ls[l]->obs.tracking());
  for (std::size_t i = 1; i <= grid.n; ++i) {
    const double t_prev = grid.t_prev(i), t = grid.t(i), h = grid.h(i);
    // The step, and detail::after_fixed_step of the steady lanes (the re-decision having changed
    // nothing but the relay, the chatter flag and a coupled shaft's omega, in x; the observer's
    // point in the kernel).
    const auto& out = lanes_of.step(t_prev, h, t, x);
    for (std::size_t l = 0; l < lanes; ++l) {
      Lane& lane = *ls[l];
      if (out.steady[l]) {
        ++stats[l].steps;
        if (marks[l]->due(t)) {
          for (std::size_t j = 0; j < sx::count; ++j) lane.x[j] = x[j][l];
          marks[l]->report(t, lane.x, lane.obs);
        }
        continue;
      }
      for (std::size_t j = 0; j < sx::count; ++j) lane.x[j] = x[j][l];
      lanes_of.settle(l, lane.x);
      Tracking::store(track, l, lane.obs.tracking());
      detail::after_fixed_step(lane.sys, lane.x, grid, i, t, lane.obs, *marks[l], stats[l]);
      Tracking::load(track, l, lane.obs, lane.obs.tracking());
      lanes_of.resync(l);
      for (std::size_t j = 0; j < sx::count; ++j) x[j][l] = lane.x[j];
    }
  }
  for (std::size_t l = 0; l < lanes; ++l) {
    Tracking::store(track, l, ls[l]->obs.tracking());
    for (std::size_t j = 0; j < sx::count; ++j) ls[l]->x[j] = x[j][l];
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
