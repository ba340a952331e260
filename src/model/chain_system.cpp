// docs/model.md §16: the compliant chain's right-hand side, guards and switching rules.
#include "wavebuoy/model/chain_system.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "wavebuoy/errors.hpp"

namespace wavebuoy {

ChainBuoySystem::ChainBuoySystem(BuoyParams params, ChainParams chain)
    : DiscreteState(Mode::stuck), base_(params), chain_(chain) {
  if (!(chain.stiffness > 0.0) || !std::isfinite(chain.stiffness) || !(chain.damping >= 0.0) ||
      !std::isfinite(chain.damping)) {
    throw std::invalid_argument(
        fmt::format("a compliant chain needs k_c > 0 and c_c >= 0 (k_c = "
                    "{:g} N/m, c_c = {:g} N s/m)",
                    chain.stiffness, chain.damping));
  }
  const BuoyParams& p = base_.params();
  d_ = p.drive;
  relay_ = p.relay;
  T0_ = p.T0;
  inv_m_ = 1.0 / p.m;
  inv_inertia_ = 1.0 / d_.inertia;
  inv_G_ = 1.0 / d_.G;
  omega_L_ = from_rpm(relay_.on_rpm);
  rest_tolerance_ = 1e-9 * (p.m * p.g + p.T0);
}

// docs/model.md §16: at the static equilibrium of §5 (the weight balanced by buoyancy and T0), at
// rest, the chain unstretched; the shaft held by static friction.
auto ChainBuoySystem::initial_state() -> State {
  (void)base_.initial_state();  // resets the force caches
  State x{};
  x[sx::z] = base_.equilibrium_z();
  mode_ = Mode::stuck;
  shaft_stopped_ = true;
  events_.fill(0);
  loss_ = 0.0;
  load_ = relay_.next(false, 0.0);
  return x;
}

double ChainBuoySystem::shaft_speed(const State& x) const {
  switch (mode_) {
    case Mode::stuck:
      return 0.0;
    case Mode::sliding:
      return omega_L_;
    case Mode::free:
    case Mode::coupled:
      break;
  }
  return shaft_stopped_ ? 0.0 : x[sx::w];
}

// docs/model.md §16: delta' = z' - s' with the sprocket's chain travel rate s' = omega / G while
// engaged (0 stuck, omega_L / G sliding); free, the force k_c delta + c_c delta' is zero.
double ChainBuoySystem::stretch_rate(const State& x) const {
  if (mode_ == Mode::free) {
    return !chain_.relaxes_at_once() ? -chain_.stiffness * x[scx::stretch] / chain_.damping : 0.0;
  }
  return x[sx::v] - shaft_speed(x) * inv_G_;
}

double ChainBuoySystem::chain_force(const State& x) const {
  return mode_ == Mode::free ? 0.0 : engaged_force(x, shaft_speed(x));
}

// docs/model.md §16: m z'' = F - P, I omega' = P / G - tau(omega) while engaged, with the chain
// force P = k_c delta + c_c delta' beyond T0; the integrals of §6 and the chain damper's loss.
void ChainBuoySystem::operator()(const State& x, State& dx, double t) const {
  const double c = load_ ? 1.0 : 0.0;
  dx.fill(0.0);
  const double v = x[sx::v];
  const double F = base_.net_force(t, x[sx::z], v);
  const double rate = stretch_rate(x);
  const double P =
      mode_ == Mode::free ? 0.0 : chain_.stiffness * x[scx::stretch] + chain_.damping * rate;
  dx[sx::z] = v;
  dx[sx::v] = (F - P) * inv_m_;
  dx[scx::stretch] = rate;
  dx[scx::e_damp] = chain_.damping * rate * rate;
  dx[sx::e_abs] = P * v;
  dx[sx::q_tension] = T0_ + P;
  dx[sx::q_load] = c;
  switch (mode_) {
    case Mode::stuck:
      return;
    case Mode::free: {
      if (shaft_stopped_) return;
      const double w = x[sx::w];
      dx[sx::w] = -shaft_torque(d_, w, c, true) * inv_inertia_;
      dx[sx::q_cw2] = load_integrand(d_, c, w);
      dx[sx::q_w2] = w * w;
      dx[sx::q_w] = w;
      return;
    }
    case Mode::coupled: {
      const double w = x[sx::w];
      dx[sx::w] = (P * inv_G_ - shaft_torque(d_, w, c, true)) * inv_inertia_;
      dx[sx::q_cw2] = load_integrand(d_, c, w);
      dx[sx::q_w2] = w * w;
      dx[sx::q_w] = w;
      return;
    }
    case Mode::sliding: {
      const double w = omega_L_;
      const double cs = sliding_load_fraction(d_, P, w);
      dx[sx::q_cw2] = load_integrand(d_, cs, w);
      dx[sx::q_w2] = w * w;
      dx[sx::q_w] = w;
      dx[sx::q_load] = cs;
      return;
    }
  }
}

// docs/model.md §16: the guards, each >= 0 while the mode holds.
int ChainBuoySystem::guards(const State& x, double /*t*/, Guards& g) const {
  const double rpm = to_rpm(x[sx::w]);
  const double load_guard = load_ ? rpm - relay_.off_rpm : relay_.on_rpm - rpm;
  switch (mode_) {
    case Mode::stuck: {
      const double P = chain_force(x);
      g[0] = P + rest_tolerance_;         // the chain goes slack: free, shaft at rest
      g[1] = d_.G * d_.start_torque - P;  // the chain's torque P / G breaks the shaft away
      return 2;
    }
    case Mode::free: {
      const double w = shaft_stopped_ ? 0.0 : x[sx::w];
      // The sprocket, following the buoy less the relaxation, would overrun the shaft: the force
      // it would take to hold it to omega turns positive (without damping: G z' reaches omega).
      g[0] = !chain_.relaxes_at_once() ? -engaged_force(x, w) : w - d_.G * x[sx::v];
      g[1] = shaft_stopped_ ? 1.0 : x[sx::w];  // the shaft spins down to rest
      if (!relay_active() || shaft_stopped_) return 2;
      g[2] = load_guard;
      return 3;
    }
    case Mode::coupled: {
      g[0] = chain_force(x);  // the chain force falls to zero: the clutch releases
      g[1] = x[sx::w];        // the shaft comes to rest while engaged
      if (!relay_active()) return 2;
      g[2] = load_guard;
      return 3;
    }
    case Mode::sliding: {
      const double cs = sliding_fraction(x);
      g[0] = cs;
      g[1] = 1.0 - cs;
      return 2;
    }
  }
  return 0;
}

void ChainBuoySystem::release_chain(State& x) {
  if (!chain_.relaxes_at_once()) return;  // relaxes through the damper (free mode's RHS)
  const double s = x[scx::stretch];
  const double stored = 0.5 * chain_.stiffness * s * s;
  // With damping the stored energy is the damper's (all of it, as the relaxation would
  // dissipate); without, a snap (k_c delta ~ 0 at a located release: ~ 0).
  if (chain_.damping > 0.0) {
    x[scx::e_damp] += stored;
  } else {
    loss_ += stored;
  }
  x[scx::stretch] = 0.0;
}

void ChainBuoySystem::stop_shaft(State& x) {
  loss_ += 0.5 * d_.inertia * x[sx::w] * x[sx::w];
  x[sx::w] = 0.0;
  shaft_stopped_ = true;
}

// docs/model.md §16 switching rules, just past the located root of guard `guard`.
void ChainBuoySystem::handle(int guard, double /*t*/, State& x) {
  switch (mode_) {
    case Mode::stuck:
      if (guard == 0) {  // slack: the buoy falls free, the shaft stays at rest
        mode_ = Mode::free;
        release_chain(x);
        count(EventKind::fall);
      } else {  // the chain's torque exceeds T_start: the shaft turns, engaged
        mode_ = Mode::coupled;
        shaft_stopped_ = false;
        x[sx::w] = 0.0;
        count(EventKind::breakaway);
      }
      return;
    case Mode::free:
      if (guard == 0) {
        if (shaft_stopped_) {  // the chain catches a shaft at rest: held by static friction
          x[sx::w] = 0.0;
          mode_ = Mode::stuck;
          count(EventKind::stick);
          set_load(relay_.next(load_, 0.0));
        } else {  // the sprocket reaches the shaft's speed: no impact (the chain is compliant)
          mode_ = Mode::coupled;
          count(EventKind::engage);
        }
      } else if (guard == 1) {
        stop_shaft(x);
        count(EventKind::shaft_stop);
      } else {
        set_load(!load_);
      }
      return;
    case Mode::coupled:
      if (guard == 0) {
        mode_ = Mode::free;
        shaft_stopped_ = false;
        release_chain(x);
        count(EventKind::release);
      } else if (guard == 1) {  // the chain's torque no longer turns the shaft: static friction
        stop_shaft(x);
        mode_ = Mode::stuck;
        count(EventKind::stick);
        set_load(relay_.next(load_, 0.0));
      } else {
        if (!relay_.has_hysteresis()) {
          // docs/model.md §4.4 with §16: a bare threshold traps the relay on RPM = L when the
          // chain's torque lies between the loaded and the unloaded shaft's.
          const double cs = sliding_load_fraction(d_, chain_force(x), omega_L_);
          if (cs > 0.0 && cs < 1.0) {
            loss_ += 0.5 * d_.inertia * (x[sx::w] * x[sx::w] - omega_L_ * omega_L_);
            x[sx::w] = omega_L_;
            mode_ = Mode::sliding;
            count(EventKind::slide_enter);
            return;
          }
        }
        set_load(!load_);
      }
      return;
    case Mode::sliding:
      x[sx::w] = omega_L_;
      mode_ = Mode::coupled;
      count(EventKind::slide_exit);
      load_ = guard == 1;  // c* > 1: full load, the RPM rises; c* < 0: no load, it falls
      return;
  }
}

// docs/model.md §16 with §5: the fixed-step scheme re-decides the clutch on the chain force after
// each step.
void ChainBuoySystem::after_fixed_step(double /*t*/, State& x) {
  switch (mode_) {
    case Mode::stuck: {
      const double P = chain_force(x);
      if (P > d_.G * d_.start_torque) {
        mode_ = Mode::coupled;
        shaft_stopped_ = false;
        count(EventKind::breakaway);
      } else if (P < -rest_tolerance_) {
        mode_ = Mode::free;
        release_chain(x);
        count(EventKind::fall);
      }
      break;
    }
    case Mode::free: {
      if (!shaft_stopped_ && x[sx::w] <= 0.0) {
        stop_shaft(x);
        count(EventKind::shaft_stop);
      }
      const double w = shaft_stopped_ ? 0.0 : x[sx::w];
      const bool overrun =
          !chain_.relaxes_at_once() ? engaged_force(x, w) > 0.0 : d_.G * x[sx::v] > w;
      if (overrun) {
        if (shaft_stopped_) {
          mode_ = Mode::stuck;
          count(EventKind::stick);
        } else {
          mode_ = Mode::coupled;
          count(EventKind::engage);
        }
      }
      break;
    }
    case Mode::coupled:
      if (chain_force(x) <= 0.0) {
        mode_ = Mode::free;
        release_chain(x);
        count(EventKind::release);
        if (x[sx::w] <= 0.0) {
          stop_shaft(x);
          count(EventKind::shaft_stop);
        }
      } else if (x[sx::w] <= 0.0) {
        stop_shaft(x);
        mode_ = Mode::stuck;
        count(EventKind::stick);
      }
      break;
    case Mode::sliding:  // not used by the fixed-step scheme: its relay chatters instead
      mode_ = Mode::coupled;
      break;
  }
  set_load(relay_.next(load_, to_rpm(shaft_speed(x))));
}

void ChainBuoySystem::check(double t, const State& x) const {
  BuoyState b;
  std::copy(x.begin(), x.begin() + sx::count, b.begin());
  base_.check(t, b);
  if (!(std::abs(x[scx::stretch]) <= 1e3)) {
    throw NumericalError(t, fmt::format("{} chain stretch at t = {:.6g} s: delta = {:.6g} m, mode "
                                        "= {}",
                                        std::isfinite(x[scx::stretch]) ? "runaway" : "non-finite",
                                        t, x[scx::stretch], mode_name(mode_)));
  }
}

Probe ChainBuoySystem::probe(double /*t*/, const State& x) const {
  Probe p;
  p.omega = shaft_speed(x);
  p.load = mode_ == Mode::sliding ? sliding_fraction(x) : (load_ ? 1.0 : 0.0);
  p.tension = T0_ + chain_force(x);
  return p;
}

Sample ChainBuoySystem::sample(double t, const State& x) const {
  const Probe p = probe(t, x);
  Sample s;
  s.t = t;
  s.z = x[sx::z];
  s.v = x[sx::v];
  s.omega = p.omega;
  s.mode = mode_;
  s.load = p.load;
  s.tension = p.tension;
  s.eta = base_.forces(t, x[sx::z], x[sx::v]).eta;
  s.rpm = to_rpm(s.omega);
  s.power = electrical_power(d_, s.load, s.omega);
  return s;
}

}  // namespace wavebuoy
