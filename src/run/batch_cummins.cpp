// docs/model.md §14.7: the batch of fixed-step Cummins runs, four or eight at once across SIMD
// lanes. The host does, per lane, what the scalar step does around its stages
// (BasicBuoySystem::prepare_fixed_step, the lookup of net_force's one-entry cache for the first
// stage, the re-decision after_fixed_step and the observer); the kernel
// (batch_cummins_kernel.hpp) does the forces, the four stages and the update: the floating-point
// operations of rhs_cummins and of Boost.Odeint's runge_kutta4_classic in the same order. Every
// lane's summary is bit for bit the one simulate() gives.
#include "batch_cummins.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "batch_cummins_kernel.hpp"
#include "batch_kernel.hpp"
#include "batch_lanes.hpp"
#include "cummins_summary.hpp"
#include "run_window.hpp"
#include "simulate_detail.hpp"
#include "wavebuoy/model/integrate.hpp"
#include "wavebuoy/run/inputs.hpp"

namespace wavebuoy {

namespace ck = batch_cummins_kernel;

// BasicBuoySystem<NX>'s constants and discrete state for the kernel, read as its friend.
template <std::size_t lanes, std::size_t NX>
class BuoyLanes::CumminsOf {
 public:
  using System = BasicBuoySystem<NX>;
  using StepFn = ck::StepFnT<lanes>;
  static constexpr std::size_t n_state = sx::count + NX;
  static_assert(NX >= sxc::integrals && n_state <= ck::max_state);

  CumminsOf(const std::array<System*, lanes>& sys, StepFn kernel) : sys_(sys), step_(kernel) {
    const auto& e0 = sys[0]->ext_;
    k_.n_osc = e0.n_osc;
    k_.n_real = e0.n_real;
    k_.n_state = n_state;
    for (std::size_t l = 0; l < lanes; ++l) {
      const System& s = *sys[l];
      const Drivetrain& d = s.p_.drive;
      const auto& e = s.ext_;
      if (!s.fast_path_ || e.c.pto != PtoKind::chain || d.circuit || e.n_osc != k_.n_osc ||
          e.n_real != k_.n_real) {
        throw std::logic_error("batch: a Cummins lane off the batch's case or shape");
      }
      set_buoy_constants(k_, l, s);
      for (std::size_t i = 0; i < k_.n_osc; ++i) {
        k_.osc_sigma[i][l] = e.osc_sigma[i];
        k_.osc_omega[i][l] = e.osc_omega[i];
        k_.osc_c1[i][l] = e.osc_c1[i];
        k_.osc_c2[i][l] = e.osc_c2[i];
      }
      for (std::size_t i = 0; i < k_.n_real; ++i) {
        k_.real_sigma[i][l] = e.real_sigma[i];
        k_.real_c1[i][l] = e.real_c1[i];
      }
    }
  }

  // One step of every lane from t of size h (to t_end on the grid): prepare_fixed_step on the
  // host, the first stage's net_force(t, z, z') (0 when stuck) from its cache where it holds it (as
  // in the scalar step) and else in the kernel, the rest in the kernel; then what the systems hold
  // after the scalar step: the last stage's (t + h, z, z', F) in net_force's cache and its wave as
  // the last one asked, or, for the lanes whose re-decision (after_fixed_step) asks for F at the
  // new state, that F in the cache (its first call computes it, from the wave at t + h).
  void step(double t, double h, double t_end, double (&x)[ck::max_state][lanes]) {
    ck::StepStateT<lanes> st;
    for (std::size_t l = 0; l < lanes; ++l) {
      System& s = *sys_[l];
      s.prepare_fixed_step(t, h);
      const Mode mode = s.mode_;
      if (mode == Mode::sliding) throw std::logic_error("batch: sliding in the fixed-step scheme");
      const bool stuck = mode == Mode::stuck;
      st.stuck[l] = stuck ? -1 : 0;
      st.free[l] = mode == Mode::free ? -1 : 0;
      st.coupled[l] = mode == Mode::coupled ? -1 : 0;
      st.spinning[l] = mode == Mode::free && !s.shaft_stopped_ ? -1 : 0;
      st.c[l] = s.load_ ? 1.0 : 0.0;
      const double z = x[sx::z][l], v = stuck ? 0.0 : x[sx::v][l];
      const bool cached = t == s.cache_t_ && z == s.cache_z_ && v == s.cache_v_;
      st.cached[l] = cached ? -1 : 0;
      st.f0[l] = cached ? s.cache_net_ : 0.0;
      st.eta0[l] = s.stage_eta_[0];
      st.eta_mid[l] = s.stage_eta_[1];
      st.eta_end[l] = s.stage_eta_[2];
    }
    ck::StepOutT<lanes> out;
    step_(k_, st, x, h, out);
    const double t4 = t + h;  // runge_kutta4_classic's last stage time
    // The re-decision's wave_at(t_end) finds the last stage time (BasicBuoySystem::wave_at).
    const bool end_is_stage = std::abs(t_end - t4) <= 1e-15 * (1.0 + std::abs(t_end));
    for (std::size_t l = 0; l < lanes; ++l) {
      System& s = *sys_[l];
      s.wave_t_ = t4;
      s.wave_eta_ = s.stage_eta_[2];
      s.wave_eta_row_ = 2;
      if (end_is_stage && out.asks[l] != 0) {
        s.cache_t_ = t_end;
        s.cache_z_ = x[sx::z][l];
        s.cache_v_ = s.mode_ == Mode::stuck ? 0.0 : x[sx::v][l];
        s.cache_net_ = out.f_end[l];
      } else {
        s.cache_t_ = t4;
        s.cache_z_ = out.z4[l];
        s.cache_v_ = out.v4[l];
        s.cache_net_ = out.f4[l];
      }
    }
  }

 private:
  std::array<System*, lanes> sys_;
  ck::ConstantsT<lanes> k_{};
  StepFn step_;
};

namespace {

// One Cummins run of the batch: the system, its state, window, observer (simulate_cummins's).
template <std::size_t NX>
using CumminsLane = LaneOf<BasicBuoySystem<NX>>;

// integrate_fixed_rk4's loop for `lanes` runs of one step grid, the steps on lanes.
template <std::size_t lanes, std::size_t NX>
void integrate_cummins_lanes(const std::array<CumminsLane<NX>*, lanes>& ls,
                             ck::StepFnT<lanes> step) {
  constexpr std::size_t n = sx::count + NX;
  std::array<BasicBuoySystem<NX>*, lanes> sys{};
  for (std::size_t l = 0; l < lanes; ++l) sys[l] = &ls[l]->sys;
  BuoyLanes::CumminsOf<lanes, NX> lanes_of(sys, step);
  const detail::FixedGrid grid(ls[0]->opt);  // the lanes share t0, t1 and dt
  std::array<std::optional<detail::MarkCursor>, lanes> marks;
  std::array<IntegrationStats, lanes> stats{};
  for (std::size_t l = 0; l < lanes; ++l) {
    marks[l].emplace(ls[l]->opt);
    ls[l]->obs.point(grid.t0, ls[l]->x);
    marks[l]->report(grid.t0, ls[l]->x, ls[l]->obs);
  }
  double x[ck::max_state][lanes];
  for (std::size_t i = 1; i <= grid.n; ++i) {
    const double t_prev = grid.t_prev(i), t = grid.t(i), h = grid.h(i);
    for (std::size_t l = 0; l < lanes; ++l) {
      for (std::size_t j = 0; j < n; ++j) x[j][l] = ls[l]->x[j];
    }
    lanes_of.step(t_prev, h, t, x);
    for (std::size_t l = 0; l < lanes; ++l) {
      CumminsLane<NX>& lane = *ls[l];
      for (std::size_t j = 0; j < n; ++j) lane.x[j] = x[j][l];
      detail::after_fixed_step(lane.sys, lane.x, grid, i, t, lane.obs, *marks[l], stats[l]);
    }
  }
  for (std::size_t l = 0; l < lanes; ++l) {
    stats[l].rhs_evaluations = 4 * stats[l].steps;
    ls[l]->stats = stats[l];
  }
}

// A prepared case: its Cummins options and the state room it needs.
struct Prepared {
  std::size_t index;
  CumminsParams cp;
  std::size_t nx, n_osc, n_real;
};

// The cases cases[k, end) (at most `lanes`, one step grid and shape) as one group; empty lanes
// repeat the group's first case, their results are dropped.
template <std::size_t lanes, std::size_t NX>
void run_group(std::span<const Config> configs, const std::vector<Prepared>& cases,
               std::vector<std::optional<BuoyParams>>& params, std::size_t k, std::size_t end,
               ck::StepFnT<lanes> step, std::vector<Summary>& out) {
  std::array<std::unique_ptr<CumminsLane<NX>>, lanes> owned;
  std::array<CumminsLane<NX>*, lanes> ls{};
  for (std::size_t l = 0; l < lanes; ++l) {
    const Prepared& c = cases[k + l < end ? k + l : k];
    owned[l] = std::make_unique<CumminsLane<NX>>(configs[c.index], *params[c.index], c.cp);
    ls[l] = owned[l].get();
  }
  integrate_cummins_lanes<lanes, NX>(ls, step);
  for (std::size_t l = 0; k + l < end; ++l) {
    const CumminsLane<NX>& lane = *ls[l];
    Summary& s = out[cases[k + l].index];
    detail::fill_window_summary<detail::BuoyIdx>(s, lane.obs, lane.sys.params().drive, *lane.config,
                                                 lane.window.start, lane.window.end, lane.stats);
    s.events = lane.sys.event_counts();
    detail::fill_cummins_summary(s, lane.sys, *lane.sys.cummins_params(), lane.obs.start(),
                                 lane.obs.end(), lane.window.start, lane.window.end);
    detail::finish_summary(*lane.config, lane.sys, lane.x, lane.obs.peak_speed(), s);
  }
}

template <std::size_t lanes>
void run_group_nx(std::span<const Config> configs, const std::vector<Prepared>& cases,
                  std::vector<std::optional<BuoyParams>>& params, std::size_t k, std::size_t end,
                  ck::StepFnT<lanes> step, std::vector<Summary>& out) {
  switch (cases[k].nx) {
    case sxc::integrals:
      return run_group<lanes, sxc::integrals>(configs, cases, params, k, end, step, out);
    case sxc::integrals + 4:
      return run_group<lanes, sxc::integrals + 4>(configs, cases, params, k, end, step, out);
    case sxc::integrals + 8:
      return run_group<lanes, sxc::integrals + 8>(configs, cases, params, k, end, step, out);
    default:
      return run_group<lanes, sxc::integrals + 16>(configs, cases, params, k, end, step, out);
  }
}

// The cases (grouped by step grid and shape) in groups of `lanes`, the last one of each key maybe
// partly empty; a group of at most four cases goes through `step4` (four lanes) if given.
template <std::size_t lanes>
void run_groups(std::span<const Config> configs, const std::vector<Prepared>& cases,
                std::vector<std::optional<BuoyParams>>& params, ck::StepFnT<lanes> step,
                ck::StepFnT<4> step4, std::vector<Summary>& out) {
  auto key = [&](const Prepared& c) {
    const Config& cf = configs[c.index];
    return std::tuple{cf.sim.duration, cf.sim.dt, c.nx, c.n_osc, c.n_real};
  };
  std::size_t k = 0;
  while (k < cases.size()) {
    std::size_t end = k + 1;
    while (end < cases.size() && end - k < lanes && key(cases[end]) == key(cases[k])) ++end;
    if (step4 != nullptr && end - k <= 4) {
      run_group_nx<4>(configs, cases, params, k, end, step4, out);
    } else {
      run_group_nx<lanes>(configs, cases, params, k, end, step, out);
    }
    k = end;
  }
}

// The state room of simulate_cummins_params for a radiation order (0 if above 16).
std::size_t room(std::size_t order) {
  if (order == 0) return sxc::integrals;
  if (order <= 4) return sxc::integrals + 4;
  if (order <= 8) return sxc::integrals + 8;
  if (order <= 16) return sxc::integrals + 16;
  return 0;
}

}  // namespace

bool detail::cummins_batchable(const Config& c) {
  return c.hydro.excitation == ExcitationModel::froude_krylov &&
         c.hydro.hydrostatics == Hydrostatics::nonlinear && c.pto.type == PtoKind::chain;
}

void detail::run_cummins_batch(std::span<const Config> configs, std::vector<std::size_t> order,
                               std::vector<std::optional<BuoyParams>>& params,
                               std::vector<Summary>& out) {
  std::vector<Prepared> cases;
  cases.reserve(order.size());
  for (std::size_t i : order) {
    CumminsParams cp = cummins_params(configs[i], params[i]->sea);
    const std::size_t nx = room(cp.radiation.order());
    if (nx == 0) {  // above 16 states: simulate_cummins_params's ConfigError
      out[i] = detail::simulate_params(configs[i], std::move(*params[i]), {}).summary;
      continue;
    }
    std::size_t n_osc = 0;
    for (const RadiationMode& m : cp.radiation.modes) n_osc += m.omega > 0.0 ? 1 : 0;
    const std::size_t n_real = cp.radiation.modes.size() - n_osc;
    cases.push_back(Prepared{i, std::move(cp), nx, n_osc, n_real});
  }
  // Lanes share the step grid and the realisation's shape: group by them, stably.
  auto key = [&](const Prepared& c) {
    const Config& cf = configs[c.index];
    return std::tuple{cf.sim.duration, cf.sim.dt, c.nx, c.n_osc, c.n_real};
  };
  std::stable_sort(cases.begin(), cases.end(),
                   [&](const Prepared& a, const Prepared& b) { return key(a) < key(b); });
  switch (const batch_kernel::Variant v = batch_kernel::active_variant()) {
    case batch_kernel::Variant::avx512:
      run_groups<8>(
          configs, cases, params, ck::rk4_step_avx512,
          batch_kernel::supported(batch_kernel::Variant::avx2) ? ck::rk4_step_avx2 : nullptr, out);
      break;
    case batch_kernel::Variant::avx2:
    case batch_kernel::Variant::baseline:
      run_groups<4>(configs, cases, params,
                    v == batch_kernel::Variant::avx2 ? ck::rk4_step_avx2 : ck::rk4_step_baseline,
                    nullptr, out);
      break;
  }
}

}  // namespace wavebuoy
