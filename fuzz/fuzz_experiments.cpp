// libFuzzer target for the bench-experiments reader (include/wavebuoy/study/calibrate.hpp).
#include <cmath>

#include "fuzz_reader.hpp"
#include "wavebuoy/study/calibrate.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace wavebuoy;
  return fuzz::run_reader(
      data, size, [](const std::string& t) { return parse_experiments(t, "fuzz.csv"); },
      [](const std::vector<Experiment>& es) {
        WAVEBUOY_FUZZ_REQUIRE(!es.empty());
        for (const auto& e : es) {
          WAVEBUOY_FUZZ_REQUIRE(!e.name.empty());
          for (double v : {e.amplitude_m, e.frequency_hz, e.inertia_kgm2}) {
            WAVEBUOY_FUZZ_REQUIRE(std::isfinite(v) && v > 0.0);
          }
          WAVEBUOY_FUZZ_REQUIRE(e.mean_power_w || e.mean_rpm);
          if (e.mean_power_w) WAVEBUOY_FUZZ_REQUIRE(std::isfinite(*e.mean_power_w));
          if (e.mean_rpm) WAVEBUOY_FUZZ_REQUIRE(std::isfinite(*e.mean_rpm));
        }
      });
}
