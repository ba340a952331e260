// The names of the drivetrain modes and switching events (docs: docs/model.md §4, §5).
#include "wavebuoy/model/types.hpp"

namespace wavebuoy {

const char* mode_name(Mode mode) {
  switch (mode) {
    case Mode::stuck:
      return "stuck";
    case Mode::free:
      return "free";
    case Mode::coupled:
      return "coupled";
    case Mode::sliding:
      return "sliding";
  }
  return "?";
}

const char* event_name(EventKind kind) {
  switch (kind) {
    case EventKind::engage:
      return "engage";
    case EventKind::release:
      return "release";
    case EventKind::stick:
      return "stick";
    case EventKind::breakaway:
      return "breakaway";
    case EventKind::fall:
      return "fall";
    case EventKind::shaft_stop:
      return "shaft_stop";
    case EventKind::load_on:
      return "load_on";
    case EventKind::load_off:
      return "load_off";
    case EventKind::slide_enter:
      return "slide_enter";
    case EventKind::slide_exit:
      return "slide_exit";
    case EventKind::count_:
      break;
  }
  return "?";
}

}  // namespace wavebuoy
