// libFuzzer target for the bench's tension-input reader (include/wavebuoy/run/bench.hpp).
#include <algorithm>
#include <cmath>
#include <string>

#include "fuzz_reader.hpp"
#include "wavebuoy/run/bench.hpp"

namespace {

// The comma count of every non-blank line (a BOM and a trailing CR aside), -1 if they differ:
// issue #23's promise, every row has the header's cells.
int common_comma_count(const std::string& input) {
  // The reader drops a leading BOM (files.hpp's without_bom): the line it began is then blank.
  const std::string text = input.rfind("\xEF\xBB\xBF", 0) == 0 ? input.substr(3) : input;
  int common = -2;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t nl = text.find('\n', pos);
    const std::string line =
        text.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos);
    pos = nl == std::string::npos ? text.size() + 1 : nl + 1;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const int n = static_cast<int>(std::count(line.begin(), line.end(), ','));
    if (common == -2) common = n;
    if (n != common) return -1;
  }
  return common;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace wavebuoy;
  const std::string input(reinterpret_cast<const char*>(data), size);
  return fuzz::run_reader(
      data, size, [](const std::string& t) { return parse_tension_csv(t, "fuzz.csv"); },
      [&](const TensionRecord& r) {
        WAVEBUOY_FUZZ_REQUIRE(common_comma_count(input) >= 0);
        WAVEBUOY_FUZZ_REQUIRE(r.t.size() == r.tension.size() && r.t.size() >= 2);
        for (std::size_t j = 0; j < r.t.size(); ++j) {
          WAVEBUOY_FUZZ_REQUIRE(std::isfinite(r.t[j]) && std::isfinite(r.tension[j]));
          if (j > 0) WAVEBUOY_FUZZ_REQUIRE(r.t[j] > r.t[j - 1]);
        }
      });
}
