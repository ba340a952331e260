// libFuzzer target for the power-matrix CSV reader (include/wavebuoy/study/matrix.hpp).
#include <cmath>

#include "fuzz_reader.hpp"
#include "wavebuoy/study/matrix.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace wavebuoy;
  return fuzz::run_reader(
      data, size, [](const std::string& t) { return parse_power_matrix_csv(t, "fuzz.csv"); },
      [](const PowerMatrix& m) {
        WAVEBUOY_FUZZ_REQUIRE(!m.hs.empty() && !m.te.empty());
        WAVEBUOY_FUZZ_REQUIRE(m.power.size() == m.hs.size() * m.te.size());
        WAVEBUOY_FUZZ_REQUIRE(m.spread.size() == m.power.size());
        WAVEBUOY_FUZZ_REQUIRE(m.seeds >= 1);
        for (std::size_t i = 0; i < m.hs.size(); ++i) {
          WAVEBUOY_FUZZ_REQUIRE(std::isfinite(m.hs[i]) && m.hs[i] > 0.0);
          if (i > 0) WAVEBUOY_FUZZ_REQUIRE(m.hs[i] > m.hs[i - 1]);
        }
        for (std::size_t j = 0; j < m.te.size(); ++j) {
          WAVEBUOY_FUZZ_REQUIRE(std::isfinite(m.te[j]) && m.te[j] > 0.0);
          if (j > 0) WAVEBUOY_FUZZ_REQUIRE(m.te[j] > m.te[j - 1]);
        }
        for (std::size_t k = 0; k < m.power.size(); ++k) {
          WAVEBUOY_FUZZ_REQUIRE(std::isfinite(m.power[k]) && m.power[k] >= 0.0);
          WAVEBUOY_FUZZ_REQUIRE(std::isfinite(m.spread[k]) && m.spread[k] >= 0.0);
        }
      });
}
