// libFuzzer target for the chain drive's load-table reader (include/wavebuoy/control/
// chain_policy.hpp, docs/model.md §17.5).
#include <cmath>
#include <string>

#include "fuzz_reader.hpp"
#include "wavebuoy/control/chain_policy.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace wavebuoy;
  return fuzz::run_reader(
      data, size, [](const std::string& t) { return parse_load_table(t, "fuzz.csv"); },
      [&](const LoadTable& t) {
        // The reader's promises: one row or more, rpm finite and strictly increasing, load in
        // [0, 1]; the law between and beyond the rows stays in [0, 1].
        WAVEBUOY_FUZZ_REQUIRE(!t.empty() && t.rpm.size() == t.load.size());
        for (std::size_t j = 0; j < t.rpm.size(); ++j) {
          WAVEBUOY_FUZZ_REQUIRE(std::isfinite(t.rpm[j]));
          WAVEBUOY_FUZZ_REQUIRE(t.load[j] >= 0.0 && t.load[j] <= 1.0);
          if (j > 0) WAVEBUOY_FUZZ_REQUIRE(t.rpm[j] > t.rpm[j - 1]);
          const double mid = j > 0 ? 0.5 * (t.rpm[j] + t.rpm[j - 1]) : t.rpm[j] - 1.0;
          const double c = t(mid);
          WAVEBUOY_FUZZ_REQUIRE(c >= 0.0 && c <= 1.0);
        }
        WAVEBUOY_FUZZ_REQUIRE(t(t.rpm.back() + 1.0) == t.load.back());
      });
}
