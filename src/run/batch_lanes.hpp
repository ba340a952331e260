// The SIMD batches' access to the systems (private header): BasicBuoySystem befriends BuoyLanes,
// and its members share the friendship. Of<lanes> (batch.cpp) holds the paper's system
// (BuoySystem) on lanes, CumminsOf<lanes, NX> (batch_cummins.cpp) the Cummins systems
// (BasicBuoySystem<NX>, docs/model.md §14).
#pragma once

#include <cstddef>

#include "wavebuoy/model/buoy_system.hpp"
#include "wavebuoy/model/hydro.hpp"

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

}  // namespace wavebuoy
