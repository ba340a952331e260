// docs/model.md §7 with §16: the bench with a compliant chain: right-hand side, guards and
// switching rules (the rules of the buoy's compliant chain, chain_system.cpp, with the platform's
// prescribed travel in place of the buoy).
#include "wavebuoy/model/chain_bench.hpp"

#include <fmt/format.h>

#include <numbers>
#include <stdexcept>

#include "wavebuoy/errors.hpp"

namespace wavebuoy {

ChainBenchSystem::ChainBenchSystem(const BenchParams& params, ChainParams chain)
    : DiscreteState(Mode::free), p_(params), chain_(chain) {
  if (!(chain.stiffness > 0.0) || !std::isfinite(chain.stiffness) || !(chain.damping >= 0.0) ||
      !std::isfinite(chain.damping)) {
    throw std::invalid_argument(
        fmt::format("a compliant chain needs k_c > 0 and c_c >= 0 (k_c = "
                    "{:g} N/m, c_c = {:g} N s/m)",
                    chain.stiffness, chain.damping));
  }
  omega_p_ = 2.0 * std::numbers::pi * p_.frequency;
  av_ = p_.amplitude * omega_p_;
  inv_inertia_ = 1.0 / p_.drive.inertia;
  inv_G_ = 1.0 / p_.drive.G;
  omega_L_ = from_rpm(p_.relay.on_rpm);
  rest_tolerance_ = 1e-9 * std::max(1.0, p_.T0);
}

auto ChainBenchSystem::initial_state() -> State {
  State x{};
  mode_ = Mode::free;
  stopped_ = true;
  stroke_ = 1.0;  // z'(0) = a 2 pi f > 0
  direction_ = 1.0;
  loss_ = 0.0;
  events_.fill(0);
  load_ = false;
  load_ = relay_next(0.0);
  return x;
}

double ChainBenchSystem::shaft_speed(const State& x) const {
  switch (mode_) {
    case Mode::stuck:
      return 0.0;
    case Mode::sliding:
      return omega_L_;
    case Mode::free:
    case Mode::coupled:
      break;
  }
  return stopped_ ? 0.0 : x[bx::w];
}

double ChainBenchSystem::stretch_rate(double t, const State& x) const {
  if (mode_ == Mode::free) {
    return !chain_.relaxes_at_once() ? -chain_.stiffness * x[cbx::stretch] / chain_.damping : 0.0;
  }
  return drive_travel_rate(t) - shaft_speed(x) * inv_G_;
}

double ChainBenchSystem::chain_force(double t, const State& x) const {
  return mode_ == Mode::free ? 0.0 : engaged_force(t, x, shaft_speed(x));
}

bool ChainBenchSystem::relay_dynamic() const {
  switch (p_.policy) {
    case LoadPolicy::threshold:
      return p_.relay.on_rpm > 0.0;
    case LoadPolicy::threshold_upstroke:
      return p_.relay.on_rpm > 0.0 && direction_ > 0.0;
    case LoadPolicy::always:
      break;
    default:  // docs/model.md §17's policies are refused on the bench (validate_bench)
      break;
  }
  return false;
}

bool ChainBenchSystem::relay_next(double rpm) const {
  switch (p_.policy) {
    case LoadPolicy::threshold:
      return p_.relay.next(load_, rpm);
    case LoadPolicy::threshold_upstroke:
      return direction_ > 0.0 && p_.relay.next(load_, rpm);
    case LoadPolicy::always:
      break;
    default:  // docs/model.md §17's policies are refused on the bench (validate_bench)
      break;
  }
  return true;
}

// docs/model.md §16 on the bench: delta' = U - omega / G with the platform's chain speed U =
// stroke z'(t); I omega' = P / G - tau(omega) while engaged; the integrals of §6 (absorbed: P U).
void ChainBenchSystem::operator()(const State& x, State& dx, double t) const {
  const Drivetrain& d = p_.drive;
  const double c = load_ ? 1.0 : 0.0;
  dx.fill(0.0);
  const double rate = stretch_rate(t, x);
  const double P =
      mode_ == Mode::free ? 0.0 : chain_.stiffness * x[cbx::stretch] + chain_.damping * rate;
  dx[cbx::stretch] = rate;
  dx[cbx::e_damp] = chain_.damping * rate * rate;
  dx[bx::e_abs] = P * drive_travel_rate(t);
  dx[bx::q_tension] = p_.T0 + P;
  dx[bx::q_load] = c;
  switch (mode_) {
    case Mode::stuck:
      return;
    case Mode::free:
    case Mode::coupled: {
      if (mode_ == Mode::free && stopped_) return;
      const double w = x[bx::w];
      dx[bx::w] = (P * inv_G_ - shaft_torque(d, w, c, true)) * inv_inertia_;
      dx[bx::q_cw2] = load_integrand(d, c, w);
      dx[bx::q_w2] = w * w;
      dx[bx::q_w] = w;
      return;
    }
    case Mode::sliding: {
      const double w = omega_L_;
      const double cs = sliding_load_fraction(d, P, w);
      dx[bx::q_cw2] = load_integrand(d, cs, w);
      dx[bx::q_w2] = w * w;
      dx[bx::q_w] = w;
      dx[bx::q_load] = cs;
      return;
    }
  }
}

int ChainBenchSystem::guards(const State& x, double t, Guards& g) const {
  const Drivetrain& d = p_.drive;
  const double rpm = to_rpm(x[bx::w]);
  const double relay_guard = load_ ? rpm - p_.relay.off_rpm : p_.relay.on_rpm - rpm;
  g[2] = direction_ * platform_v(t);  // the platform reverses
  switch (mode_) {
    case Mode::stuck: {
      const double P = chain_force(t, x);
      g[0] = P + rest_tolerance_;
      g[1] = d.G * d.start_torque - P;
      return 3;
    }
    case Mode::free: {
      const double w = stopped_ ? 0.0 : x[bx::w];
      if (!drive_active()) {
        g[0] = 1.0;
      } else {
        g[0] = !chain_.relaxes_at_once() ? -engaged_force(t, x, w) : w - d.G * drive_travel_rate(t);
      }
      g[1] = stopped_ ? 1.0 : x[bx::w];
      if (!relay_dynamic() || stopped_) return 3;
      g[3] = relay_guard;
      return 4;
    }
    case Mode::coupled: {
      g[0] = chain_force(t, x);
      g[1] = x[bx::w];
      if (!relay_dynamic()) return 3;
      g[3] = relay_guard;
      return 4;
    }
    case Mode::sliding: {
      const double cs = sliding_load_fraction(d, chain_force(t, x), omega_L_);
      g[0] = cs;
      g[1] = 1.0 - cs;
      return 3;
    }
  }
  return 0;
}

void ChainBenchSystem::release_chain(State& x) {
  if (!chain_.relaxes_at_once() && stroke_ == direction_) return;  // relaxes through the damper
  const double s = x[cbx::stretch];
  const double stored = 0.5 * chain_.stiffness * s * s;
  // A fast relaxation's energy is the damper's (see ChainBuoySystem::release_chain).
  if (chain_.damping > 0.0 && stroke_ == direction_) {
    x[cbx::e_damp] += stored;
  } else {
    loss_ += stored;
  }
  x[cbx::stretch] = 0.0;
  stroke_ = direction_;
}

void ChainBenchSystem::take_stroke(State& x) {
  if (stroke_ == direction_) return;
  const double s = x[cbx::stretch];
  loss_ += 0.5 * chain_.stiffness * s * s;  // the old stroke's chain goes slack
  x[cbx::stretch] = 0.0;
  stroke_ = direction_;
}

void ChainBenchSystem::stop_shaft(State& x) {
  loss_ += 0.5 * p_.drive.inertia * x[bx::w] * x[bx::w];
  x[bx::w] = 0.0;
  stopped_ = true;
}

void ChainBenchSystem::handle(int guard, double t, State& x) {
  const Drivetrain& d = p_.drive;
  if (guard == 2) {  // the platform reverses: a free drive takes the new stroke's chain
    direction_ = -direction_;
    if (mode_ == Mode::free) take_stroke(x);
    set_load(relay_next(to_rpm(shaft_speed(x))));
    return;
  }
  switch (mode_) {
    case Mode::stuck:
      if (guard == 0) {
        mode_ = Mode::free;
        release_chain(x);
        count(EventKind::fall);
      } else {
        mode_ = Mode::coupled;
        stopped_ = false;
        x[bx::w] = 0.0;
        count(EventKind::breakaway);
      }
      break;
    case Mode::free:
      if (guard == 0) {
        if (stopped_) {
          x[bx::w] = 0.0;
          mode_ = Mode::stuck;
          count(EventKind::stick);
        } else {
          mode_ = Mode::coupled;
          count(EventKind::engage);
        }
      } else if (guard == 1) {
        stop_shaft(x);
        count(EventKind::shaft_stop);
      } else {
        set_load(!load_);
        return;
      }
      break;
    case Mode::coupled:
      if (guard == 0) {
        mode_ = Mode::free;
        stopped_ = false;
        release_chain(x);
        count(EventKind::release);
      } else if (guard == 1) {
        stop_shaft(x);
        mode_ = Mode::stuck;
        count(EventKind::stick);
      } else {
        if (!p_.relay.has_hysteresis()) {
          const double cs = sliding_load_fraction(d, chain_force(t, x), omega_L_);
          if (cs > 0.0 && cs < 1.0) {
            loss_ += 0.5 * d.inertia * (x[bx::w] * x[bx::w] - omega_L_ * omega_L_);
            x[bx::w] = omega_L_;
            mode_ = Mode::sliding;
            count(EventKind::slide_enter);
            return;
          }
        }
        set_load(!load_);
        return;
      }
      break;
    case Mode::sliding:
      x[bx::w] = omega_L_;
      mode_ = Mode::coupled;
      count(EventKind::slide_exit);
      load_ = guard == 1;
      return;
  }
  set_load(relay_next(to_rpm(shaft_speed(x))));
}

void ChainBenchSystem::after_fixed_step(double t, State& x) {
  const Drivetrain& d = p_.drive;
  const double v = platform_v(t);
  const double dir = v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : direction_);
  if (dir != direction_) {
    direction_ = dir;
    if (mode_ == Mode::free) take_stroke(x);
  }
  switch (mode_) {
    case Mode::stuck: {
      const double P = chain_force(t, x);
      if (P > d.G * d.start_torque) {
        mode_ = Mode::coupled;
        stopped_ = false;
        count(EventKind::breakaway);
      } else if (P < -rest_tolerance_) {
        mode_ = Mode::free;
        release_chain(x);
        count(EventKind::fall);
      }
      break;
    }
    case Mode::free: {
      if (!stopped_ && x[bx::w] <= 0.0) {
        stop_shaft(x);
        count(EventKind::shaft_stop);
      }
      const double w = stopped_ ? 0.0 : x[bx::w];
      const bool overrun =
          drive_active() && (!chain_.relaxes_at_once() ? engaged_force(t, x, w) > 0.0
                                                       : d.G * drive_travel_rate(t) > w);
      if (overrun) {
        mode_ = stopped_ ? Mode::stuck : Mode::coupled;
        count(stopped_ ? EventKind::stick : EventKind::engage);
      }
      break;
    }
    case Mode::coupled:
      if (chain_force(t, x) <= 0.0) {
        mode_ = Mode::free;
        release_chain(x);
        count(EventKind::release);
        if (x[bx::w] <= 0.0) {
          stop_shaft(x);
          count(EventKind::shaft_stop);
        }
      } else if (x[bx::w] <= 0.0) {
        stop_shaft(x);
        mode_ = Mode::stuck;
        count(EventKind::stick);
      }
      break;
    case Mode::sliding:
      mode_ = Mode::coupled;
      break;
  }
  set_load(relay_next(to_rpm(shaft_speed(x))));
}

void ChainBenchSystem::check(double t, const State& x) const {
  const bool ok = std::abs(x[bx::w]) <= 1e6 && std::abs(x[bx::e_abs]) <= 1e300 &&
                  std::abs(x[bx::q_tension]) <= 1e300 && std::abs(x[cbx::stretch]) <= 1e3;
  if (ok) return;
  throw NumericalError(
      t, fmt::format("runaway or non-finite bench state at t = {:.6g} s: omega = {:.6g} rad/s, "
                     "chain stretch = {:.6g} m, mode = {}",
                     t, x[bx::w], x[cbx::stretch], mode_name(mode_)));
}

Probe ChainBenchSystem::probe(double t, const State& x) const {
  Probe p;
  p.omega = shaft_speed(x);
  p.load = mode_ == Mode::sliding ? sliding_load_fraction(p_.drive, chain_force(t, x), omega_L_)
                                  : (load_ ? 1.0 : 0.0);
  p.tension = p_.T0 + chain_force(t, x);
  return p;
}

Sample ChainBenchSystem::sample(double t, const State& x) const {
  const Probe p = probe(t, x);
  Sample s;
  s.t = t;
  s.z = p_.amplitude * std::sin(omega_p_ * t);
  s.v = platform_v(t);
  s.omega = p.omega;
  s.rpm = to_rpm(p.omega);
  s.tension = p.tension;
  s.load = p.load;
  s.power = electrical_power(p_.drive, p.load, p.omega);
  s.mode = mode_;
  return s;
}

}  // namespace wavebuoy
