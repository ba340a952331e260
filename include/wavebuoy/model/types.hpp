// The discrete vocabulary of a run (docs/model.md §4, §5): drivetrain modes, switching events and
// the sample an observer reads. A small header, so that the run and summary layers need not include
// the inline hot path of the hybrid systems.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace wavebuoy {

// Bounded time (docs/reliability.md): the most steps a run may take, with either scheme. The
// fixed-step scheme's duration / dt and the adaptive scheme's duration / max_step (the fewest
// steps it can take) above it are refused before the run; the adaptive scheme's derived budget
// (integrate.hpp) is capped by it.
inline constexpr double kStepBudget = 1e8;

// docs/model.md §4 modes.
enum class Mode : std::uint8_t { stuck, free, coupled, sliding };
const char* mode_name(Mode mode);

// Generator law (docs/model.md §4.5, §15): paper = eq. (10) with the linear back torque C_gen
// omega; circuit = the permanent-magnet generator as a circuit (EMF k_e omega, winding R_w and
// L_w, rectifier and resistive load R_L), quasi-steady.
enum class GeneratorModel : std::uint8_t { paper, circuit };

// Switching instants (docs/model.md §5), counted per run.
enum class EventKind : std::uint8_t {
  engage,      // free -> coupled (clutch catches the shaft)
  release,     // coupled -> free (clutch force falls to 0)
  stick,       // -> stuck (at rest, held by static friction)
  breakaway,   // stuck -> coupled
  fall,        // stuck/rest -> free (net force turns downward)
  shaft_stop,  // free shaft spins down to rest
  load_on,
  load_off,
  slide_enter,  // relay trapped on RPM = L: equivalent load fraction c*
  slide_exit,
  count_
};
inline constexpr std::size_t event_kind_count = static_cast<std::size_t>(EventKind::count_);
const char* event_name(EventKind kind);

// What an observer reads at a point of the solution.
struct Sample {
  double t = 0.0, eta = 0.0, z = 0.0, v = 0.0, omega = 0.0, rpm = 0.0;
  double tension = 0.0;  // T [N]
  double power = 0.0;    // P_e [W]
  double load = 0.0;     // c (c* while sliding)
  Mode mode = Mode::stuck;
  // docs/model.md §14 (the Cummins systems; 0 otherwise): the memory force F_mem and the linear
  // PTO's force [N].
  double radiation_force = 0.0, pto_force = 0.0;
};

// Cable tension, shaft speed and load fraction at a point of a run (what the observers track for
// peaks and means), as every hybrid system of the model reports it.
struct Probe {
  double tension = 0.0, omega = 0.0, load = 0.0;
};

// The discrete state every hybrid system of the model keeps (docs/model.md §4, §5): the drivetrain
// mode, the load relay, the kinetic energy lost at switching instants, and the count of each
// kind of event. The buoy and the bench systems derive from it.
class DiscreteState {
 public:
  [[nodiscard]] Mode mode() const { return mode_; }
  [[nodiscard]] bool load_on() const { return load_; }
  // Kinetic energy lost so far in plastic merges and speed snaps at switching instants [J].
  [[nodiscard]] double merge_loss() const { return loss_; }
  [[nodiscard]] const std::array<std::uint64_t, event_kind_count>& event_counts() const {
    return events_;
  }

 protected:
  explicit DiscreteState(Mode initial) : mode_(initial) {}
  void count(EventKind kind) { ++events_[static_cast<std::size_t>(kind)]; }
  // The relay switches (counted as an event when it changes).
  void set_load(bool on) {
    if (on != load_) count(on ? EventKind::load_on : EventKind::load_off);
    load_ = on;
  }

  Mode mode_;
  bool load_ = false;
  double loss_ = 0.0;
  std::array<std::uint64_t, event_kind_count> events_{};
};

}  // namespace wavebuoy
