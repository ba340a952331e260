// docs/model.md §4–§5: switching rules of the buoy + drivetrain hybrid system, the paper's model
// (BuoySystem = BasicBuoySystem<0>); the members are in buoy_system_impl.hpp.
#include "buoy_system_impl.hpp"

namespace wavebuoy {

template class BasicBuoySystem<0>;

}  // namespace wavebuoy
