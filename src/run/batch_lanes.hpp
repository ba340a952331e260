// The SIMD batches' access to the systems (private header): BasicBuoySystem befriends BuoyLanes,
// and its members share the friendship. Of<lanes> (batch.cpp) holds the paper's system
// (BuoySystem) on lanes, CumminsOf<lanes, NX> (batch_cummins.cpp) the Cummins systems
// (BasicBuoySystem<NX>, docs/model.md §14); LaneOf<System> is one run of either batch.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <utility>

#include "run_window.hpp"
#include "simulate_detail.hpp"
#include "wavebuoy/config/config.hpp"
#include "wavebuoy/model/buoy_system.hpp"
#include "wavebuoy/model/hydro.hpp"
#include "wavebuoy/model/integrate.hpp"

namespace wavebuoy {

class BuoyLanes {
 public:
  template <std::size_t lanes>
  class Of;
  template <std::size_t lanes, std::size_t NX>
  class CumminsOf;

  // Lane l of a kernel's constants K (either kernel's ConstantsT: the same names) from a system's
  // forces and drivetrain (docs/model.md §1, §3, §4).
  template <class K, std::size_t NX>
  static void set_buoy_constants(K& k, std::size_t l, const BasicBuoySystem<NX>& s) {
    const Drivetrain& d = s.p_.drive;
    k.R[l] = s.p_.R;
    k.sphere[l] = hydro::sphere_volume(s.p_.R);
    k.pi_rr[l] = hydro::pi * s.p_.R * s.p_.R;
    k.rho_g[l] = s.rho_g_;
    k.weight[l] = s.weight_;
    k.fk_scale[l] = s.fk_scale_;
    k.drag_scale[l] = s.drag_scale_;
    k.inv_m[l] = s.inv_m_;
    k.inv_inertia[l] = s.inv_inertia_;
    k.inv_coupled_mass[l] = s.inv_coupled_mass_;
    k.k[l] = s.k0_;
    k.T0[l] = s.p_.T0;
    k.G[l] = d.G;
    k.inertia[l] = d.inertia;
    k.friction[l] = d.friction;
    k.back[l] = d.back_torque;
    k.start[l] = d.start_torque;
    k.fk_on[l] = s.p_.froude_krylov ? -1 : 0;
  }
};

// One run of a batch (batch.cpp: the paper's system; batch_cummins.cpp: BasicBuoySystem<NX>): its
// case, system (built from `args`), state, averaging window, integration options with the window's
// marks, observer and statistics, as simulate() sets them up for the fixed-step scheme.
template <class System>
struct LaneOf {
  using State = typename System::State;
  using Observer = detail::WindowObserver<System, State>;
  const Config* config;
  System sys;
  State x;
  detail::RunWindow window;
  std::array<double, 2> marks;
  IntegrationOptions opt;
  Observer obs;
  IntegrationStats stats;

  template <class... Args>
  explicit LaneOf(const Config& c, Args&&... args)
      : config(&c),
        sys(std::forward<Args>(args)...),
        x(sys.initial_state()),
        window(detail::run_window(c)),
        marks{window.start, window.end},
        obs(sys, window.start, window.end, nullptr, sx::v) {
    opt.t0 = 0.0;
    opt.t1 = window.duration;
    opt.dt = std::min(c.sim.dt, window.duration);
    opt.marks = marks;
  }
  LaneOf(const LaneOf&) = delete;
  LaneOf& operator=(const LaneOf&) = delete;
};

}  // namespace wavebuoy
