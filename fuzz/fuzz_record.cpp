// libFuzzer target for the elevation-record reader (include/wavebuoy/sea/spectra.hpp).
#include <cmath>

#include "fuzz_reader.hpp"
#include "wavebuoy/sea/spectra.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace wavebuoy;
  return fuzz::run_reader(
      data, size, [](const std::string& t) { return parse_elevation_record(t, "fuzz.csv"); },
      [](const ElevationRecord& r) {
        WAVEBUOY_FUZZ_REQUIRE(r.t.size() == r.eta.size() && r.t.size() >= 8);
        for (std::size_t j = 0; j < r.t.size(); ++j) {
          WAVEBUOY_FUZZ_REQUIRE(std::isfinite(r.t[j]) && std::isfinite(r.eta[j]));
          WAVEBUOY_FUZZ_REQUIRE(std::abs(r.eta[j]) <= kMaxRecordElevationM);  // issue #23
          if (j > 0) WAVEBUOY_FUZZ_REQUIRE(r.t[j] > r.t[j - 1]);
        }
      });
}
