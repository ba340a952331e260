// libFuzzer target for the bench-experiments reader (include/wavebuoy/study/calibrate.hpp).
#include <cmath>
#include <limits>
#include <set>
#include <string>

#include "fuzz_reader.hpp"
#include "wavebuoy/study/calibrate.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace wavebuoy;
  return fuzz::run_reader(
      data, size, [](const std::string& t) { return parse_experiments(t, "fuzz.csv"); },
      [](const std::vector<Experiment>& es) {
        WAVEBUOY_FUZZ_REQUIRE(!es.empty());
        std::set<std::string> names;
        // Issue #23: values are normal numbers (a subnormal measurement gave "+inf %"), names
        // are unique (a second row of a name was accepted).
        const auto normal = [](double v) {
          return std::isfinite(v) && v >= std::numeric_limits<double>::min();
        };
        for (const auto& e : es) {
          WAVEBUOY_FUZZ_REQUIRE(!e.name.empty());
          WAVEBUOY_FUZZ_REQUIRE(names.insert(e.name).second);
          for (double v : {e.amplitude_m, e.frequency_hz, e.inertia_kgm2}) {
            WAVEBUOY_FUZZ_REQUIRE(normal(v));
          }
          WAVEBUOY_FUZZ_REQUIRE(e.mean_power_w || e.mean_rpm);
          if (e.mean_power_w) WAVEBUOY_FUZZ_REQUIRE(normal(*e.mean_power_w));
          if (e.mean_rpm) WAVEBUOY_FUZZ_REQUIRE(normal(*e.mean_rpm));
        }
      });
}
