// The buoy + drivetrain as a hybrid system (docs/model.md §4–§6): continuous state, right-hand side
// in the current discrete state, guard functions whose sign change is a switching instant, and the
// switching rules. The integrators (integrate.hpp) see only this interface, not the physics.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "wavebuoy/model/cummins.hpp"
#include "wavebuoy/model/drivetrain.hpp"
#include "wavebuoy/model/hull.hpp"
#include "wavebuoy/model/hydro.hpp"
#include "wavebuoy/model/types.hpp"
#include "wavebuoy/model/waves.hpp"

namespace wavebuoy {

namespace sea_kernel {
struct Kernels;  // the per-component work of a sea of several components (src/model/sea_kernel.hpp)
}

// Continuous state: buoy height and speed, shaft speed, and the integrals of docs/model.md §6 that
// are integrated with the same accuracy as the motion (so that windowed means and the energy
// balance are exact to the integration tolerance). Time spent per mode is exact from the event
// times and is kept by the observer; merge losses happen at events and are kept by the system.
namespace sx {
enum : std::size_t {
  z,          // buoy centre above still water [m]
  v,          // dz/dt [m/s]
  w,          // shaft speed omega [rad/s]
  e_abs,      // int (T - T0) z' dt (+ impulsive work of merges) [J]
  q_cw2,      // int c omega^2 dt
  q_w2,       // int omega^2 dt
  q_w,        // int omega dt
  q_tension,  // int T dt
  q_load,     // int c dt (time loaded, c* while sliding)
  count
};
}  // namespace sx
using BuoyState = std::array<double, sx::count>;

// docs/model.md §17.1: a linear PTO has no chain, shaft or relay; its integrals take the chain's
// slots of sx (a Cummins system with pto = linear).
namespace sxl {
enum : std::size_t {
  p_plus = sx::q_cw2,  // int max(F_pto z', 0) dt: absorbed by the PTO [J]
  p_minus = sx::q_w2,  // int max(-F_pto z', 0) dt: sent back into the sea [J]
  t_off = sx::q_w,     // time with the PTO off (declutched) [s]
  t_hold = sx::q_load  // time held (latched) [s]
};
}  // namespace sxl

// docs/model.md §14: the components the Cummins systems (BasicBuoySystem<NX>, NX > 0) add after
// those of sx: three energy integrals, then the radiation states.
namespace sxc {
enum : std::size_t {
  e_net = sx::count,  // int F z' dt, the work of the memoryless forces (F of §3, weight, T0) [J]
  e_rad,              // int F_mem z' dt, the radiated energy [J]
  e_pto,              // int c z'^2 dt, absorbed by the linear PTO's damper [J]
  rad0,               // the first radiation state
  integrals = rad0 - sx::count
};
}  // namespace sxc

// Physical parameters of a run, derived once from a Config (docs/model.md §1).
struct BuoyParams {
  double rho = 997.0, g = 9.81, R = 0.5, m = 200.0, T0 = 100.0, Cd = 0.45;
  bool froude_krylov = true;
  bool drag_relative = false;
  Drivetrain drive;
  LoadRelay relay;
  Sea sea;
  // docs/model.md §18: an axisymmetric hull in place of the sphere of radius R (null: the sphere's
  // closed forms of §3, the paper's path, untouched), and the Froude-Krylov pressure it takes.
  std::shared_ptr<const hull::Hull> hull;
  hull::FkPressure fk_pressure = hull::FkPressure::axis;
  // docs/model.md §18: false sends a hull's run through the general forces() even in the case of
  // its inline fast path (the tests compare the two; the results are the same to rounding).
  bool hull_fast_path = true;

  // (buoy_params() in run/inputs.hpp derives them from a configuration.)
  // The case of the lean net-force path (and of the SIMD batch): one deep-water component, drag
  // on the buoy's velocity.
  [[nodiscard]] bool has_fast_path() const {
    return sea.components.size() == 1 && sea.depth <= 0.0 && !drag_relative && !hull;
  }
};

// Forces on the buoy apart from the clutch (docs/model.md §3).
struct Forces {
  double eta = 0.0;  // free surface at the buoy [m]
  double buoyancy = 0.0;
  double excitation = 0.0;
  double drag = 0.0;
  double net = 0.0;  // F = F_b + F_excite + F_drag - m g - T0
};

// The hybrid system of docs/model.md §4–§6. NX = 0 is the paper's model (BuoySystem: state sx,
// nothing of §14 compiled in); NX > 0 is a Cummins system (docs/model.md §14) with NX extra state
// components: the three energy integrals of sxc and room for NX - 3 radiation states. The
// out-of-line members are instantiated for NX = 0 (buoy_system.cpp) and 3, 7, 11, 19
// (buoy_system_cummins.cpp).
template <std::size_t NX>
class BasicBuoySystem : public DiscreteState {
 public:
  static constexpr bool cummins = NX > 0;
  static_assert(NX == 0 || NX >= sxc::integrals);
  // The most radiation states this instantiation holds.
  static constexpr std::size_t max_radiation_order = cummins ? NX - sxc::integrals : 0;
  using State = std::conditional_t<cummins, std::array<double, sx::count + NX>, BuoyState>;
  static constexpr int max_guards = 3;
  // docs/model.md §14: the fixed-step integrator keeps a Cummins system's RK4 stages in its own
  // frame (integrate_fixed_rk4; the same bits as Odeint's stepper, which the paper's system keeps).
  static constexpr bool local_rk4_stages = cummins;
  using Guards = std::array<double, max_guards>;

  // `options` are used (and their radiation order checked against max_radiation_order: throws
  // std::invalid_argument) only when NX > 0.
  explicit BasicBuoySystem(BuoyParams params, const CumminsParams& options = {});

  [[nodiscard]] const BuoyParams& params() const { return p_; }
  // docs/model.md §18: whether a hull's forces take the inline path (one deep-water component,
  // the axis pressure, drag on the buoy's velocity) rather than the general forces().
  [[nodiscard]] bool hull_fast_path() const { return hull_fast_; }
  [[nodiscard]] double equilibrium_z() const { return z_eq_; }

  // docs/model.md §5: at static equilibrium, at rest, stuck.
  [[nodiscard]] State initial_state();

  // docs/model.md §3: the forces on the buoy apart from the clutch, term by term.
  [[nodiscard]] Forces forces(double t, double z, double v) const;
  // Their sum F (the hot path: cached for the last (t, z, z') asked).
  [[nodiscard]] double net_force(double t, double z, double v) const;

  // docs/model.md §4: right-hand side in the current discrete state (mode and load held fixed).
  void operator()(const State& x, State& dxdt, double t) const;

  // docs/model.md §14: a Cummins system's right-hand side, forced inline (the fixed-step loop's
  // stages call it: see integrate_fixed_rk4); the same as operator().
  [[gnu::always_inline]] void rhs_inline(const State& x, State& dxdt, double t) const {
    if constexpr (cummins) {
      rhs_cummins(x, dxdt, t);
    } else {
      (*this)(x, dxdt, t);
    }
  }

  // Guard functions of the current mode: the mode stays valid while every g_i >= 0.
  // Returns how many are active.
  int guards(const State& x, double t, Guards& g) const;

  // docs/model.md §4 switching rules: guard i has just become negative at t (x is the state there).
  // Updates the discrete state and snaps/merges x as the rules say.
  void handle(int guard, double t, State& x);

  // docs/model.md §5, the paper's scheme: re-decide mode and load after a fixed step (inline: the
  // coupled mode and the free steps that change nothing but the relay; the rest, out of line, in
  // switch_after_fixed_step).
  void after_fixed_step(double t, State& x);
  // docs/model.md §5.1: whether the fixed-step scheme's relay chatters on a bare threshold while
  // coupled (the state the adaptive scheme slides in); the probe then reports the sliding
  // solution's tension. Always false in the adaptive scheme.
  [[nodiscard]] bool chattering() const { return chatter_; }
  // Optional hook of the fixed-step integrator, called before each step from t of size h: the
  // wave at the RK4 stage times t, t + h/2, t + h from one sine/cosine per component (§2).
  void prepare_fixed_step(double t, double h) const;
  // Optional hook of the adaptive integrator, called before each step from t: the sine and cosine
  // of every component's phase at t, from which the wave at the stage (and event) times of the
  // step follows by a rotation (§2; see wave_at).
  void prepare_step(double t) const;

  // Throws NumericalError naming t and the state if the state is non-finite or runaway.
  void check(double t, const State& x) const {
    // Written so that NaN fails every comparison.
    const bool ok = std::abs(x[sx::z]) <= z_bound_ && std::abs(x[sx::v]) <= 1e3 &&
                    std::abs(x[sx::w]) <= 1e6 && std::abs(x[sx::e_abs]) <= 1e300 &&
                    std::abs(x[sx::q_tension]) <= 1e300;
    if (!ok) fail_check(t, x);
  }

  [[nodiscard]] Probe probe(double t, const State& x) const;
  [[nodiscard]] Sample sample(double t, const State& x) const;

  // docs/model.md §14 (Cummins systems; 0 otherwise): the buoy's mass with the infinite-frequency
  // added mass m + A_inf, the memory force F_mem = sum c x over the radiation states, the linear
  // PTO's force c z' + k (z - z_eq), whether there is a chain.
  [[nodiscard]] double buoy_mass() const {
    if constexpr (cummins) {
      return ext_.mass;
    } else {
      return p_.m;
    }
  }
  [[nodiscard]] double memory_force(const State& x) const;
  // The linear PTO's force on its command (docs/model.md §17.1): the law c z' + k (z - z_eq), the
  // commanded force, or 0 (off; and hold, whose force is hold_force()).
  [[nodiscard]] double pto_force(double z, double v) const {
    if constexpr (cummins) {
      if (ext_.c.pto != PtoKind::linear) return 0.0;
      if (ext_.command == PtoCommand::law) [[likely]] {
        return ext_.c.pto_damping * v + ext_.c.pto_stiffness * (z - z_eq_);
      }
      return ext_.command == PtoCommand::force ? ext_.command_force : 0.0;
    } else {
      return 0.0;
    }
  }
  // docs/model.md §17.1: the linear PTO's actuator (Cummins systems with a linear PTO; a no-op
  // otherwise). Set by a controller between steps, at an event or a tick.
  void set_pto_command(PtoCommand command, double force = 0.0) {
    if constexpr (cummins) {
      ext_.command = command;
      ext_.command_force = force;
      cache_t_ = std::numeric_limits<double>::quiet_NaN();
    } else {
      (void)command;
      (void)force;
    }
  }
  [[nodiscard]] PtoCommand pto_command() const {
    if constexpr (cummins) {
      return ext_.command;
    } else {
      return PtoCommand::law;
    }
  }
  [[nodiscard]] double pto_command_force() const {
    if constexpr (cummins) {
      return ext_.command_force;
    } else {
      return 0.0;
    }
  }
  [[nodiscard]] bool held() const { return cummins && pto_command() == PtoCommand::hold; }
  // The force on the buoy at rest at x but the PTO's: what a hold must resist (the PTO force of a
  // held buoy: hold_force()).
  [[nodiscard]] double hold_force(double t, const State& x) const {
    if constexpr (cummins) {
      return net_force_at_rest(t, x[sx::z]) - memory_force(x);
    } else {
      (void)t;
      (void)x;
      return 0.0;
    }
  }
  // docs/model.md §14: the linear excitation force at t (hydro.excitation = linear; what the MPC
  // of §17.4 predicts with).
  [[nodiscard]] double excitation_force(double t) const { return linear_excitation(t); }
  [[nodiscard]] bool has_chain() const {
    if constexpr (cummins) {
      return ext_.c.pto == PtoKind::chain;
    } else {
      return true;
    }
  }
  [[nodiscard]] const CumminsParams* cummins_params() const {
    if constexpr (cummins) {
      return &ext_.c;
    } else {
      return nullptr;
    }
  }

 protected:  // docs/model.md §17.5: ChainActuatedSystem (chain_actuated.hpp) builds on them
  friend class BuoyLanes;  // the SIMD batch of fixed-step runs (src/run/batch.cpp) reads the
                           // constants
  [[nodiscard]] double net_force_at_rest(double t, double z) const { return net_force(t, z, 0.0); }
  // The force on the buoy apart from the clutch: F of §3 less, in a Cummins system, F_mem and the
  // linear PTO's force (docs/model.md §14); at rest z' = 0 (the stuck mode and the rest rule).
  [[nodiscard]] double total_force(double t, const State& x) const {
    if constexpr (cummins) {
      const double v = x[sx::v];
      return net_force(t, x[sx::z], v) - memory_force(x) - pto_force(x[sx::z], v);
    } else {
      return net_force(t, x[sx::z], x[sx::v]);
    }
  }
  [[nodiscard]] double total_force_at_rest(double t, const State& x) const {
    if constexpr (cummins) {
      return net_force_at_rest(t, x[sx::z]) - memory_force(x) - pto_force(x[sx::z], 0.0);
    } else {
      return net_force_at_rest(t, x[sx::z]);
    }
  }
  // docs/model.md §14: the right-hand side, guards, probe and fixed-step re-decision of a Cummins
  // system (the same rules as the paper's system with m + A_inf and the total force).
  [[gnu::always_inline]] void rhs_cummins(const State& x, State& dx, double t) const;
  void rhs_linear_pto(const State& x, State& dx, double t) const;
  int guards_cummins(const State& x, double t, Guards& g) const;
  [[nodiscard]] double memory_rhs(const State& x, double u, State& dx) const;
  // memory_rhs for n_osc oscillating and n_real real modes (constants where it is inlined).
  [[gnu::always_inline]] double memory_rhs_modes(const State& x, double u, State& dx,
                                                 std::size_t n_osc, std::size_t n_real) const;
  // docs/model.md §14: the linear excitation force sum ramp a_i |X_i| sin(omega_i t + phi_i + arg
  // X_i).
  [[nodiscard]] double linear_excitation(double t) const;
  [[nodiscard]] double sliding_fraction(double t, const State& x) const;
  [[noreturn]] void fail_check(double t, const State& x) const;
  void switch_after_fixed_step(double t, State& x);
  void relay_after_fixed_step(const State& x) { set_load(p_.relay.next(load_, to_rpm(x[sx::w]))); }
  void settle_at_rest(double t, State& x);  // static-friction rule at z' = 0, omega = 0
  // docs/model.md §4: the plastic merge of the buoy and the shaft, then the clutch engages if it
  // pulls. Returns whether it engaged.
  bool merge_and_engage(double t, State& x);
  [[nodiscard]] bool relay_active() const { return p_.relay.on_rpm > 0.0; }

  BuoyParams p_;
  double omega_L_ = 0.0;           // threshold speed [rad/s]
  double rho_g_ = 0.0;             // rho g
  double weight_ = 0.0;            // m g + T0
  double fk_scale_ = 0.0;          // -2 pi rho g
  double drag_scale_ = 0.0;        // rho C_d / 2
  double inv_m_ = 0.0;             // 1 / m
  double inv_inertia_ = 0.0;       // 1 / I
  double inv_coupled_mass_ = 0.0;  // 1 / (m + I G^2)
  double rest_tolerance_ = 0.0;    // force below which "at rest, F = 0" counts as held [N]
  double z_eq_ = 0.0;
  bool shaft_stopped_ = true;  // free mode: shaft at rest (omega held at 0)

  // One-entry cache: the guards and samples are evaluated where the last RHS call was.
  mutable double cache_t_ = std::numeric_limits<double>::quiet_NaN();
  mutable double cache_z_ = 0.0, cache_v_ = 0.0;
  mutable double cache_net_ = 0.0;
  bool fast_path_ = false;  // one deep-water component, drag on the buoy velocity
  double k0_ = 0.0;         // its wavenumber
  // Wave elevation at the last time asked (the RK stages share times).
  void wave_at(double t) const;
  void wave_row(double t) const;  // wave_at's computation, at a time that is no stage time
  mutable double wave_t_ = std::numeric_limits<double>::quiet_NaN();
  mutable double wave_eta_ = 0.0;
  mutable std::size_t wave_eta_row_ = 3;  // the per-component elevations at wave_t_: row(k)
  mutable std::array<double, 3> stage_t_{};
  mutable std::array<double, 3> stage_eta_{};
  mutable double rotor_h_ = std::numeric_limits<double>::quiet_NaN();
  mutable double rotor_t_end_ = std::numeric_limits<double>::quiet_NaN();
  mutable int rotor_steps_ = 32;
  // The adaptive step's start (prepare_step).
  mutable double base_t_ = std::numeric_limits<double>::quiet_NaN();

  // Per-component scratch of the wave, `scratch_rows` rows of n: 0-2 the elevations at the
  // fixed-step stage times, 3 at any other time; then cos and sin of omega_i h / 2, sin and cos at
  // the last fixed step's end, sin and cos at the adaptive step's start. One component (the fast
  // path) keeps it inside the object: heap blocks the stepping loop writes to can 4K-alias the
  // integrator's stack (a false store-to-load dependency that cost up to 40 % of a run). Several
  // components: rows of sea_kernel::padded(n) (zero-amplitude padding), and the components
  // themselves as rows (amplitude, omega, phase, k, 1/k, k's range per block) for the sea kernels
  // (docs/model.md §2.2).
  enum Scratch : std::size_t {
    row0,
    row3 = 3,
    rotor_cos,
    rotor_sin,
    rotor_s_end,
    rotor_c_end,
    base_s,
    base_c,
    inline_rows,
    c_amp = inline_rows,
    c_omega,
    c_phase,
    c_k,
    c_inv_k,
    c_k_block,  // the least k of each block of sea_kernel::lanes, then the largest (§2.2)
    scratch_rows
  };
  [[nodiscard]] double* scratch(std::size_t row) const {
    const std::size_t n = p_.sea.components.size();
    return n <= 1 ? scratch_inline_.data() + row * n : scratch_heap_.data() + row * stride_;
  }
  mutable std::array<double, inline_rows> scratch_inline_{};
  mutable std::vector<double> scratch_heap_;
  // docs/model.md §18: the hull's Froude-Krylov force per wave component (empty for the sphere).
  std::vector<hull::FkComponent> hull_fk_;
  [[nodiscard]] Forces hull_forces(double t, double z, double v) const;
  // docs/model.md §3: the water's vertical velocity for the relative drag at z, surface eta.
  [[nodiscard]] double water_velocity(double t, double z, double eta) const;
  // docs/model.md §18: the hull's lean path, everything it calls inlined into it; and
  // net_force's out-of-line rest: hull_net_force when hull_fast_, else forces().net.
  [[nodiscard, gnu::flatten]] double hull_net_force(double t, double z, double v) const;
  [[nodiscard]] double other_net_force(double t, double z, double v) const;
  // The runaway bound on |z| (check): relative to the body and the wave, set by the constructor
  // (last, so that no member of the hot path moves).
  double z_bound_ = 1e3;
  // docs/model.md §5.1: the fixed-step scheme's relay chatters (see chattering()).
  bool chatter_ = false;
  // docs/model.md §5.1: after a coupled fixed step in which the relay switched (or while it
  // chatters), whether it chatters: a bare threshold and 0 < c* < 1, the condition of §4.4 under
  // which the adaptive scheme slides.
  void update_chatter(double t, const State& x) {
    chatter_ = relay_active() && !p_.relay.has_hysteresis() && [&] {
      const double cs = sliding_fraction(t, x);
      return cs > 0.0 && cs < 1.0;
    }();
  }
  // Several components: the row stride of the scratch and the sea kernels (docs/model.md §2.2).
  std::size_t stride_ = 0;
  const sea_kernel::Kernels* kern_ = nullptr;
  // docs/model.md §18: the hull's inline path (hull_net_force): one deep-water component, the
  // axis pressure, drag on the buoy's velocity; and the segment of the last water level.
  bool hull_fast_ = false;
  mutable std::size_t hull_segment_ = 0;

  // docs/model.md §14, Cummins systems only (after every member of the paper's system, which
  // keeps its layout).
  struct Ext {
    CumminsParams c;
    double mass = 0.0;  // m + A_inf
    // docs/model.md §17.1: the linear PTO's command and commanded force.
    PtoCommand command = PtoCommand::law;
    double command_force = 0.0;
    // The realisation's modes (structure of arrays): oscillating, then real.
    std::size_t n_osc = 0, n_real = 0;
    std::array<double, max_radiation_order> osc_sigma{}, osc_omega{}, osc_c1{}, osc_c2{};
    std::array<double, max_radiation_order> real_sigma{}, real_c1{};
  };
  struct NoExt {};
  [[no_unique_address]] std::conditional_t<cummins, Ext, NoExt> ext_;
};

using BuoySystem = BasicBuoySystem<0>;
// The Cummins systems (docs/model.md §14) with room for NR radiation states.
template <std::size_t NR>
using CumminsSystem = BasicBuoySystem<sxc::integrals + NR>;

// ---------------------------------------------------------------------------------------------
// Inline hot path.

template <std::size_t NX>
inline void BasicBuoySystem<NX>::wave_at(double t) const {
  if (t == wave_t_) return;
  // The fixed-step stage times; the step grid's t0 + i dt differs from the last stage time
  // t0 + (i - 1) dt + dt by rounding only, and gets its wave.
  for (std::size_t k = 0; k < 3; ++k) {
    if (std::abs(t - stage_t_[k]) <= 1e-15 * (1.0 + std::abs(t))) {
      wave_eta_ = stage_eta_[k];
      wave_eta_row_ = k;
      wave_t_ = t;
      return;
    }
  }
  wave_row(t);
}

template <std::size_t NX>
inline double BasicBuoySystem<NX>::net_force(double t, double z, double v) const {
  if (t == cache_t_ && z == cache_z_ && v == cache_v_) return cache_net_;
  double net;
  if (fast_path_) {
    // The same terms as forces(), for the paper's case: one deep-water component.
    wave_at(t);
    const double eta = wave_eta_;
    const double R = p_.R;
    const double s = std::clamp(eta - z, -R, R);
    net = rho_g_ * hydro::submerged_volume(R, s) - weight_;
    if (p_.froude_krylov && eta > z - R) {
      const double k = k0_;
      net += fk_scale_ * eta *
             (hydro::fk_antiderivative(std::min(eta, z + R), z, eta, k) -
              hydro::fk_antiderivative(z - R, z, eta, k));
    }
    net -= drag_scale_ * hydro::projected_area(R, s) * std::abs(v) * v;
  } else {
    // Out of line: a hull's lean path, or forces() (the general sea, finite depth, relative
    // drag); the sphere's lines above keep their code and their inlining.
    net = other_net_force(t, z, v);
  }
  cache_t_ = t;
  cache_z_ = z;
  cache_v_ = v;
  cache_net_ = net;
  return net;
}

template <std::size_t NX>
inline void BasicBuoySystem<NX>::operator()(const State& x, State& dx, double t) const {
  if constexpr (cummins) {
    rhs_cummins(x, dx, t);
    return;
  }
  const Drivetrain& d = p_.drive;
  const double c = load_ ? 1.0 : 0.0;
  dx.fill(0.0);
  switch (mode_) {
    case Mode::stuck: {
      const double F = net_force_at_rest(t, x[sx::z]);
      dx[sx::q_tension] = p_.T0 + F;
      dx[sx::q_load] = c;
      return;
    }
    case Mode::free: {
      const double v = x[sx::v];
      dx[sx::z] = v;
      dx[sx::v] = net_force(t, x[sx::z], v) * inv_m_;
      if (!shaft_stopped_) {
        const double w = x[sx::w];
        dx[sx::w] = -shaft_torque(d, w, c, true) * inv_inertia_;
        dx[sx::q_cw2] = load_integrand(d, c, w);
        dx[sx::q_w2] = w * w;
        dx[sx::q_w] = w;
      }
      dx[sx::q_tension] = p_.T0;
      dx[sx::q_load] = c;
      return;
    }
    case Mode::coupled: {
      const double v = x[sx::v];
      const double w = d.G * v;
      const double F = net_force(t, x[sx::z], v);
      const double tau = shaft_torque(d, w, c, true);
      const double a = coupled_acceleration(d, inv_coupled_mass_, F, tau);
      const double pull = d.G * (d.inertia * d.G * a + tau);  // T - T0
      dx[sx::z] = v;
      dx[sx::v] = a;
      dx[sx::w] = d.G * a;
      dx[sx::e_abs] = pull * v;
      dx[sx::q_cw2] = load_integrand(d, c, w);
      dx[sx::q_w2] = w * w;
      dx[sx::q_w] = w;
      dx[sx::q_tension] = p_.T0 + pull;
      dx[sx::q_load] = c;
      return;
    }
    case Mode::sliding: {
      const double v = x[sx::v];
      const double w = omega_L_;
      const double cs = sliding_fraction(t, x);
      const double pull = d.G * shaft_torque(d, w, cs, true);
      dx[sx::z] = v;
      dx[sx::e_abs] = pull * v;
      dx[sx::q_cw2] = load_integrand(d, cs, w);
      dx[sx::q_w2] = w * w;
      dx[sx::q_w] = w;
      dx[sx::q_tension] = p_.T0 + pull;
      dx[sx::q_load] = cs;
      return;
    }
  }
}

template <std::size_t NX>
inline double BasicBuoySystem<NX>::sliding_fraction(double t, const State& x) const {
  return sliding_load_fraction(p_.drive, total_force(t, x), omega_L_);
}

template <std::size_t NX>
inline Probe BasicBuoySystem<NX>::probe(double t, const State& x) const {
  const Drivetrain& d = p_.drive;
  Probe p;
  p.omega = x[sx::w];
  p.load = load_ ? 1.0 : 0.0;
  if (!has_chain()) {  // docs/model.md §14: no chain, no shaft
    p.omega = 0.0;
    p.load = 0.0;
    return p;
  }
  switch (mode_) {
    case Mode::stuck:
      p.tension = p_.T0 + total_force_at_rest(t, x);
      break;
    case Mode::free:
      p.tension = p_.T0;
      break;
    case Mode::coupled: {
      p.omega = d.G * x[sx::v];
      if (chatter_) [[unlikely]] {  // docs/model.md §5.1: the sliding solution's T0 + G tau
        p.tension = p_.T0 + d.G * shaft_torque(d, omega_L_, sliding_fraction(t, x), true);
        break;
      }
      const double F = total_force(t, x);
      p.tension = p_.T0 + clutch_force(d, buoy_mass(), inv_coupled_mass_, F,
                                       shaft_torque(d, p.omega, p.load, true));
      break;
    }
    case Mode::sliding:
      p.omega = omega_L_;
      p.load = sliding_fraction(t, x);
      p.tension = p_.T0 + d.G * shaft_torque(d, p.omega, p.load, true);
      break;
  }
  return p;
}

template <std::size_t NX>
inline void BasicBuoySystem<NX>::after_fixed_step(double t, State& x) {
  const Drivetrain& d = p_.drive;
  if (!has_chain()) return;  // docs/model.md §14: always free
  switch (mode_) {
    case Mode::free:  // the shaft keeps turning (or stays at rest) and the clutch stays open
      if ((shaft_stopped_ || x[sx::w] > 0.0) && !(x[sx::v] > 0.0 && d.G * x[sx::v] >= x[sx::w])) {
        relay_after_fixed_step(x);
        return;
      }
      break;
    case Mode::coupled: {
      const double v = x[sx::v];
      x[sx::w] = d.G * v;
      if (v <= 0.0) {  // the buoy came to rest: the static-friction rule, out of line
        chatter_ = false;
        switch_after_fixed_step(t, x);
        return;
      }
      // The shaft runs ahead once the clutch force falls to zero.
      const double F = total_force(t, x);
      const double tau = shaft_torque(d, x[sx::w], load_ ? 1.0 : 0.0, true);
      if (clutch_force(d, buoy_mass(), inv_coupled_mass_, F, tau) <= 0.0) {
        mode_ = Mode::free;
        shaft_stopped_ = false;
        chatter_ = false;
        count(EventKind::release);
        relay_after_fixed_step(x);
        return;
      }
      const bool was_on = load_;
      relay_after_fixed_step(x);
      if (chatter_ || load_ != was_on) [[unlikely]]
        update_chatter(t, x);
      return;
    }
    default:
      break;
  }
  switch_after_fixed_step(t, x);
}

template <std::size_t NX>
inline int BasicBuoySystem<NX>::guards(const State& x, double t, Guards& g) const {
  if constexpr (cummins) return guards_cummins(x, t, g);
  const Drivetrain& d = p_.drive;
  const double rpm = to_rpm(x[sx::w]);
  const double load_guard =
      load_ ? rpm - p_.relay.off_rpm : p_.relay.on_rpm - rpm;  // >= 0 while the relay holds
  switch (mode_) {
    case Mode::stuck: {
      const double F = net_force_at_rest(t, x[sx::z]);
      g[0] = F + rest_tolerance_;       // falls free when F < 0
      g[1] = d.G * d.start_torque - F;  // breaks away when F > G T_start
      return 2;
    }
    case Mode::free: {
      g[0] = x[sx::w] - d.G * x[sx::v];        // engages when G z' reaches omega
      g[1] = shaft_stopped_ ? 1.0 : x[sx::w];  // shaft stops
      if (!relay_active() || shaft_stopped_) return 2;
      g[2] = load_guard;
      return 3;
    }
    case Mode::coupled: {
      const double v = x[sx::v];
      const double F = net_force(t, x[sx::z], v);
      g[0] = clutch_force(d, p_.m, inv_coupled_mass_, F,
                          shaft_torque(d, d.G * v, load_ ? 1.0 : 0.0, true));
      g[1] = v;
      if (!relay_active()) return 2;
      g[2] = load_guard;
      return 3;
    }
    case Mode::sliding: {
      const double cs = sliding_fraction(t, x);
      g[0] = cs;
      g[1] = 1.0 - cs;
      return 2;
    }
  }
  return 0;
}

// ---------------------------------------------------------------------------------------------
// docs/model.md §14: the Cummins systems' hot path.

// F_mem = sum c x: the oscillating modes' state pairs first, then the real modes' states (the
// order the constructor lays them out in).
template <std::size_t NX>
inline double BasicBuoySystem<NX>::memory_force(const State& x) const {
  if constexpr (max_radiation_order == 0) {
    (void)x;
    return 0.0;
  } else {
    const double* r = x.data() + sxc::rad0;
    double f = 0.0;
    for (std::size_t i = 0; i < ext_.n_osc; ++i) {
      f += ext_.osc_c1[i] * r[2 * i] + ext_.osc_c2[i] * r[2 * i + 1];
    }
    const double* q = r + 2 * ext_.n_osc;
    for (std::size_t i = 0; i < ext_.n_real; ++i) f += ext_.real_c1[i] * q[i];
    return f;
  }
}

template <std::size_t NX>
inline double BasicBuoySystem<NX>::memory_rhs_modes(const State& x, double u, State& dx,
                                                    std::size_t n_osc, std::size_t n_real) const {
  if constexpr (max_radiation_order == 0) {
    (void)x;
    (void)u;
    (void)dx;
    (void)n_osc;
    (void)n_real;
    return 0.0;
  } else {
    const double* r = x.data() + sxc::rad0;
    double* d = dx.data() + sxc::rad0;
    double f = 0.0;
    for (std::size_t i = 0; i < n_osc; ++i) {
      const double a = r[2 * i], b = r[2 * i + 1];
      const double s = ext_.osc_sigma[i], w = ext_.osc_omega[i];
      f += ext_.osc_c1[i] * a + ext_.osc_c2[i] * b;
      d[2 * i] = s * a - w * b + u;
      d[2 * i + 1] = w * a + s * b;
    }
    const std::size_t n = 2 * n_osc;
    for (std::size_t i = 0; i < n_real; ++i) {
      f += ext_.real_c1[i] * r[n + i];
      d[n + i] = ext_.real_sigma[i] * r[n + i] + u;
    }
    for (std::size_t i = n + n_real; i < max_radiation_order; ++i) d[i] = 0.0;
    return f;
  }
}

// F_mem and the radiation states' derivatives for the heave velocity u (RadiationModel::force and
// ::derivative), in one pass; the slots above the realisation's order get 0. Hulme's fit (two
// oscillating modes, docs/model.md §14.5) gets the loops unrolled (the same operations).
template <std::size_t NX>
inline double BasicBuoySystem<NX>::memory_rhs(const State& x, double u, State& dx) const {
  if constexpr (max_radiation_order == 0) {
    return memory_rhs_modes(x, u, dx, 0, 0);
  } else {
    if constexpr (max_radiation_order >= 4) {
      if (ext_.n_osc == 2 && ext_.n_real == 0) return memory_rhs_modes(x, u, dx, 2, 0);
    }
    return memory_rhs_modes(x, u, dx, ext_.n_osc, ext_.n_real);
  }
}

// The derivatives of the components of sx and the energy integrals of sxc in a Cummins system,
// each written once (a fill of the whole derivative first was a `rep stos` string store, a fifth
// of the right-hand side's samples in `perf record`).
namespace detail {
template <std::size_t NX>
struct CumminsRates {
  double z = 0.0, v = 0.0, w = 0.0, e_abs = 0.0, q_cw2 = 0.0, q_w2 = 0.0, q_w = 0.0,
         q_tension = 0.0, q_load = 0.0, e_net = 0.0, e_rad = 0.0, e_pto = 0.0;
  void store(std::array<double, sx::count + NX>& dx) const {
    dx[sx::z] = z;
    dx[sx::v] = v;
    dx[sx::w] = w;
    dx[sx::e_abs] = e_abs;
    dx[sx::q_cw2] = q_cw2;
    dx[sx::q_w2] = q_w2;
    dx[sx::q_w] = q_w;
    dx[sx::q_tension] = q_tension;
    dx[sx::q_load] = q_load;
    dx[sxc::e_net] = e_net;
    dx[sxc::e_rad] = e_rad;
    dx[sxc::e_pto] = e_pto;
  }
};
}  // namespace detail

// docs/model.md §14: (m + A_inf) z'' = F(t, z, z') - F_mem - F_pto - (T - T0) with the modes of
// §4; the radiation states follow z' (0 while stuck: they decay and still push); the energy
// integrals e_net = int F z' dt, e_rad = int F_mem z' dt, e_pto = int c z'^2 dt.
template <std::size_t NX>
inline void BasicBuoySystem<NX>::rhs_cummins(const State& x, State& dx, double t) const {
  if constexpr (!cummins) {
    (void)x;
    (void)dx;
    (void)t;
  } else {
    if (ext_.c.pto == PtoKind::linear) {
      rhs_linear_pto(x, dx, t);
      return;
    }
    const Drivetrain& d = p_.drive;
    const double c = load_ ? 1.0 : 0.0;
    detail::CumminsRates<NX> r;
    const double z = x[sx::z];
    if (mode_ == Mode::stuck) {
      const double Fm = memory_rhs(x, 0.0, dx);
      const double F = net_force_at_rest(t, z) - Fm - pto_force(z, 0.0);
      r.q_tension = p_.T0 + F;
      r.q_load = c;
      r.store(dx);
      return;
    }
    const double v = x[sx::v];
    const double Fm = memory_rhs(x, v, dx);
    const double Fn = net_force(t, z, v);
    const double F = Fn - Fm - pto_force(z, v);
    r.z = v;
    r.e_net = Fn * v;
    r.e_rad = Fm * v;
    if (ext_.c.pto == PtoKind::linear) r.e_pto = ext_.c.pto_damping * v * v;
    switch (mode_) {
      case Mode::stuck:
        break;
      case Mode::free: {
        r.v = F * inv_m_;
        if (!shaft_stopped_) {
          const double w = x[sx::w];
          r.w = -shaft_torque(d, w, c, true) * inv_inertia_;
          r.q_cw2 = load_integrand(d, c, w);
          r.q_w2 = w * w;
          r.q_w = w;
        }
        r.q_tension = p_.T0;
        r.q_load = c;
        break;
      }
      case Mode::coupled: {
        const double w = d.G * v;
        const double tau = shaft_torque(d, w, c, true);
        const double a = coupled_acceleration(d, inv_coupled_mass_, F, tau);
        const double pull = d.G * (d.inertia * d.G * a + tau);  // T - T0
        r.v = a;
        r.w = d.G * a;
        r.e_abs = pull * v;
        r.q_cw2 = load_integrand(d, c, w);
        r.q_w2 = w * w;
        r.q_w = w;
        r.q_tension = p_.T0 + pull;
        r.q_load = c;
        break;
      }
      case Mode::sliding: {
        const double w = omega_L_;
        const double cs = sliding_load_fraction(d, F, omega_L_);
        const double pull = d.G * shaft_torque(d, w, cs, true);
        r.e_abs = pull * v;
        r.q_cw2 = load_integrand(d, cs, w);
        r.q_w2 = w * w;
        r.q_w = w;
        r.q_tension = p_.T0 + pull;
        r.q_load = cs;
        break;
      }
    }
    r.store(dx);
  }
}

// docs/model.md §17.1: the right-hand side with a linear PTO on its command: (m + A_inf) z'' = F -
// F_mem - F_pto, or z' = z'' = 0 while held (the radiation states decay); e_pto = int F_pto z' dt
// and, in the chain's slots (sxl), P+ = int max(F_pto z', 0) dt, P- = int max(-F_pto z', 0) dt
// and the time held and off.
template <std::size_t NX>
inline void BasicBuoySystem<NX>::rhs_linear_pto(const State& x, State& dx, double t) const {
  if constexpr (cummins) {
    detail::CumminsRates<NX> r;
    r.q_tension = p_.T0;
    if (ext_.command == PtoCommand::hold) {
      (void)memory_rhs(x, 0.0, dx);
      r.q_load = 1.0;  // sxl::t_hold
      r.store(dx);
      return;
    }
    const double z = x[sx::z];
    const double v = x[sx::v];
    const double Fm = memory_rhs(x, v, dx);
    const double Fn = net_force(t, z, v);
    const double Fp = pto_force(z, v);
    const double P = Fp * v;
    r.z = v;
    r.v = (Fn - Fm - Fp) * inv_m_;
    r.e_net = Fn * v;
    r.e_rad = Fm * v;
    r.e_pto = P;
    r.q_cw2 = std::max(P, 0.0);                           // sxl::p_plus
    r.q_w2 = std::max(-P, 0.0);                           // sxl::p_minus
    r.q_w = ext_.command == PtoCommand::off ? 1.0 : 0.0;  // sxl::t_off
    r.store(dx);
  } else {
    (void)x;
    (void)dx;
    (void)t;
  }
}

// docs/model.md §14: the guards of §4 with m + A_inf and the total force; none without a chain
// (the buoy is always free).
template <std::size_t NX>
inline int BasicBuoySystem<NX>::guards_cummins(const State& x, double t, Guards& g) const {
  if constexpr (!cummins) {
    (void)x;
    (void)t;
    (void)g;
    return 0;
  } else {
    if (!has_chain()) return 0;
    const Drivetrain& d = p_.drive;
    const double rpm = to_rpm(x[sx::w]);
    const double load_guard = load_ ? rpm - p_.relay.off_rpm : p_.relay.on_rpm - rpm;
    switch (mode_) {
      case Mode::stuck: {
        const double F = total_force_at_rest(t, x);
        g[0] = F + rest_tolerance_;
        g[1] = d.G * d.start_torque - F;
        return 2;
      }
      case Mode::free: {
        g[0] = x[sx::w] - d.G * x[sx::v];
        g[1] = shaft_stopped_ ? 1.0 : x[sx::w];
        if (!relay_active() || shaft_stopped_) return 2;
        g[2] = load_guard;
        return 3;
      }
      case Mode::coupled: {
        const double v = x[sx::v];
        const double F = total_force(t, x);
        g[0] = clutch_force(d, ext_.mass, inv_coupled_mass_, F,
                            shaft_torque(d, d.G * v, load_ ? 1.0 : 0.0, true));
        g[1] = v;
        if (!relay_active()) return 2;
        g[2] = load_guard;
        return 3;
      }
      case Mode::sliding: {
        const double cs = sliding_fraction(t, x);
        g[0] = cs;
        g[1] = 1.0 - cs;
        return 2;
      }
    }
    return 0;
  }
}

}  // namespace wavebuoy
