// libFuzzer target for the NDBC swden reader (include/wavebuoy/sea/ndbc.hpp).
#include <cmath>

#include "fuzz_reader.hpp"
#include "wavebuoy/sea/ndbc.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace wavebuoy;
  return fuzz::run_reader(
      data, size, [](const std::string& t) { return parse_swden(t, "fuzz.txt"); },
      [](const SwdenData& d) {
        WAVEBUOY_FUZZ_REQUIRE(d.frequency.size() >= 2);
        for (std::size_t i = 0; i < d.frequency.size(); ++i) {
          WAVEBUOY_FUZZ_REQUIRE(d.frequency[i] > 0.0 && std::isfinite(d.frequency[i]));
          if (i > 0) WAVEBUOY_FUZZ_REQUIRE(d.frequency[i] > d.frequency[i - 1]);
        }
        WAVEBUOY_FUZZ_REQUIRE(d.time.size() == d.density.size());
        for (std::size_t r = 0; r < d.density.size(); ++r) {
          WAVEBUOY_FUZZ_REQUIRE(d.density[r].size() == d.frequency.size());
          for (double v : d.density[r]) WAVEBUOY_FUZZ_REQUIRE(std::isnan(v) || v >= 0.0);
          const DiscreteSpectrum s = swden_spectrum(d, r);
          for (double w : s.df) WAVEBUOY_FUZZ_REQUIRE(std::isfinite(w));
        }
      });
}
