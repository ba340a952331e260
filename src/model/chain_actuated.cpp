// docs/model.md §17.5: the chain drive's actuators on the hybrid system (include/wavebuoy/model/
// chain_actuated.hpp): the held buoy, the inhibited clutch, the load table, the ticks.
#include "wavebuoy/model/chain_actuated.hpp"

#include <cmath>

namespace wavebuoy {

template <std::size_t NX>
ChainActuatedSystem<NX>::ChainActuatedSystem(BuoyParams params, ChainActuators actuators,
                                             const CumminsParams& options)
    : Base(std::move(params), options), act_(std::move(actuators)) {
  table_ = !act_.table.empty();
  hysteresis_ = this->p_.relay.on_rpm - this->p_.relay.off_rpm;
}

template <std::size_t NX>
auto ChainActuatedSystem<NX>::initial_state() -> State {
  State x = Base::initial_state();
  held_ = false;
  inhibit_ = false;
  armed_ = true;
  rec_ = ChainActuation{};
  peak_excursion_ = 0.0;
  peak_speed_ = 0.0;
  set_direction(0.0, x);
  if (act_.controller != nullptr) {
    next_tick_ = act_.controller->period();
    rec_.thresholds.emplace_back(0.0, this->p_.relay.on_rpm);
  }
  return x;
}

// docs/model.md §17.5: the base's right-hand side for the relay's load outside a hold; the hold
// (z' = 0 with the shaft free-wheeling under its load) and the table's c(omega) here.
template <std::size_t NX>
void ChainActuatedSystem<NX>::operator()(const State& x, State& dx, double t) const {
  if (!held_ && !table_) {
    Base::operator()(x, dx, t);
    return;
  }
  const Drivetrain& d = this->p_.drive;
  const double T0 = this->p_.T0;
  dx.fill(0.0);
  const double z = x[sx::z];
  const bool at_rest = held_ || this->mode_ == Mode::stuck;
  const double v = at_rest ? 0.0 : x[sx::v];
  double Fm = 0.0;
  if constexpr (Base::cummins) Fm = this->memory_rhs(x, v, dx);
  const auto shaft = [&](double w) {  // the free shaft spinning down under its load
    const double c = load_at(w);
    dx[sx::w] = -shaft_torque(d, w, c, true) * this->inv_inertia_;
    dx[sx::q_cw2] = load_integrand(d, c, w);
    dx[sx::q_w2] = w * w;
    dx[sx::q_w] = w;
    dx[sx::q_load] = c;
  };
  if (at_rest) {
    const double F = this->net_force_at_rest(t, z) - Fm - this->pto_force(z, 0.0);
    dx[sx::q_tension] = T0 + F;
    dx[sx::q_load] = load_at(0.0);
    if (held_ && !this->shaft_stopped_) shaft(x[sx::w]);
    return;
  }
  const double Fn = this->net_force(t, z, v);
  const double F = Fn - Fm - this->pto_force(z, v);
  if constexpr (Base::cummins) {
    dx[sxc::e_net] = Fn * v;
    dx[sxc::e_rad] = Fm * v;
  }
  dx[sx::z] = v;
  switch (this->mode_) {
    case Mode::free:
      dx[sx::v] = F * this->inv_m_;
      dx[sx::q_tension] = T0;
      dx[sx::q_load] = load_at(0.0);
      if (!this->shaft_stopped_) shaft(x[sx::w]);
      return;
    case Mode::coupled:
    case Mode::sliding: {  // (no sliding without the relay)
      const double w = d.G * v;
      const double c = load_at(w);
      const double tau = shaft_torque(d, w, c, true);
      const double a = coupled_acceleration(d, this->inv_coupled_mass_, F, tau);
      const double pull = d.G * (d.inertia * d.G * a + tau);  // T - T0
      dx[sx::v] = a;
      dx[sx::w] = d.G * a;
      dx[sx::e_abs] = pull * v;
      dx[sx::q_cw2] = load_integrand(d, c, w);
      dx[sx::q_w2] = w * w;
      dx[sx::q_w] = w;
      dx[sx::q_tension] = T0 + pull;
      dx[sx::q_load] = c;
      return;
    }
    case Mode::stuck:
      return;
  }
}

// The clutch force T - T0 of the coupled buoy with the table's load fraction.
template <std::size_t NX>
double ChainActuatedSystem<NX>::table_clutch_force(double t, const State& x) const {
  const Drivetrain& d = this->p_.drive;
  const double w = d.G * x[sx::v];
  return clutch_force(d, this->buoy_mass(), this->inv_coupled_mass_, this->total_force(t, x),
                      shaft_torque(d, w, load_at(w), true));
}

template <std::size_t NX>
double ChainActuatedSystem<NX>::relay_guard(const State& x) const {
  if (!this->relay_active() || this->shaft_stopped_) return 1.0;
  const double rpm = to_rpm(x[sx::w]);
  return this->load_ ? rpm - this->p_.relay.off_rpm : this->p_.relay.on_rpm - rpm;
}

// Five guards in a fixed layout (1.0 where a slot has nothing to watch): held: release, taut,
// shaft stop, relay; declutched: the inhibit's end, shaft stop, relay, direction; otherwise the
// base's (up to three) and the direction of a free buoy; last the controller's tick.
template <std::size_t NX>
int ChainActuatedSystem<NX>::guards(const State& x, double t, Guards& g) const {
  g.fill(1.0);
  const double direction = falling_ ? -x[sx::v] : x[sx::v];
  if (held_) {
    g[0] = release_t_ - t;
    g[1] = taut_guard(t, x);
    g[2] = this->shaft_stopped_ ? 1.0 : x[sx::w];
    g[3] = relay_guard(x);
  } else if (inhibit_) {
    g[0] = inhibit_t_ - t;
    g[1] = this->shaft_stopped_ ? 1.0 : x[sx::w];
    g[2] = relay_guard(x);
    g[3] = direction;
  } else {
    typename Base::Guards gb{};
    const int nb = Base::guards(x, t, gb);
    for (int i = 0; i < nb; ++i) g[static_cast<std::size_t>(i)] = gb[static_cast<std::size_t>(i)];
    if (table_ && this->mode_ == Mode::coupled) g[0] = table_clutch_force(t, x);
    if (this->mode_ == Mode::free && reversal_policy()) {
      // A falling buoy turning upward is the reversal (not the base's rest rule on a shaft at
      // rest: the brake or the inhibit acts first).
      if (falling_ && this->shaft_stopped_) g[0] = 1.0;
      g[3] = direction;
    }
  }
  if (act_.controller != nullptr) g[4] = next_tick_ - t;
  return max_guards;
}

template <std::size_t NX>
void ChainActuatedSystem<NX>::set_direction(double t, const State& x) {
  if (this->mode_ != Mode::free) {
    falling_ = false;
    return;
  }
  const double v = x[sx::v];
  falling_ = v < 0.0 || (v == 0.0 && this->total_force_at_rest(t, x) < 0.0);
  if (falling_) armed_ = true;
}

// docs/model.md §17.5: the start of an upstroke: the brake holds the buoy (latch) or the clutch
// is inhibited (declutch).
template <std::size_t NX>
void ChainActuatedSystem<NX>::reversal(double t, State& x) {
  ++rec_.reversals;
  armed_ = false;
  falling_ = false;
  const bool shaft_at_rest = this->shaft_stopped_ || this->mode_ != Mode::free;
  if (shaft_at_rest) {
    x[sx::w] = 0.0;
    this->shaft_stopped_ = true;
  }
  if (act_.latch_time > 0.0) {
    held_ = true;
    this->mode_ = Mode::stuck;
    // The fixed-step scheme finds the buoy a little past ż = 0: the brake takes its kinetic
    // energy, a loss of the buoy's balance (§14; the paper's drivetrain balance does not hold the
    // buoy's kinetic energy).
    if constexpr (Base::cummins) this->loss_ += 0.5 * this->buoy_mass() * x[sx::v] * x[sx::v];
    x[sx::v] = 0.0;
    release_t_ = t + act_.latch_time;
    rec_.held.emplace_back(t, release_t_);
  } else {
    inhibit_ = true;
    this->mode_ = Mode::free;
    inhibit_t_ = t + act_.declutch_time;
    rec_.declutched.emplace_back(t, inhibit_t_);
  }
}

// The brake lets go at t_r + T_L: a free buoy at rest (the shaft turning), or the rest rule.
template <std::size_t NX>
void ChainActuatedSystem<NX>::release(double t, State& x) {
  held_ = false;
  x[sx::v] = 0.0;
  if (this->shaft_stopped_) {
    this->settle_at_rest(t, x);  // stuck, falls or breaks away (no new reversal: not armed)
  } else {
    this->mode_ = Mode::free;
  }
  set_direction(t, x);
}

// The chain went slack under the held buoy (T0 + F < 0): it falls free.
template <std::size_t NX>
void ChainActuatedSystem<NX>::fail_latch(double t, State& x) {
  held_ = false;
  ++rec_.latch_failures;
  rec_.held.back().second = t;
  rec_.unheld.emplace_back(t, release_t_);
  x[sx::v] = 0.0;
  this->mode_ = Mode::free;
  this->count(EventKind::fall);
  falling_ = true;
  armed_ = true;
}

// The clutch may engage again: at once (a plastic merge) if the buoy rises faster than G omega.
template <std::size_t NX>
void ChainActuatedSystem<NX>::end_inhibit(double t, State& x) {
  inhibit_ = false;
  const double v = x[sx::v];
  if (v > 0.0 && this->p_.drive.G * v >= x[sx::w]) {
    this->shaft_stopped_ = false;
    this->merge_and_engage(t, x);
  }
  set_direction(t, x);
}

template <std::size_t NX>
void ChainActuatedSystem<NX>::shaft_stop(State& x) {
  this->loss_ += 0.5 * this->p_.drive.inertia * x[sx::w] * x[sx::w];
  x[sx::w] = 0.0;
  this->shaft_stopped_ = true;
  this->count(EventKind::shaft_stop);
}

// A controller's tick: the new threshold, the relay re-decided on it (a sliding relay leaves the
// threshold it slid on).
template <std::size_t NX>
void ChainActuatedSystem<NX>::tick(double t, State& x) {
  ChainMeasurement m;
  m.t = t;
  m.z = x[sx::z];
  m.v = x[sx::v];
  m.omega = this->mode_ == Mode::coupled ? this->p_.drive.G * x[sx::v] : x[sx::w];
  m.threshold_rpm = this->p_.relay.on_rpm;
  m.electrical_energy_j = electrical_energy(this->p_.drive, x[sx::q_cw2]);
  const double L = std::max(0.0, act_.controller->tick(m));
  ++rec_.ticks;
  next_tick_ += act_.controller->period();
  rec_.thresholds.emplace_back(t, L);
  this->p_.relay.on_rpm = L;
  this->p_.relay.off_rpm = L - hysteresis_;
  this->omega_L_ = from_rpm(L);
  if (this->mode_ == Mode::sliding) {
    this->mode_ = Mode::coupled;
    this->count(EventKind::slide_exit);
  }
  const bool turning = this->mode_ == Mode::coupled || !this->shaft_stopped_;
  this->set_load(this->p_.relay.next(this->load_, turning ? to_rpm(m.omega) : 0.0));
  this->chatter_ = false;
}

// The base's switching rule, and a breakaway from rest after a downstroke is a reversal.
template <std::size_t NX>
void ChainActuatedSystem<NX>::base_handle(int guard, double t, State& x) {
  const Mode before = this->mode_;
  const auto breakaways = this->events_[static_cast<std::size_t>(EventKind::breakaway)];
  Base::handle(guard, t, x);
  const bool broke_away =
      this->events_[static_cast<std::size_t>(EventKind::breakaway)] > breakaways;
  if (broke_away && armed_ && reversal_policy()) {
    reversal(t, x);
    return;
  }
  if (this->mode_ == Mode::free && before != Mode::free) set_direction(t, x);
}

template <std::size_t NX>
void ChainActuatedSystem<NX>::handle(int guard, double t, State& x) {
  if (guard == 4) {
    tick(t, x);
    return;
  }
  if (held_) {
    switch (guard) {
      case 0:
        release(t, x);
        break;
      case 1:
        fail_latch(t, x);
        break;
      case 2:
        shaft_stop(x);
        break;
      default:
        this->set_load(!this->load_);
        break;
    }
    return;
  }
  if (inhibit_) {
    switch (guard) {
      case 0:
        end_inhibit(t, x);
        break;
      case 1:
        shaft_stop(x);
        break;
      case 2:
        this->set_load(!this->load_);
        break;
      default:  // the buoy turns while declutched: only the direction is followed
        falling_ = !falling_;
        break;
    }
    return;
  }
  if (guard == 3) {  // a free buoy's direction
    if (falling_ && armed_) {
      reversal(t, x);
    } else {
      falling_ = !falling_;
      if (falling_) armed_ = true;
    }
    return;
  }
  base_handle(guard, t, x);
}

// docs/model.md §5 for the actuated system: the same rules re-decided after each fixed step.
template <std::size_t NX>
void ChainActuatedSystem<NX>::after_fixed_step(double t, State& x) {
  const double tick_slack = 1e-9 * (1.0 + std::abs(t));
  if (held_) {
    x[sx::v] = 0.0;
    if (!this->shaft_stopped_ && x[sx::w] <= 0.0) shaft_stop(x);
    if (taut_guard(t, x) < 0.0) {
      fail_latch(t, x);
    } else if (t >= release_t_ - tick_slack) {
      release(t, x);
    } else if (!this->shaft_stopped_) {
      this->relay_after_fixed_step(x);
    }
  } else if (inhibit_) {
    if (!this->shaft_stopped_ && x[sx::w] <= 0.0) shaft_stop(x);
    falling_ = x[sx::v] < 0.0;
    if (t >= inhibit_t_ - tick_slack) {
      end_inhibit(t, x);
    } else if (!this->shaft_stopped_) {
      this->relay_after_fixed_step(x);
    }
  } else if (this->mode_ == Mode::free && reversal_policy() && falling_ && x[sx::v] >= 0.0 &&
             armed_) {
    reversal(t, x);
  } else {
    const Mode before = this->mode_;
    const auto breakaways = this->events_[static_cast<std::size_t>(EventKind::breakaway)];
    if (table_ && this->mode_ == Mode::coupled && x[sx::v] > 0.0) {
      // The base's rule with the table's c in the clutch force (the relay is not used).
      x[sx::w] = this->p_.drive.G * x[sx::v];
      if (table_clutch_force(t, x) <= 0.0) {
        this->mode_ = Mode::free;
        this->shaft_stopped_ = false;
        this->count(EventKind::release);
      }
    } else {
      Base::after_fixed_step(t, x);
    }
    const bool broke_away =
        this->events_[static_cast<std::size_t>(EventKind::breakaway)] > breakaways;
    if (broke_away && armed_ && reversal_policy()) {
      reversal(t, x);
    } else if (this->mode_ == Mode::free && before != Mode::free) {
      set_direction(t, x);
    } else if (this->mode_ == Mode::free && !falling_ && x[sx::v] < 0.0) {
      falling_ = true;
      armed_ = true;
    }
  }
  if (act_.controller != nullptr && t >= next_tick_ - tick_slack) tick(t, x);
}

template <std::size_t NX>
void ChainActuatedSystem<NX>::track_peaks(double t, const State& x) const {
  if (t < peak_start_ || t > peak_end_) return;
  peak_excursion_ = std::max(peak_excursion_, std::abs(x[sx::z] - this->z_eq_));
  peak_speed_ = std::max(peak_speed_, held_ ? 0.0 : std::abs(x[sx::v]));
}

template <std::size_t NX>
Probe ChainActuatedSystem<NX>::probe(double t, const State& x) const {
  track_peaks(t, x);
  const Drivetrain& d = this->p_.drive;
  if (held_) {
    Probe p;
    p.omega = x[sx::w];
    p.load = load_at(p.omega);
    p.tension = this->p_.T0 + this->total_force_at_rest(t, x);
    return p;
  }
  Probe p = Base::probe(t, x);
  if (table_) {
    p.load = load_at(p.omega);
    if (this->mode_ == Mode::coupled) {
      p.tension = this->p_.T0 + clutch_force(d, this->buoy_mass(), this->inv_coupled_mass_,
                                             this->total_force(t, x),
                                             shaft_torque(d, p.omega, p.load, true));
    }
  }
  return p;
}

template <std::size_t NX>
Sample ChainActuatedSystem<NX>::sample(double t, const State& x) const {
  Sample s = Base::sample(t, x);
  const Probe p = probe(t, x);
  s.omega = p.omega;
  s.rpm = to_rpm(p.omega);
  s.load = p.load;
  s.tension = p.tension;
  s.power = electrical_power(this->p_.drive, s.load, s.omega);
  if (held_) s.v = 0.0;
  return s;
}

template class ChainActuatedSystem<0>;
template class ChainActuatedSystem<sxc::integrals>;
template class ChainActuatedSystem<sxc::integrals + 4>;
template class ChainActuatedSystem<sxc::integrals + 8>;
template class ChainActuatedSystem<sxc::integrals + 16>;

}  // namespace wavebuoy
