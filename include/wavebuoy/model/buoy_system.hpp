// The buoy + drivetrain as a hybrid system (docs/model.md §4–§6): continuous state, right-hand side
// in the current discrete state, guard functions whose sign change is a switching instant, and the
// switching rules. The integrators (integrate.hpp) see only this interface, not the physics.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "wavebuoy/model/drivetrain.hpp"
#include "wavebuoy/model/hydro.hpp"
#include "wavebuoy/model/types.hpp"
#include "wavebuoy/model/waves.hpp"

namespace wavebuoy {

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

// Physical parameters of a run, derived once from a Config (docs/model.md §1).
struct BuoyParams {
  double rho = 997.0, g = 9.81, R = 0.5, m = 200.0, T0 = 100.0, Cd = 0.45;
  bool froude_krylov = true;
  bool drag_relative = false;
  Drivetrain drive;
  LoadRelay relay;
  Sea sea;

  // (buoy_params() in run/inputs.hpp derives them from a configuration.)
  // The case of the lean net-force path (and of the SIMD batch): one deep-water component, drag
  // on the buoy's velocity.
  [[nodiscard]] bool has_fast_path() const {
    return sea.components.size() == 1 && sea.depth <= 0.0 && !drag_relative;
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

class BuoySystem : public DiscreteState {
 public:
  using State = BuoyState;
  static constexpr int max_guards = 3;
  using Guards = std::array<double, max_guards>;

  explicit BuoySystem(BuoyParams params);

  [[nodiscard]] const BuoyParams& params() const { return p_; }
  [[nodiscard]] double equilibrium_z() const { return z_eq_; }

  // docs/model.md §5: at static equilibrium, at rest, stuck.
  [[nodiscard]] State initial_state();

  // docs/model.md §3: the forces on the buoy apart from the clutch, term by term.
  [[nodiscard]] Forces forces(double t, double z, double v) const;
  // Their sum F (the hot path: cached for the last (t, z, z') asked).
  [[nodiscard]] double net_force(double t, double z, double v) const;

  // docs/model.md §4: right-hand side in the current discrete state (mode and load held fixed).
  void operator()(const State& x, State& dxdt, double t) const;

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

 private:
  friend class BuoyLanes;  // the SIMD batch of fixed-step runs (src/run/batch.cpp) reads the
                           // constants
  [[nodiscard]] double net_force_at_rest(double t, double z) const { return net_force(t, z, 0.0); }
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
  // integrator's stack (a false store-to-load dependency that cost up to 40 % of a run).
  enum Scratch : std::size_t {
    row0,
    row3 = 3,
    rotor_cos,
    rotor_sin,
    rotor_s_end,
    rotor_c_end,
    base_s,
    base_c,
    scratch_rows
  };
  [[nodiscard]] double* scratch(std::size_t row) const {
    const std::size_t n = p_.sea.components.size();
    return (n <= 1 ? scratch_inline_.data() : scratch_heap_.data()) + row * n;
  }
  mutable std::array<double, scratch_rows> scratch_inline_{};
  mutable std::vector<double> scratch_heap_;
  // The runaway bound on |z| (check): relative to the body and the wave, set by the constructor
  // (last, so that no member of the hot path moves).
  double z_bound_ = 1e3;
};

// ---------------------------------------------------------------------------------------------
// Inline hot path.

inline void BuoySystem::wave_at(double t) const {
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

inline double BuoySystem::net_force(double t, double z, double v) const {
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
    net = forces(t, z, v).net;  // out of line: the general sea, finite depth, relative drag
  }
  cache_t_ = t;
  cache_z_ = z;
  cache_v_ = v;
  cache_net_ = net;
  return net;
}

inline void BuoySystem::operator()(const State& x, State& dx, double t) const {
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

inline double BuoySystem::sliding_fraction(double t, const State& x) const {
  return sliding_load_fraction(p_.drive, net_force(t, x[sx::z], x[sx::v]), omega_L_);
}

inline Probe BuoySystem::probe(double t, const State& x) const {
  const Drivetrain& d = p_.drive;
  Probe p;
  p.omega = x[sx::w];
  p.load = load_ ? 1.0 : 0.0;
  switch (mode_) {
    case Mode::stuck:
      p.tension = p_.T0 + net_force_at_rest(t, x[sx::z]);
      break;
    case Mode::free:
      p.tension = p_.T0;
      break;
    case Mode::coupled: {
      p.omega = d.G * x[sx::v];
      const double F = net_force(t, x[sx::z], x[sx::v]);
      p.tension = p_.T0 + clutch_force(d, p_.m, inv_coupled_mass_, F,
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

inline void BuoySystem::after_fixed_step(double t, State& x) {
  const Drivetrain& d = p_.drive;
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
        switch_after_fixed_step(t, x);
        return;
      }
      // The shaft runs ahead once the clutch force falls to zero.
      const double F = net_force(t, x[sx::z], v);
      const double tau = shaft_torque(d, x[sx::w], load_ ? 1.0 : 0.0, true);
      if (clutch_force(d, p_.m, inv_coupled_mass_, F, tau) <= 0.0) {
        mode_ = Mode::free;
        shaft_stopped_ = false;
        count(EventKind::release);
      }
      relay_after_fixed_step(x);
      return;
    }
    default:
      break;
  }
  switch_after_fixed_step(t, x);
}

inline int BuoySystem::guards(const State& x, double t, Guards& g) const {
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

}  // namespace wavebuoy
