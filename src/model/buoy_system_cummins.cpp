// docs/model.md §14: the Cummins systems (BasicBuoySystem<NX>, NX > 0: no radiation, up to 4, 8
// and 16 radiation states); the members are in buoy_system_impl.hpp.
#include "buoy_system_impl.hpp"

namespace wavebuoy {

template class BasicBuoySystem<sxc::integrals>;
template class BasicBuoySystem<sxc::integrals + 4>;
template class BasicBuoySystem<sxc::integrals + 8>;
template class BasicBuoySystem<sxc::integrals + 16>;

}  // namespace wavebuoy
