// libFuzzer target for the hull profile's CSV reader (buoy.profile_file, docs/model.md §18).
#include <cmath>
#include <string>

#include "fuzz_reader.hpp"
#include "wavebuoy/config/config.hpp"
#include "wavebuoy/model/hull.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace wavebuoy;
  return fuzz::run_reader(
      data, size, [](const std::string& t) { return parse_profile_csv(t, "fuzz.csv"); },
      [&](const hull::Profile& p) {
        // The reader's promises: a valid profile (hull::validate), so the hull builds and its
        // hydrostatics are finite and monotonic.
        WAVEBUOY_FUZZ_REQUIRE(p.points.size() >= 2);
        const hull::Hull h = hull::Hull::profile(p);
        WAVEBUOY_FUZZ_REQUIRE(h.total_volume() > 0.0 && std::isfinite(h.total_volume()));
        const double mid = 0.5 * (h.keel() + h.top());
        const double v = h.submerged_volume(mid);
        WAVEBUOY_FUZZ_REQUIRE(v >= 0.0 && v <= h.total_volume() * (1.0 + 1e-12));
        WAVEBUOY_FUZZ_REQUIRE(h.projected_area(mid) >= h.waterplane_area(mid) * (1.0 - 1e-12));
      });
}
