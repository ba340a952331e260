// docs/model.md §4–§5, §14: the out-of-line members of the hybrid system BasicBuoySystem<NX>
// (private header): buoy_system.cpp instantiates the paper's system (NX = 0) and
// buoy_system_cummins.cpp the Cummins systems, in separate translation units so that the
// compiler's inlining budget for the paper's system is what it was before §14.
#pragma once

#include "wavebuoy/model/buoy_system.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "sea_kernel.hpp"
#include "wavebuoy/errors.hpp"

namespace wavebuoy {

// docs/model.md §3 (relative drag): the vertical particle velocity at the centre or reference
// point z, Wheeler-stretched and clamped to the surface eta, ramp rate included.
template <std::size_t NX>
double BasicBuoySystem<NX>::water_velocity(double t, double z, double eta) const {
  const Sea& sea = p_.sea;
  const double zc = std::min(z, eta);
  const double ramp = sea.ramp.value(t), ramp_rate = sea.ramp.rate(t);
  double w = 0.0;
  for (const auto& c : sea.components) {
    const double ph = c.omega * t + c.phase;
    const double rate = c.amplitude * (ramp * c.omega * std::cos(ph) + ramp_rate * std::sin(ph));
    w += rate * std::exp(c.k * (zc - eta));
  }
  return w;
}

// docs/model.md §3: every force term, for any sea.
template <std::size_t NX>
Forces BasicBuoySystem<NX>::forces(double t, double z, double v) const {
  if (p_.hull) return hull_forces(t, z, v);
  wave_at(t);
  const Sea& sea = p_.sea;
  const double eta = wave_eta_;
  const double R = p_.R;
  Forces f;
  f.eta = eta;
  // docs/model.md §14: linear excitation puts the hydrostatics on the still-water surface.
  bool still_water = false;
  if constexpr (cummins) still_water = ext_.c.excitation == ExcitationModel::linear;
  const double s = std::clamp(still_water ? -z : eta - z, -R, R);
  f.buoyancy = rho_g_ * hydro::submerged_volume(R, s);
  if (p_.froude_krylov && !still_water && sea.components.size() > 1 && sea.depth <= 0.0) {
    // docs/model.md §2.2, §3: the deep-water sum across components by the sea kernel.
    const double zb = z - R;
    const double zt = std::min(eta, z + R);
    if (zt > zb) {
      const double* k_min = scratch(c_k_block);
      f.excitation = kern_->fk_deep(sea.components.size(), scratch(c_k), scratch(c_inv_k), k_min,
                                    k_min + stride_ / sea_kernel::lanes, scratch(wave_eta_row_),
                                    fk_scale_, zt - eta, zt - z, zb - eta, zb - z);
    }
  } else if (p_.froude_krylov && !still_water) {
    const double* eta_i = scratch(wave_eta_row_);
    for (std::size_t i = 0; i < sea.components.size(); ++i) {
      const double k = sea.components[i].k;
      f.excitation +=
          sea.depth > 0.0
              ? hydro::froude_krylov_finite(p_.rho, p_.g, R, z, eta_i[i], eta, k, sea.depth)
              : hydro::froude_krylov_deep(p_.rho, p_.g, R, z, eta_i[i], eta, k);
    }
  }
  const double water_w = p_.drag_relative ? water_velocity(t, z, eta) : 0.0;
  f.drag = hydro::drag(p_.rho, p_.Cd, hydro::projected_area(R, s), v - water_w);
  if constexpr (cummins) {
    // docs/model.md §14: the linear (or scattering) excitation, and the linear restoring force
    // -C33 (z - z_eq) in place of the still-water buoyancy (the weight is balanced at z_eq).
    if (ext_.c.excitation != ExcitationModel::froude_krylov) f.excitation += linear_excitation(t);
    if (ext_.c.hydrostatics == Hydrostatics::linear) {
      f.buoyancy += weight_ - ext_.c.stiffness * (z - z_eq_) -
                    rho_g_ * hydro::submerged_volume(R, std::clamp(-z, -R, R));
    }
  }
  f.net = f.buoyancy + f.excitation + f.drag - weight_;
  return f;
}

// docs/model.md §18: the same terms on an axisymmetric hull, with s = eta - z the water level in
// body coordinates (no clamping: the hull's functions take any s).
template <std::size_t NX>
Forces BasicBuoySystem<NX>::hull_forces(double t, double z, double v) const {
  wave_at(t);
  const hull::Hull& h = *p_.hull;
  const double eta = wave_eta_;
  Forces f;
  f.eta = eta;
  bool still_water = false;
  if constexpr (cummins) still_water = ext_.c.excitation == ExcitationModel::linear;
  const double s = still_water ? -z : eta - z;
  f.buoyancy = rho_g_ * h.submerged_volume(s);
  if (p_.froude_krylov && !still_water && s > h.keel()) {
    const double* eta_i = scratch(wave_eta_row_);
    for (std::size_t i = 0; i < hull_fk_.size(); ++i) {
      f.excitation += hull_fk_[i].force(p_.rho, p_.g, z, eta_i[i], eta);
    }
  }
  const double water_w = p_.drag_relative ? water_velocity(t, z, eta) : 0.0;
  f.drag = hydro::drag(p_.rho, p_.Cd, h.projected_area(s), v - water_w);
  if constexpr (cummins) {
    if (ext_.c.excitation != ExcitationModel::froude_krylov) f.excitation += linear_excitation(t);
    if (ext_.c.hydrostatics == Hydrostatics::linear) {
      f.buoyancy += weight_ - ext_.c.stiffness * (z - z_eq_) - rho_g_ * h.submerged_volume(-z);
    }
  }
  f.net = f.buoyancy + f.excitation + f.drag - weight_;
  return f;
}

// docs/model.md §18: hull_forces()'s terms and their order, for one deep-water component, the axis
// pressure and drag on the buoy's velocity; the segment of the water level is the last call's
// unless the level has left it (no search).
template <std::size_t NX>
double BasicBuoySystem<NX>::hull_net_force(double t, double z, double v) const {
  wave_at(t);
  const double eta = wave_eta_;
  const hull::Hull& h = *p_.hull;
  const double s = eta - z;
  double volume, excitation = 0.0, area;
  if (s > h.keel() && s < h.top()) [[likely]] {
    const std::size_t j = h.segment_near(s, hull_segment_);
    hull_segment_ = j;
    volume = h.submerged_volume_in(s, j);
    if (p_.froude_krylov) {
      excitation = p_.rho * p_.g * scratch(wave_eta_row_)[0] * hull_fk_[0].axis_deep_in(s, j);
    }
    area = h.projected_area_in(s, j);
  } else {  // airborne or fully submerged
    volume = h.submerged_volume(s);
    if (p_.froude_krylov && s > h.keel()) {
      excitation = hull_fk_[0].force(p_.rho, p_.g, z, scratch(wave_eta_row_)[0], eta);
    }
    area = h.projected_area(s);
  }
  return rho_g_ * volume + excitation + hydro::drag(p_.rho, p_.Cd, area, v) - weight_;
}

template <std::size_t NX>
double BasicBuoySystem<NX>::other_net_force(double t, double z, double v) const {
  return hull_fast_ ? hull_net_force(t, z, v) : forces(t, z, v).net;
}

template <std::size_t NX>
BasicBuoySystem<NX>::BasicBuoySystem(BuoyParams params, const CumminsParams& options)
    : DiscreteState(Mode::stuck), p_(std::move(params)) {
  omega_L_ = from_rpm(p_.relay.on_rpm);
  if (const std::size_t n = p_.sea.components.size(); n > 1) {
    // docs/model.md §2.2: the components as rows for the sea kernels, padded with components of
    // zero amplitude (the last k, which keeps their terms finite and the blocks' k range).
    stride_ = sea_kernel::padded(n);
    scratch_heap_.assign(scratch_rows * stride_, 0.0);
    kern_ = &sea_kernel::active();
    double* k = scratch(c_k);
    double* inv_k = scratch(c_inv_k);
    for (std::size_t i = 0; i < stride_; ++i) {
      const WaveComponent& c = p_.sea.components[std::min(i, n - 1)];
      if (i < n) {
        scratch(c_amp)[i] = c.amplitude;
        scratch(c_omega)[i] = c.omega;
        scratch(c_phase)[i] = c.phase;
      }
      k[i] = c.k;
      inv_k[i] = 1.0 / c.k;
    }
    double* k_min = scratch(c_k_block);
    double* k_max = k_min + stride_ / sea_kernel::lanes;
    for (std::size_t b = 0; b < stride_ / sea_kernel::lanes; ++b) {
      const double* kb = k + b * sea_kernel::lanes;
      k_min[b] = *std::min_element(kb, kb + sea_kernel::lanes);
      k_max[b] = *std::max_element(kb, kb + sea_kernel::lanes);
    }
  }
  stage_t_.fill(std::numeric_limits<double>::quiet_NaN());
  rho_g_ = p_.rho * p_.g;
  weight_ = p_.m * p_.g + p_.T0;
  fk_scale_ = -2.0 * hydro::pi * p_.rho * p_.g;
  drag_scale_ = 0.5 * p_.rho * p_.Cd;
  inv_m_ = 1.0 / p_.m;
  inv_inertia_ = 1.0 / p_.drive.inertia;
  inv_coupled_mass_ = 1.0 / coupled_mass(p_.drive, p_.m);
  fast_path_ = p_.has_fast_path();
  if constexpr (cummins) {
    // docs/model.md §14: A_inf is part of the buoy's mass everywhere (free and coupled equations,
    // the clutch force, the plastic merge); the variants of the forces take the general path.
    const std::size_t order = options.radiation.order();
    if (order > max_radiation_order) {
      throw std::invalid_argument(
          fmt::format("a radiation realisation of order {} in a system "
                      "with room for {} states",
                      order, max_radiation_order));
    }
    ext_.c = options;
    ext_.mass = p_.m + options.radiation.added_mass_inf;
    if constexpr (max_radiation_order > 0) {
      for (const RadiationMode& m : options.radiation.modes) {
        if (m.omega > 0.0) {
          ext_.osc_sigma[ext_.n_osc] = m.sigma;
          ext_.osc_omega[ext_.n_osc] = m.omega;
          ext_.osc_c1[ext_.n_osc] = m.c1;
          ext_.osc_c2[ext_.n_osc] = m.c2;
          ++ext_.n_osc;
        } else {
          ext_.real_sigma[ext_.n_real] = m.sigma;
          ext_.real_c1[ext_.n_real] = m.c1;
          ++ext_.n_real;
        }
      }
    }
    inv_m_ = 1.0 / ext_.mass;
    inv_coupled_mass_ = 1.0 / coupled_mass(p_.drive, ext_.mass);
    if (options.hydrostatics != Hydrostatics::nonlinear ||
        options.excitation != ExcitationModel::froude_krylov) {
      fast_path_ = false;
    }
    if (options.excitation != ExcitationModel::froude_krylov &&
        (options.excitation_modulus.size() != p_.sea.components.size() ||
         options.excitation_phase.size() != p_.sea.components.size())) {
      throw std::invalid_argument("linear excitation coefficients for another number of waves");
    }
  } else {
    (void)options;
  }
  k0_ = p_.sea.components.empty() ? 0.0 : p_.sea.components[0].k;
  rest_tolerance_ = 1e-9 * (p_.m * p_.g + p_.T0);
  if (p_.hull) {
    // docs/model.md §18: the hull's equilibrium and its Froude-Krylov tables (one per component,
    // constant for the run).
    z_eq_ = p_.hull->equilibrium_height(p_.rho, p_.g, p_.m, p_.T0);
    hull_fk_.reserve(p_.sea.components.size());
    for (const WaveComponent& c : p_.sea.components) {
      hull_fk_.emplace_back(p_.hull, c.k, p_.sea.depth, p_.fk_pressure);
    }
    // The inline path where the sphere's would be taken (the same conditions, and the Cummins
    // options that keep fast_path_), for the axis pressure in deep water.
    bool lean = p_.hull_fast_path && p_.sea.components.size() == 1 && p_.sea.depth <= 0.0 &&
                !p_.drag_relative && hull_fk_[0].axis_deep();
    if constexpr (cummins) {
      lean = lean && options.hydrostatics == Hydrostatics::nonlinear &&
             options.excitation == ExcitationModel::froude_krylov;
    }
    hull_fast_ = lean;
  } else {
    z_eq_ = hydro::equilibrium_height(p_.rho, p_.g, p_.R, p_.m, p_.T0);
  }
  // Runaway: |z| beyond 100 radii plus ten times the largest wave height plus the depth (never
  // below the former absolute 1 km).
  double height = 0.0;
  for (const WaveComponent& c : p_.sea.components) height += 2.0 * std::abs(c.amplitude);
  const double size = p_.hull ? std::max(p_.hull->max_radius(), p_.hull->height()) : p_.R;
  z_bound_ = std::max(1e3, 100.0 * size + 10.0 * height + p_.sea.depth);
}

// docs/model.md §5: start at static equilibrium, at rest; the drivetrain holds the buoy (stuck).
template <std::size_t NX>
bool BasicBuoySystem<NX>::merge_and_engage(double t, State& x) {
  const Drivetrain& d = p_.drive;
  const Merge mg = plastic_merge(d, buoy_mass(), x[sx::v], x[sx::w]);
  x[sx::e_abs] += mg.work;
  loss_ += mg.loss;
  x[sx::v] = mg.v;
  x[sx::w] = mg.omega;
  const double F = total_force(t, x);
  const double tau = shaft_torque(d, mg.omega, load_ ? 1.0 : 0.0, true);
  if (clutch_force(d, buoy_mass(), inv_coupled_mass_, F, tau) > 0.0) {
    mode_ = Mode::coupled;
    count(EventKind::engage);
    return true;
  }
  return false;
}

template <std::size_t NX>
auto BasicBuoySystem<NX>::initial_state() -> State {
  State x{};
  x[sx::z] = z_eq_;
  mode_ = Mode::stuck;
  shaft_stopped_ = true;
  chatter_ = false;
  load_ = p_.relay.next(false, 0.0);
  events_.fill(0);
  loss_ = 0.0;
  cache_t_ = std::numeric_limits<double>::quiet_NaN();
  wave_t_ = std::numeric_limits<double>::quiet_NaN();
  stage_t_.fill(std::numeric_limits<double>::quiet_NaN());
  base_t_ = std::numeric_limits<double>::quiet_NaN();
  rotor_steps_ = 32;  // the first step starts from an exact sine/cosine
  if constexpr (cummins) {
    // docs/model.md §14: the initial height and speed; without a chain always free.
    if (ext_.c.has_initial_z) x[sx::z] = ext_.c.initial_z;
    x[sx::v] = ext_.c.initial_zdot;
    if (!has_chain()) {
      mode_ = Mode::free;
      load_ = false;
      return x;
    }
    if (x[sx::v] < 0.0) {  // falling: the clutch is open, the shaft at rest
      mode_ = Mode::free;
      return x;
    }
    if (x[sx::v] > 0.0) {  // rising: the clutch catches the shaft at rest (a plastic merge)
      mode_ = Mode::free;
      shaft_stopped_ = false;
      merge_and_engage(0.0, x);
      events_.fill(0);
      return x;
    }
  }
  const double F = total_force_at_rest(0.0, x);
  if (F < -rest_tolerance_) {
    mode_ = Mode::free;  // the wave starts by pulling the surface down: the buoy falls
  } else if (F > p_.drive.G * p_.drive.start_torque) {
    mode_ = Mode::coupled;
    shaft_stopped_ = false;
  }
  return x;
}

// docs/model.md §4 static-friction rule at z' = 0, omega = 0.
template <std::size_t NX>
void BasicBuoySystem<NX>::settle_at_rest(double t, State& x) {
  x[sx::v] = 0.0;
  x[sx::w] = 0.0;
  switch (rest_rule(p_.drive, total_force_at_rest(t, x))) {
    case RestOutcome::stuck:
      mode_ = Mode::stuck;
      shaft_stopped_ = true;
      count(EventKind::stick);
      break;
    case RestOutcome::fall:
      mode_ = Mode::free;
      shaft_stopped_ = true;
      count(EventKind::fall);
      break;
    case RestOutcome::breakaway:
      mode_ = Mode::coupled;
      shaft_stopped_ = false;
      count(EventKind::breakaway);
      break;
  }
  set_load(p_.relay.next(load_, 0.0));
}

// docs/model.md §4 switching rules, applied just past the located root of guard `guard`.
template <std::size_t NX>
void BasicBuoySystem<NX>::handle(int guard, double t, State& x) {
  const Drivetrain& d = p_.drive;
  switch (mode_) {
    case Mode::stuck:
      if (guard == 0) {  // net force turned downward: falls free
        mode_ = Mode::free;
        shaft_stopped_ = true;
        x[sx::v] = 0.0;
        x[sx::w] = 0.0;
        count(EventKind::fall);
      } else {  // F > G T_start: breaks away into coupled motion
        mode_ = Mode::coupled;
        shaft_stopped_ = false;
        x[sx::v] = 0.0;
        x[sx::w] = 0.0;
        count(EventKind::breakaway);
      }
      return;
    case Mode::free:
      if (guard == 0) {
        if (shaft_stopped_) {  // the buoy turns upward against a shaft at rest
          settle_at_rest(t, x);
          return;
        }
        merge_and_engage(t, x);
      } else if (guard == 1) {  // shaft spun down to rest
        loss_ += 0.5 * d.inertia * x[sx::w] * x[sx::w];
        x[sx::w] = 0.0;
        shaft_stopped_ = true;
        count(EventKind::shaft_stop);
      } else {
        set_load(!load_);
      }
      return;
    case Mode::coupled:
      if (guard == 0) {  // clutch force fell to zero: the shaft runs ahead
        mode_ = Mode::free;
        shaft_stopped_ = false;
        count(EventKind::release);
      } else if (guard == 1) {  // buoy speed fell to zero
        loss_ += 0.5 * d.inertia * x[sx::w] * x[sx::w];
        settle_at_rest(t, x);
      } else {
        if (!p_.relay.has_hysteresis()) {
          // docs/model.md §4: a bare threshold traps the relay on RPM = L when the load decelerates
          // and no load accelerates, i.e. the equivalent load fraction c* lies in (0, 1).
          const double F = total_force(t, x);
          const double cs = sliding_load_fraction(d, F, omega_L_);
          if (cs > 0.0 && cs < 1.0) {
            loss_ += 0.5 * d.inertia * (x[sx::w] * x[sx::w] - omega_L_ * omega_L_);
            x[sx::w] = omega_L_;
            x[sx::v] = omega_L_ / d.G;
            mode_ = Mode::sliding;
            count(EventKind::slide_enter);
            return;
          }
        }
        set_load(!load_);
      }
      return;
    case Mode::sliding:
      mode_ = Mode::coupled;
      count(EventKind::slide_exit);
      load_ = guard == 1;  // c* > 1: full load and the RPM rises; c* < 0: no load, it falls
      return;
  }
}

// docs/model.md §2 at the RK4 stage times (the same expressions as Boost.Odeint's stage times,
// t + c dt, so that the lookups in wave_at match exactly): sin/cos at t, then rotations by h/2.
template <std::size_t NX>
void BasicBuoySystem<NX>::prepare_fixed_step(double t, double h) const {
  const Sea& sea = p_.sea;
  const std::size_t n = sea.components.size();
  double* rows = scratch(row0);
  double* rotor_cos_i = scratch(rotor_cos);
  double* rotor_sin_i = scratch(rotor_sin);
  double* s_end = scratch(rotor_s_end);
  double* c_end = scratch(rotor_c_end);
  if (h != rotor_h_) {
    for (std::size_t i = 0; i < n; ++i) {
      rotor_cos_i[i] = std::cos(sea.components[i].omega * (0.5 * h));
      rotor_sin_i[i] = std::sin(sea.components[i].omega * (0.5 * h));
    }
    rotor_h_ = h;
  }
  const std::array<double, 3> times{t, t + 0.5 * h, t + 1.0 * h};
  double r0 = 1.0, r1 = 1.0, r2 = 1.0;
  if (sea.ramp.duration > 0.0 && t < sea.ramp.duration) {
    r0 = sea.ramp.value(times[0]);
    r1 = sea.ramp.value(times[1]);
    r2 = sea.ramp.value(times[2]);
  }
  // Consecutive steps continue the rotation from the previous step's end (it lies within a few
  // ulps of t); an exact sine/cosine every 32 steps keeps the rounding drift below ~1e-14.
  const bool continue_rotation =
      rotor_steps_ < 32 && h == rotor_h_ && std::abs(t - rotor_t_end_) <= 1e-15 * (1.0 + t);
  rotor_steps_ = continue_rotation ? rotor_steps_ + 1 : 0;
  if (n > 1) {
    // Several components: the sea kernel rotates (s_end, c_end), the phases at t.
    if (!continue_rotation) kern_->phases(n, scratch(c_omega), scratch(c_phase), t, s_end, c_end);
    const double ramp[3] = {r0, r1, r2};
    double eta[3];
    kern_->stage(n, scratch(c_amp), rotor_cos_i, rotor_sin_i, s_end, c_end, ramp, rows, stride_,
                 eta);
    rotor_t_end_ = times[2];
    stage_t_ = times;
    stage_eta_ = {eta[0], eta[1], eta[2]};
    wave_t_ = std::numeric_limits<double>::quiet_NaN();  // the stage rows were rewritten
    return;
  }
  double e0 = 0.0, e1 = 0.0, e2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& c = sea.components[i];
    double s0, c0;
    if (continue_rotation) {
      s0 = s_end[i];
      c0 = c_end[i];
    } else {
      const double ph = c.omega * t + c.phase;
      s0 = std::sin(ph);
      c0 = std::cos(ph);
    }
    const double rc = rotor_cos_i[i], rs = rotor_sin_i[i];
    const double s1 = s0 * rc + c0 * rs;
    const double c1 = c0 * rc - s0 * rs;
    const double s2 = s1 * rc + c1 * rs;
    s_end[i] = s2;
    c_end[i] = c1 * rc - s1 * rs;
    const double a0 = r0 * c.amplitude * s0, a1 = r1 * c.amplitude * s1, a2 = r2 * c.amplitude * s2;
    rows[i] = a0;
    rows[n + i] = a1;
    rows[2 * n + i] = a2;
    e0 += a0;
    e1 += a1;
    e2 += a2;
  }
  const std::array<double, 3> eta{e0, e1, e2};
  rotor_t_end_ = times[2];
  stage_t_ = times;
  stage_eta_ = eta;
  wave_t_ = std::numeric_limits<double>::quiet_NaN();  // the stage rows were rewritten
}

// docs/model.md §2: every component's elevation at t, by a rotation from the adaptive step's start
// when t lies within half a radian of phase of it, by its sine otherwise.
template <std::size_t NX>
void BasicBuoySystem<NX>::wave_row(double t) const {
  const std::size_t n = p_.sea.components.size();
  const Sea& sea = p_.sea;
  const double ramp = sea.ramp.value(t);
  double* row = scratch(row3);
  const double* bs = scratch(base_s);
  const double* bc = scratch(base_c);
  const double since_base = t - base_t_;  // NaN without a base: the exact sine
  if (n > 1) {
    wave_eta_ = kern_->row(n, scratch(c_amp), scratch(c_omega), scratch(c_phase), bs, bc, t,
                           since_base, ramp, row);
    wave_eta_row_ = row3;
    wave_t_ = t;
    return;
  }
  double eta = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& c = sea.components[i];
    const double d = c.omega * since_base;
    double s;
    if (std::abs(d) <= 0.5) {  // within the adaptive step: rotate the phase at its start by d
      const detail::SinCos r = detail::small_angle_sincos(d);
      s = bs[i] * r.c + bc[i] * r.s;
    } else {
      s = std::sin(c.omega * t + c.phase);
    }
    const double e = ramp * c.amplitude * s;
    row[i] = e;
    eta += e;
  }
  wave_eta_ = eta;
  wave_eta_row_ = row3;
  wave_t_ = t;
}

// docs/model.md §2 for the adaptive step from t: each component's sine and cosine of its phase
// there.
template <std::size_t NX>
void BasicBuoySystem<NX>::prepare_step(double t) const {
  if (t == base_t_) return;
  const Sea& sea = p_.sea;
  double* bs = scratch(base_s);
  double* bc = scratch(base_c);
  if (sea.components.size() > 1) {
    kern_->phases(sea.components.size(), scratch(c_omega), scratch(c_phase), t, bs, bc);
    base_t_ = t;
    wave_t_ = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  for (std::size_t i = 0; i < sea.components.size(); ++i) {
    const auto& c = sea.components[i];
    const double ph = c.omega * t + c.phase;
    bs[i] = std::sin(ph);
    bc[i] = std::cos(ph);
  }
  base_t_ = t;
  wave_t_ = std::numeric_limits<double>::quiet_NaN();  // the wave at t may now round differently
}

// docs/model.md §5: the paper's fixed-step scheme re-decides the mode and load after each step: the
// rule for stuck, free and a coupled buoy at rest (after_fixed_step has already taken the moving
// coupled buoy and the free steps where only the relay may switch).
template <std::size_t NX>
void BasicBuoySystem<NX>::switch_after_fixed_step(double t, State& x) {
  const Drivetrain& d = p_.drive;
  switch (mode_) {
    case Mode::stuck: {
      const double F = total_force_at_rest(t, x);
      if (F > d.G * d.start_torque) {
        mode_ = Mode::coupled;
        shaft_stopped_ = false;
        count(EventKind::breakaway);
      } else if (F < -rest_tolerance_) {
        mode_ = Mode::free;
        shaft_stopped_ = true;
        count(EventKind::fall);
      }
      break;
    }
    case Mode::free: {
      if (!shaft_stopped_ && x[sx::w] <= 0.0) {
        loss_ += 0.5 * d.inertia * x[sx::w] * x[sx::w];
        x[sx::w] = 0.0;
        shaft_stopped_ = true;
        count(EventKind::shaft_stop);
      }
      const double v = x[sx::v];
      if (v > 0.0 && d.G * v >= x[sx::w]) {
        // Overshoot past the engagement: merge the momenta plastically (docs/model.md §4).
        merge_and_engage(t, x);
        shaft_stopped_ = false;
      }
      break;
    }
    case Mode::coupled:  // at rest (after_fixed_step has taken z' > 0)
      loss_ += 0.5 * d.inertia * x[sx::w] * x[sx::w];
      settle_at_rest(t, x);
      break;
    case Mode::sliding:  // not used by the fixed-step scheme: its relay chatters instead
      mode_ = Mode::coupled;
      break;
  }
  relay_after_fixed_step(x);
}

template <std::size_t NX>
void BasicBuoySystem<NX>::fail_check(double t, const State& x) const {
  const double z = x[sx::z], v = x[sx::v], w = x[sx::w];
  const bool finite = std::isfinite(z) && std::isfinite(v) && std::isfinite(w) &&
                      std::isfinite(x[sx::e_abs]) && std::isfinite(x[sx::q_tension]);
  throw NumericalError(
      t, fmt::format("{} state at t = {:.6g} s: z = {:.6g} m, z' = {:.6g} m/s, omega = {:.6g} "
                     "rad/s, mode = {}, load = {}",
                     finite ? "runaway" : "non-finite", t, z, v, w, mode_name(mode_),
                     load_ ? "on" : "off"));
}

template <std::size_t NX>
Sample BasicBuoySystem<NX>::sample(double t, const State& x) const {
  const Probe p = probe(t, x);
  Sample s;
  s.t = t;
  s.z = x[sx::z];
  s.v = x[sx::v];
  s.omega = p.omega;
  s.mode = mode_;
  s.load = p.load;
  s.tension = p.tension;
  wave_at(t);
  s.eta = wave_eta_;
  s.rpm = to_rpm(s.omega);
  s.power = electrical_power(p_.drive, s.load, s.omega);
  if constexpr (cummins) {
    s.radiation_force = memory_force(x);
    s.pto_force =
        held() ? hold_force(t, x) : pto_force(x[sx::z], mode_ == Mode::stuck ? 0.0 : x[sx::v]);
  }
  return s;
}

// docs/model.md §14: sum ramp(t) a_i |X_i| sin(omega_i t + phi_i + arg X_i) (the wave eta_i = a_i
// sin(omega_i t + phi_i) is a_i cos(omega_i t + phi_i - pi/2) in the database's convention).
template <std::size_t NX>
double BasicBuoySystem<NX>::linear_excitation(double t) const {
  if constexpr (cummins) {
    const Sea& sea = p_.sea;
    double f = 0.0;
    for (std::size_t i = 0; i < sea.components.size(); ++i) {
      const WaveComponent& c = sea.components[i];
      f += c.amplitude * ext_.c.excitation_modulus[i] *
           std::sin(c.omega * t + c.phase + ext_.c.excitation_phase[i]);
    }
    return sea.ramp.value(t) * f;
  } else {
    (void)t;
    return 0.0;
  }
}

}  // namespace wavebuoy
