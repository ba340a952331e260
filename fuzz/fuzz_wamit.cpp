// libFuzzer target for the WAMIT .out reader (include/wavebuoy/bem/database.hpp).
#include <cmath>

#include "fuzz_reader.hpp"
#include "wavebuoy/bem/database.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace wavebuoy;
  return fuzz::run_reader(
      data, size, [](const std::string& t) { return parse_wamit_out(t, "fuzz.out"); },
      [](const HeaveDatabase& db) {
        WAVEBUOY_FUZZ_REQUIRE(db.omega.size() >= 2);
        WAVEBUOY_FUZZ_REQUIRE(db.added_mass.size() == db.omega.size() &&
                              db.damping.size() == db.omega.size());
        for (std::size_t i = 0; i < db.omega.size(); ++i) {
          WAVEBUOY_FUZZ_REQUIRE(std::isfinite(db.omega[i]) && db.omega[i] > 0.0);
          if (i > 0) WAVEBUOY_FUZZ_REQUIRE(db.omega[i] > db.omega[i - 1]);
          WAVEBUOY_FUZZ_REQUIRE(std::isfinite(db.added_mass[i]) && std::isfinite(db.damping[i]));
        }
        WAVEBUOY_FUZZ_REQUIRE(db.irf_t.size() == db.irf_k.size());
        for (const auto& rows : {db.excitation, db.froude_krylov, db.diffraction})
          for (const auto& row : rows) {
            WAVEBUOY_FUZZ_REQUIRE(row.size() == db.omega.size());
            for (const auto& x : row)
              WAVEBUOY_FUZZ_REQUIRE(std::isfinite(x.real()) && std::isfinite(x.imag()));
          }
        WAVEBUOY_FUZZ_REQUIRE(db.headings.size() == db.excitation.size());
      });
}
