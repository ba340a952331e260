// libFuzzer target for the WAMIT .out reader (include/wavebuoy/bem/database.hpp).
#include <algorithm>
#include <cmath>

#include "fuzz_reader.hpp"
#include "wavebuoy/bem/database.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace wavebuoy;
  return fuzz::run_reader(
      data, size, [](const std::string& t) { return parse_wamit_out(t, "fuzz.out"); },
      [](const HeaveDatabase& db) {
        // docs/model.md §14.2, "Checks on reading".
        WAVEBUOY_FUZZ_REQUIRE(db.omega.size() >= BemLimits::min_frequencies &&
                              db.omega.size() <= BemLimits::max_frequencies);
        WAVEBUOY_FUZZ_REQUIRE(std::isfinite(db.rho) && db.rho > 0.0 && std::isfinite(db.g) &&
                              db.g > 0.0);
        double bmax = 0.0;
        for (double b : db.damping) bmax = std::max(bmax, b);
        WAVEBUOY_FUZZ_REQUIRE(bmax > 0.0);
        for (double b : db.damping) WAVEBUOY_FUZZ_REQUIRE(b >= -BemLimits::negative_damping * bmax);
        WAVEBUOY_FUZZ_REQUIRE(db.damping.back() <= BemLimits::damping_at_omega_max * bmax);
        WAVEBUOY_FUZZ_REQUIRE(db.omega.back() <= BemLimits::max_omega);
        WAVEBUOY_FUZZ_REQUIRE(std::isfinite(db.added_mass_inf) && db.added_mass_inf > 0.0);
        WAVEBUOY_FUZZ_REQUIRE(std::isnan(db.stiffness) ||
                              (std::isfinite(db.stiffness) && db.stiffness > 0.0));
        WAVEBUOY_FUZZ_REQUIRE(std::isnan(db.volume) ||
                              (std::isfinite(db.volume) && db.volume > 0.0));
        for (std::size_t i = 0; i < db.irf_k.size(); ++i) {
          WAVEBUOY_FUZZ_REQUIRE(std::isfinite(db.irf_t[i]) && std::isfinite(db.irf_k[i]));
          if (i > 0) WAVEBUOY_FUZZ_REQUIRE(db.irf_t[i] > db.irf_t[i - 1]);
        }
        WAVEBUOY_FUZZ_REQUIRE(!db.irf_k.empty() && db.irf_k.front() > 0.0);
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
