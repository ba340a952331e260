// libFuzzer target for the bench's tension-input reader (include/wavebuoy/run/bench.hpp).
#include <cmath>

#include "fuzz_reader.hpp"
#include "wavebuoy/run/bench.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace wavebuoy;
  return fuzz::run_reader(
      data, size, [](const std::string& t) { return parse_tension_csv(t, "fuzz.csv"); },
      [](const TensionRecord& r) {
        WAVEBUOY_FUZZ_REQUIRE(r.t.size() == r.tension.size() && r.t.size() >= 2);
        for (std::size_t j = 0; j < r.t.size(); ++j) {
          WAVEBUOY_FUZZ_REQUIRE(std::isfinite(r.t[j]) && std::isfinite(r.tension[j]));
          if (j > 0) WAVEBUOY_FUZZ_REQUIRE(r.t[j] > r.t[j - 1]);
        }
      });
}
