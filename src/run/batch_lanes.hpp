// The SIMD batches' access to the systems (private header): BasicBuoySystem befriends BuoyLanes,
// and its members share the friendship. Of<lanes> (batch.cpp) holds the paper's system
// (BuoySystem) on lanes, CumminsOf<lanes, NX> (batch_cummins.cpp) the Cummins systems
// (BasicBuoySystem<NX>, docs/model.md §14).
#pragma once

#include <cstddef>

namespace wavebuoy {

class BuoyLanes {
 public:
  template <std::size_t lanes>
  class Of;
  template <std::size_t lanes, std::size_t NX>
  class CumminsOf;
};

}  // namespace wavebuoy
