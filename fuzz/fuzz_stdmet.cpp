// libFuzzer target for the NDBC stdmet reader and the scatter table
// (include/wavebuoy/sea/ndbc.hpp).
#include <cmath>

#include "fuzz_reader.hpp"
#include "wavebuoy/sea/ndbc.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace wavebuoy;
  return fuzz::run_reader(
      data, size, [](const std::string& t) { return parse_stdmet(t, "fuzz.txt"); },
      [](const StdmetData& d) {
        for (const auto& r : d.records) {
          WAVEBUOY_FUZZ_REQUIRE(r.time.month >= 1 && r.time.month <= 12);
          WAVEBUOY_FUZZ_REQUIRE(r.time.day >= 1 && r.time.day <= 31);
          WAVEBUOY_FUZZ_REQUIRE(r.time.hour >= 0 && r.time.hour <= 23);
          WAVEBUOY_FUZZ_REQUIRE(r.time.minute >= 0 && r.time.minute <= 59);
          for (double v : {r.wvht, r.dpd, r.apd}) WAVEBUOY_FUZZ_REQUIRE(std::isnan(v) || v >= 0.0);
        }
        // The IEC bins of the record (values >= 99 are missing, so the bins stay few): the table
        // counts each valid sea state once, and a record without one is a ConfigError.
        for (const PeriodSource p : {PeriodSource::apd, PeriodSource::dpd}) {
          ScatterOptions o;
          o.period = p;
          const ScatterTable t = scatter_table(d, {}, {}, o);
          double total = 0.0;
          for (double c : t.count) total += c;
          WAVEBUOY_FUZZ_REQUIRE(t.records > 0.0);
          WAVEBUOY_FUZZ_REQUIRE(total + t.outside == t.records);
          WAVEBUOY_FUZZ_REQUIRE(t.records + t.skipped == static_cast<double>(d.records.size()));
        }
      });
}
