// docs/model.md §17.4: the MPC (mpc.hpp) as the law of a TickedPolicy (linear.hpp) over a Cummins
// system of the model with a linear PTO: at each tick it measures (z - z_eq, z', the radiation
// states), predicts the excitation force over the horizon (perfect prediction: the run's own
// linear excitation), solves, and applies the plan's first force. A solve that is not optimal is
// counted and replaced by the rest of the last optimal plan (or, without one, its own first force
// clamped to the bounds).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <tuple>
#include <utility>
#include <vector>

#include "wavebuoy/control/mpc.hpp"
#include "wavebuoy/model/buoy_system.hpp"

namespace wavebuoy::control {

// The radiation model with its modes in a Cummins system's state order (oscillating pairs
// first, then the real modes), so that the system's radiation states are the MPC's.
inline RadiationModel in_system_order(const RadiationModel& r) {
  RadiationModel out;
  out.added_mass_inf = r.added_mass_inf;
  for (const RadiationMode& m : r.modes) {
    if (m.omega > 0.0) out.modes.push_back(m);
  }
  for (const RadiationMode& m : r.modes) {
    if (!(m.omega > 0.0)) out.modes.push_back(m);
  }
  return out;
}

class MpcLaw {
 public:
  // `model.radiation` in the system's state order (in_system_order); `tick` = control.dt.
  MpcLaw(const MpcModel& model, const MpcOptions& options, double tick)
      : mpc_(model, options),
        order_(model.radiation.order()),
        state_(2 + order_),
        excitation_(mpc_.steps() + 1),
        shift_(
            std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(tick / options.dt)))) {}

  template <class System, class State>
  double force(const System& sys, double t, const State& x, std::uint64_t tick) {
    state_[0] = x[sx::z] - sys.equilibrium_z();
    state_[1] = x[sx::v];
    if constexpr (std::tuple_size_v < State >> sxc::rad0) {
      for (std::size_t i = 0; i < order_; ++i) state_[2 + i] = x[sxc::rad0 + i];
    }
    const double h = mpc_.options().dt;
    for (std::size_t k = 0; k < excitation_.size(); ++k) {
      excitation_[k] = sys.excitation_force(t + static_cast<double>(k) * h);
    }
    const double previous = tick == 0 ? 0.0 : sys.pto_command_force();
    const MpcSolution& sol = mpc_.solve(state_, excitation_, previous);
    ++solves_;
    seconds_ += sol.solve_seconds;
    max_seconds_ = std::max(max_seconds_, sol.solve_seconds);
    if (sol.optimal) {
      plan_ = sol.force;
      plan_next_ = shift_;
      return sol.force.front();
    }
    ++failures_;
    if (plan_next_ < plan_.size()) {
      const double planned = plan_[plan_next_];
      plan_next_ += shift_;
      return planned;
    }
    const MpcOptions& o = mpc_.options();
    double u = sol.force.empty() ? previous : sol.force.front();
    if (std::isfinite(o.max_force_rate)) {
      const double dr = o.max_force_rate * h;
      u = std::clamp(u, previous - dr, previous + dr);
    }
    if (std::isfinite(o.max_force)) u = std::clamp(u, -o.max_force, o.max_force);
    return u;
  }

  [[nodiscard]] std::uint64_t solves() const { return solves_; }
  [[nodiscard]] std::uint64_t failures() const { return failures_; }
  [[nodiscard]] double solve_seconds() const { return seconds_; }
  [[nodiscard]] double max_solve_seconds() const { return max_seconds_; }

 private:
  MpcController mpc_;
  std::size_t order_;
  std::vector<double> state_, excitation_;
  std::size_t shift_;
  std::vector<double> plan_;
  std::size_t plan_next_ = 0;
  std::uint64_t solves_ = 0, failures_ = 0;
  double seconds_ = 0.0, max_seconds_ = 0.0;
};

}  // namespace wavebuoy::control
