// libFuzzer target for the numeric CSV-column reader and the gzip inputs of the loads statistics
// (include/wavebuoy/io/csv_columns.hpp: `wavebuoy contour --input`, `extremes --series`,
// `loads --series`).
#include <cmath>
#include <string>

#include "fuzz_reader.hpp"
#include "wavebuoy/io/csv_columns.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace wavebuoy;
  return fuzz::run_reader(
      data, size,
      [](const std::string& t) {
        return read_csv_numeric_columns(gunzip_if_compressed(t, "fuzz.csv.gz"), "fuzz.csv",
                                        {"Hm0", "Te"});
      },
      [&](const CsvNumericColumns& c) {
        // The reader's promises: the asked columns, one value per data row in each (a number or
        // NaN for an empty cell), rows on increasing lines.
        WAVEBUOY_FUZZ_REQUIRE(c.names.size() == 2 && c.columns.size() == 2);
        WAVEBUOY_FUZZ_REQUIRE(!c.lines.empty());
        WAVEBUOY_FUZZ_REQUIRE(c.columns[0].size() == c.lines.size());
        WAVEBUOY_FUZZ_REQUIRE(c.columns[1].size() == c.lines.size());
        for (std::size_t i = 1; i < c.lines.size(); ++i) {
          WAVEBUOY_FUZZ_REQUIRE(c.lines[i] > c.lines[i - 1]);
        }
      });
}
