// docs/model.md §7 (with the drivetrain of §4): right-hand side, guards and switching rules of the
// prototype bench.
#include "wavebuoy/model/bench_system.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numbers>

#include "wavebuoy/errors.hpp"

namespace wavebuoy {

BenchSystem::BenchSystem(const BenchParams& params, const TensionRecord* record)
    : DiscreteState(Mode::free), p_(params), record_(record) {
  omega_p_ = 2.0 * std::numbers::pi * p_.frequency;
  av_ = p_.amplitude * omega_p_;
  aa_ = av_ * omega_p_;
  inv_inertia_ = 1.0 / p_.drive.inertia;
}

BenchState BenchSystem::initial_state() {
  State x{};
  mode_ = Mode::free;
  stopped_ = true;
  stroke_ = 1.0;  // z'(0) = a 2 pi f > 0
  segment_ = 0;
  loss_ = 0.0;
  events_.fill(0);
  load_ = false;
  if (record_ != nullptr) {
    before_record_ = record_->t.front() > 0.0;
    advance_segment(0.0);
    if (record_tension(0.0) - p_.T0 > p_.drive.G * p_.drive.start_torque) {
      mode_ = Mode::coupled;
      stopped_ = false;
      count(EventKind::breakaway);
    }
  } else {
    // The platform starts at full speed: the chain catches the shaft at rest (plastic merge).
    engage_at(0.0, x);
  }
  load_ = relay_next(to_rpm(x[bx::w]));
  return x;
}

double BenchSystem::record_tension(double t) const {
  const auto& ts = record_->t;
  const auto& Ts = record_->tension;
  if (before_record_) return Ts.front();
  const std::size_t k = segment_;
  const double s = (t - ts[k]) / (ts[k + 1] - ts[k]);
  return Ts[k] + s * (Ts[k + 1] - Ts[k]);
}

void BenchSystem::advance_segment(double t) {
  const auto& ts = record_->t;
  if (before_record_ && t >= ts.front()) before_record_ = false;
  while (segment_ + 2 < ts.size() && t >= ts[segment_ + 1]) ++segment_;
}

double BenchSystem::segment_guard(double t) const {
  const auto& ts = record_->t;
  if (before_record_) return ts.front() - t;
  return segment_ + 2 < ts.size() ? ts[segment_ + 1] - t : 1.0;
}

void BenchSystem::operator()(const State& x, State& dx, double t) const {
  const Drivetrain& d = p_.drive;
  const double c = load_c();
  dx.fill(0.0);
  dx[bx::q_load] = c;
  const double T_rec = record_ != nullptr ? record_tension(t) : p_.T0;
  dx[bx::q_tension] = T_rec;
  if (mode_ == Mode::coupled) {
    const double w = omega_now(t, x);  // u(t) on the platform
    const double tau = shaft_torque(d, w, c, true);
    double torque;  // torque of the chain on the shaft, (T - T0) / G
    if (record_ != nullptr) {
      torque = (T_rec - p_.T0) / d.G;
      dx[bx::w] = (torque - tau) * inv_inertia_;
    } else {
      const double rate = drive_rate(t);
      torque = d.inertia * rate + tau;
      dx[bx::w] = rate;
      dx[bx::q_tension] = p_.T0 + d.G * torque;
    }
    dx[bx::e_abs] = torque * w;
    dx[bx::q_cw2] = load_integrand(d, c, w);
    dx[bx::q_w2] = w * w;
    dx[bx::q_w] = w;
    return;
  }
  if (!stopped_) {
    const double w = x[bx::w];
    dx[bx::w] = -shaft_torque(d, w, c, true) * inv_inertia_;
    dx[bx::q_cw2] = load_integrand(d, c, w);
    dx[bx::q_w2] = w * w;
    dx[bx::q_w] = w;
  }
}

int BenchSystem::guards(const State& x, double t, Guards& g) const {
  const Drivetrain& d = p_.drive;
  const double omega = omega_now(t, x);
  const double rpm = to_rpm(omega);
  const double relay_guard = load_ ? rpm - p_.relay.off_rpm : p_.relay.on_rpm - rpm;
  const bool relay = relay_dynamic();
  if (record_ != nullptr) {
    const double pull = record_tension(t) - p_.T0;
    if (mode_ == Mode::coupled) {
      g[0] = pull;      // release when the chain stops pulling
      g[1] = x[bx::w];  // the shaft stops
    } else if (!stopped_) {
      g[0] = -pull;     // engage when the chain pulls
      g[1] = x[bx::w];  // the shaft stops
    } else {
      g[0] = d.G * d.start_torque - pull;  // break away
      g[1] = 1.0;
    }
    g[2] = segment_guard(t);
    if (!relay) return 3;
    g[3] = relay_guard;
    return 4;
  }
  const double stroke_guard = stroke_ * platform_v(t);  // the platform reverses
  if (mode_ == Mode::coupled) {
    g[0] = clutch_torque(t, omega);  // release when the clutch torque falls to 0
    g[1] = stroke_guard;
    if (!relay) return 2;
    g[2] = relay_guard;
    return 3;
  }
  g[0] = drive_active() ? omega - drive_speed(t) : 1.0;  // engage when u reaches omega
  g[1] = stopped_ ? 1.0 : x[bx::w];                      // the shaft stops
  g[2] = stroke_guard;
  if (!relay) return 3;
  g[3] = relay_guard;
  return 4;
}

bool BenchSystem::relay_next(double rpm) const {
  switch (p_.policy) {
    case LoadPolicy::threshold:
      return p_.relay.next(load_, rpm);
    case LoadPolicy::threshold_upstroke:
      return upstroke() && p_.relay.next(load_, rpm);
    case LoadPolicy::always:
      break;
    default:  // docs/model.md §17's policies are refused on the bench (validate_bench)
      break;
  }
  return true;
}

void BenchSystem::redecide_load(double t, const State& x) {
  const double omega = omega_now(t, x);
  set_load(relay_next(to_rpm(omega)));
}

void BenchSystem::snap_to(double u, State& x) {
  const double w = omega_of(x);
  const double work = p_.drive.inertia * u * (u - w);
  x[bx::e_abs] += work;
  loss_ += 0.5 * p_.drive.inertia * (u - w) * (u - w);
  x[bx::w] = u;
}

void BenchSystem::stop_shaft(State& x) {
  loss_ += 0.5 * p_.drive.inertia * x[bx::w] * x[bx::w];
  x[bx::w] = 0.0;
  stopped_ = true;
}

void BenchSystem::engage_at(double t, State& x) {
  const double u = drive_speed(t);
  snap_to(u, x);
  stopped_ = false;
  if (clutch_torque(t, u) > 0.0) {
    mode_ = Mode::coupled;
    count(EventKind::engage);
  }
}

void BenchSystem::handle(int guard, double t, State& x) {
  if (record_ != nullptr) {
    handle_record(guard, t, x);
    return;
  }
  if (mode_ == Mode::coupled) {
    x[bx::w] = drive_speed(t);  // the flywheel leaves the clutch at the chain's speed
    if (guard == 0) {           // the platform decelerates faster than the shaft would spin down
      mode_ = Mode::free;
      stopped_ = false;
      count(EventKind::release);
    } else if (guard == 1) {  // u fell to 0 with the clutch engaged: the shaft is at rest
      stop_shaft(x);
      mode_ = Mode::free;
      count(EventKind::shaft_stop);
      stroke_ = -stroke_;
    }
  } else {
    if (guard == 0) {
      engage_at(t, x);
    } else if (guard == 1) {
      stop_shaft(x);
      count(EventKind::shaft_stop);
    } else if (guard == 2) {
      stroke_ = -stroke_;
    }
  }
  redecide_load(t, x);
}

void BenchSystem::handle_record(int guard, double t, State& x) {
  if (guard == 2) {
    advance_segment(t);
  } else if (guard == 0) {
    if (mode_ == Mode::coupled) {
      mode_ = Mode::free;
      count(EventKind::release);
    } else {
      count(stopped_ ? EventKind::breakaway : EventKind::engage);
      mode_ = Mode::coupled;
      if (stopped_) x[bx::w] = 0.0;
      stopped_ = false;
    }
  } else if (guard == 1) {
    stop_shaft(x);
    mode_ = Mode::free;
    count(EventKind::shaft_stop);
  }
  redecide_load(t, x);
}

void BenchSystem::after_fixed_step(double t, State& x) {
  if (record_ != nullptr) {
    after_fixed_step_record(t, x);
    return;
  }
  const double v = platform_v(t);
  const double new_stroke = v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : stroke_);
  const bool flipped = new_stroke != stroke_;
  bool released = false;
  if (mode_ == Mode::coupled) {
    x[bx::w] = drive_speed(t);  // omega = u while coupled (held stroke)
    if (flipped) {              // u passed through 0 with the clutch engaged
      stop_shaft(x);
      mode_ = Mode::free;
      count(EventKind::shaft_stop);
    } else {
      const double u = drive_speed(t);
      if (u <= 0.0 || clutch_torque(t, u) <= 0.0) {
        mode_ = Mode::free;
        stopped_ = false;
        count(EventKind::release);
        released = true;
        if (x[bx::w] <= 0.0) {
          stop_shaft(x);
          count(EventKind::shaft_stop);
        }
      }
    }
  }
  stroke_ = new_stroke;
  if (mode_ == Mode::free && !released) {
    if (!stopped_ && x[bx::w] <= 0.0) {
      stop_shaft(x);
      count(EventKind::shaft_stop);
    }
    // Overshoot past the engagement: the chain catches the shaft (plastic merge).
    if (drive_active() && drive_speed(t) > omega_of(x)) engage_at(t, x);
  }
  redecide_load(t, x);
}

void BenchSystem::after_fixed_step_record(double t, State& x) {
  advance_segment(t);
  const double pull = record_tension(t) - p_.T0;
  if (mode_ == Mode::coupled) {
    if (x[bx::w] <= 0.0) {
      stop_shaft(x);
      mode_ = Mode::free;
      count(EventKind::shaft_stop);
    } else if (pull <= 0.0) {
      mode_ = Mode::free;
      count(EventKind::release);
    }
  } else if (!stopped_) {
    if (x[bx::w] <= 0.0) {
      stop_shaft(x);
      count(EventKind::shaft_stop);
    } else if (pull > 0.0) {
      mode_ = Mode::coupled;
      count(EventKind::engage);
    }
  } else if (pull > p_.drive.G * p_.drive.start_torque) {
    mode_ = Mode::coupled;
    stopped_ = false;
    x[bx::w] = 0.0;
    count(EventKind::breakaway);
  }
  redecide_load(t, x);
}

Probe BenchSystem::probe(double t, const State& x) const {
  Probe p;
  p.load = load_c();
  p.omega = omega_now(t, x);
  if (record_ != nullptr) {
    p.tension = record_tension(t);
  } else {
    p.tension = mode_ == Mode::coupled ? p_.T0 + p_.drive.G * clutch_torque(t, p.omega) : p_.T0;
  }
  return p;
}

Sample BenchSystem::sample(double t, const State& x) const {
  const Probe p = probe(t, x);
  Sample s;
  s.t = t;
  s.eta = 0.0;
  if (record_ != nullptr) {
    s.z = 0.0;  // no platform: z' is the chain speed while the chain pulls
    s.v = mode_ == Mode::coupled ? p.omega / p_.drive.G : 0.0;
  } else {
    s.z = platform_z(t);
    s.v = platform_v(t);
  }
  s.omega = p.omega;
  s.rpm = to_rpm(p.omega);
  s.tension = p.tension;
  s.load = p.load;
  s.power = electrical_power(p_.drive, p.load, p.omega);
  s.mode = mode_;
  return s;
}

void BenchSystem::fail_check(double t, const State& x) const {
  const bool finite =
      std::isfinite(x[bx::w]) && std::isfinite(x[bx::e_abs]) && std::isfinite(x[bx::q_tension]);
  throw NumericalError(
      t, fmt::format("{} bench state at t = {:.6g} s: omega = {:.6g} rad/s, mode = {}, load = {}",
                     finite ? "runaway" : "non-finite", t, x[bx::w], mode_name(mode_),
                     load_ ? "on" : "off"));
}

}  // namespace wavebuoy
