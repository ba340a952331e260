// docs/model.md §17: a hybrid system of the model under a control policy. The policy sits between
// the model's actuators (the linear PTO's command, set_pto_command) and the integrators: its
// switching laws are guards after the system's own (latch at z' = 0, release at t + T_L, the
// ticks of a discrete-time controller), handled like the clutch's events by the adaptive scheme
// and re-decided after each step by the fixed-step one. The integrators see a System as before.
#pragma once

#include <array>
#include <utility>

namespace wavebuoy::control {

// A Policy provides
//   static constexpr int max_guards;                          // how many guards it adds
//   void start(System& sys, double t, State& x);              // before the first step
//   void guards(const System& sys, const State& x, double t, double* g) const;  // max_guards
//   void handle(int i, System& sys, double t, State& x);      // guard i became negative at t
//   void after_fixed_step(System& sys, double t, State& x);   // the fixed-step scheme's rule
template <class System, class Policy>
class Controlled : public System {
 public:
  using State = typename System::State;
  static constexpr int system_guards = System::max_guards;
  static constexpr int max_guards = System::max_guards + Policy::max_guards;
  using Guards = std::array<double, max_guards>;

  Controlled(System system, Policy policy)
      : System(std::move(system)), policy_(std::move(policy)) {}

  // The system's initial state, then the policy's first decision (its command at t = 0).
  [[nodiscard]] State initial_state() {
    State x = System::initial_state();
    policy_.start(base(), 0.0, x);
    return x;
  }

  // The system's guards in their slots (unused ones +1: never crossing), then the policy's.
  int guards(const State& x, double t, Guards& g) const {
    typename System::Guards own{};
    const int n = System::guards(x, t, own);
    for (int i = 0; i < system_guards; ++i) g[i] = i < n ? own[i] : 1.0;
    policy_.guards(base(), x, t, g.data() + system_guards);
    return max_guards;
  }
  void handle(int i, double t, State& x) {
    if (i < system_guards) {
      System::handle(i, t, x);
    } else {
      policy_.handle(i - system_guards, base(), t, x);
    }
  }
  void after_fixed_step(double t, State& x) {
    System::after_fixed_step(t, x);
    policy_.after_fixed_step(base(), t, x);
  }

  [[nodiscard]] const Policy& policy() const { return policy_; }
  [[nodiscard]] Policy& policy() { return policy_; }

 private:
  System& base() { return *this; }
  const System& base() const { return *this; }
  Policy policy_;
};

}  // namespace wavebuoy::control
