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
      const double ramp = s.p_.sea.ramp.duration;
      if (ramp > 0.0) ramp_until_ = std::max(ramp_until_, ramp);
      resync_[l] = true;
      resync(l);
    }
  }

  // Steps i, i + 1, ... of the grid, every lane at once: the first with
  // BuoySystem::prepare_fixed_step's bookkeeping here (its rotation and wave in the kernel), the
  // others, in the same kernel call while every lane stays steady, only where nothing but the
  // kernel would act between them: the wave's rotation continues, no ramp scales it, the step
  // size holds and no lane's mark is due (next_mark, slack: MarkCursor's) before their end.
  // Returns the number of steps taken; out() has the last one's outputs, and its `steady` lanes
  // are done (their relay, chatter flag and observer's point set; the caller reports their marks),
  // the others must call settle() and then the scalar re-decision, after which resync() reads
  // their discrete state back.
  //
  // The start force is the one the scalar step would use: BuoySystem::net_force's cache holds F at
  // the last (t, z, z') asked, and the scalar re-decision of a coupled or stuck lane asks for F at
  // the new state (the kernel's end force), so the next step starts from it. A free lane starts
  // from F at the new wave: the same F where the rotation continues and no ramp scales the wave.
  std::size_t run(const detail::FixedGrid& grid, std::size_t i,
                  const std::array<double, lanes>& next_mark,
                  const std::array<double, lanes>& slack,
                  double (&x)[batch_kernel::state_size][lanes]) {
    batch_kernel::StepStateT<lanes>& st = st_;
    const double t = grid.t_prev(i), h = grid.h(i);
    // BuoySystem::prepare_fixed_step, the same decisions: the lanes share the step grid.
    if (h != rotor_h_) {
      for (std::size_t l = 0; l < lanes; ++l) {
        const WaveComponent& c = sys_[l]->p_.sea.components[0];
        st.rotor_cos[l] = std::cos(c.omega * (0.5 * h));
        st.rotor_sin[l] = std::sin(c.omega * (0.5 * h));
      }
      rotor_h_ = h;
    }
    const bool continue_rotation = continues(t, h);
    rotor_steps_ = continue_rotation ? rotor_steps_ + 1 : 0;
    const bool ramping = t < ramp_until_;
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
      if (ramping || !unit_ramps_) {
        const bool lane_ramping = sea.ramp.duration > 0.0 && t < sea.ramp.duration;
        const std::array<double, 3> times{t, t + 0.5 * h, t + 1.0 * h};
        for (std::size_t j = 0; j < 3; ++j) {
          st.ramp[j][l] = lane_ramping ? sea.ramp.value(times[j]) : 1.0;
        }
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
    unit_ramps_ = !ramping;
    // The run: the first step, then the ones after it that need nothing but the kernel.
    run_.h = h;
    run_.n = 0;
    double tk = t;
    for (std::size_t ik = i;; ++ik) {
      const double t_end = grid.t(ik);
      // The re-decision's wave_at(t_end) finds the last stage time (BuoySystem::wave_at).
      run_.t_end[run_.n] = t_end;
      run_.end_is_stage[run_.n] =
          std::abs(t_end - (tk + 1.0 * h)) <= 1e-15 * (1.0 + std::abs(t_end));
      ++run_.n;
      // (Once a step from t does not ramp, no later one does.)
      if (ramping || ik == grid.n || run_.n == batch_kernel::max_run) break;
      bool due = false;
      for (std::size_t l = 0; l < lanes; ++l) due |= next_mark[l] <= t_end + slack[l];
      const double t_next = grid.t_prev(ik + 1);
      if (due || grid.h(ik + 1) != h ||
          !(rotor_steps_ + run_.n - 1 < 32 && rotation_continues(t_next, tk + 1.0 * h))) {
        break;
      }
      tk = t_next;
    }
    const std::size_t taken = step_(k_, st, x, run_, out_, track_);
    rotor_steps_ += static_cast<int>(taken - 1);
    last_ = taken - 1;
    last_t_ = grid.t_prev(i + last_);
    rotor_t_end_ = last_t_ + 1.0 * h;
    // DiscreteState::set_load of the steady lanes (BuoySystem::after_fixed_step's relay) and
    // their chatter flag (§5.1), as the kernel left them.
    for (std::size_t l = 0; l < lanes; ++l) {
      BuoySystem& s = *sys_[l];
      s.events_[static_cast<std::size_t>(EventKind::load_on)] +=
          static_cast<std::uint64_t>(out_.switched_on[l]);
      s.events_[static_cast<std::size_t>(EventKind::load_off)] +=
          static_cast<std::uint64_t>(out_.switched_off[l]);
      s.load_ = st.c[l] == 1.0;
      s.chatter_ = st.chattering[l] != 0;
    }
    return taken;
  }
  const batch_kernel::StepOutT<lanes>& out() const { return out_; }

  // Before the scalar re-decision of lane l (not steady) after run(): what the system would hold
  // after the scalar step, the wave at the stage times and, where the re-decision asks for F at the
  // new state, that F in BuoySystem::net_force's cache.
  void settle(std::size_t l, const BuoyState& x) {
    BuoySystem& s = *sys_[l];
    const double t = last_t_, h = run_.h;
    s.stage_t_ = {t, t + 0.5 * h, t + 1.0 * h};
    s.stage_eta_ = {out_.stage_eta[0][l], out_.stage_eta[1][l], out_.stage_eta[2][l]};
    s.wave_t_ = std::numeric_limits<double>::quiet_NaN();
    const double v = x[sx::v];
    if (run_.end_is_stage[last_] && (st_.stuck[l] || (st_.coupled[l] && v > 0.0))) {
      s.cache_t_ = run_.t_end[last_];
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
  // BuoySystem::prepare_fixed_step's test that the wave's rotation continues into a step from t
  // (the last one ended at rotor_t_end), and the whole test for a step from t of size h.
  static bool rotation_continues(double t, double rotor_t_end) {
    return std::abs(t - rotor_t_end) <= 1e-15 * (1.0 + t);
  }
  [[nodiscard]] bool continues(double t, double h) const {
    return rotor_steps_ < 32 && h == rotor_h_ && rotation_continues(t, rotor_t_end_);
  }

  std::array<BuoySystem*, lanes> sys_;
  batch_kernel::ConstantsT<lanes> k_{};
  StepFn step_;
  batch_kernel::StepStateT<lanes> st_{};
  batch_kernel::StepOutT<lanes> out_{};
  batch_kernel::TrackT<lanes> track_{};
  batch_kernel::RunT run_{};
  std::size_t last_ = 0;  // the last step taken, in run_
  double last_t_ = 0.0;   // its start
  std::array<bool, lanes> resync_{};
  // The latest ramp's end over the lanes (-infinity without one): a step from t ramps some lane's
  // wave iff t < ramp_until_ (Ramp: duration > 0 and t < duration).
  double ramp_until_ = -std::numeric_limits<double>::infinity();
  bool unit_ramps_ = true;  // st_.ramp is 1 everywhere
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

using Lane = LaneOf<BuoySystem>;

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
  // The lanes' next marks (MarkCursor::due(t) is next_mark <= t + slack), in arrays for run()'s
  // planning, which tests them at every step it adds.
  std::array<double, lanes> next_mark{}, slack{};
  for (std::size_t i = 1; i <= grid.n;) {
    for (std::size_t l = 0; l < lanes; ++l) {
      next_mark[l] = marks[l]->next_mark();
      slack[l] = marks[l]->slack();
    }
    // The steps i to i + taken - 1, and detail::after_fixed_step of the lanes that stayed steady
    // (the re-decision having changed nothing but the relay, the chatter flag and a coupled shaft's
    // omega, in x; the observer's point in the kernel; no mark due before the last step's end).
    const std::size_t taken = lanes_of.run(grid, i, next_mark, slack, x);
    i += taken;
    const std::size_t last = i - 1;
    const double t = grid.t(last);
    const auto& out = lanes_of.out();
    for (std::size_t l = 0; l < lanes; ++l) {
      Lane& lane = *ls[l];
      stats[l].steps += taken - 1;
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
      detail::after_fixed_step(lane.sys, lane.x, grid, last, t, lane.obs, *marks[l], stats[l]);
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
// one component at wave.depth; the sphere with the axis pressure (a hull, docs/model.md §18, takes
// the scalar path).
bool fast_path(const Config& c) {
  return c.wave.type == WaveType::regular && c.wave.depth <= 0.0 &&
         c.hydro.drag_model != DragModel::relative && c.buoy.shape == hull::Shape::sphere &&
         c.hydro.fk_pressure == hull::FkPressure::axis;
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
