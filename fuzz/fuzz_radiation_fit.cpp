// libFuzzer target for the radiation fit (include/wavebuoy/bem/database.hpp, fit_radiation) on
// arbitrary (omega, A, B, K) arrays: docs/model.md §14.2 "Checks on reading" and §14.5.
//
// Input: byte 0 the number of frequencies (mod 64), byte 1 the number of K(t) samples (0: K is
// computed from B), byte 2 the encoding: even = raw doubles (8 bytes each, any bit pattern: NaN,
// inf, subnormals, 1e300), odd = 16-bit values mapped to a physical range (omega increments,
// A, B, t step, K), so that most inputs reach the fit itself. Then omega[n], A[n], B[n], A_inf,
// t[m] (raw) or dt (mapped), K[m]; missing bytes read as 0.
//
// The fit must either refuse the input with a ConfigError naming it ("fuzz") or return what it
// promises: a finite, stable realisation whose B_fit stays dissipative, R^2 <= 1, finite errors,
// `met` consistent with the criteria.
//
// Seeds (fuzz/corpus/radiation_fit/, made on 2026-12-21): `wavebuoy hydro hulme --json -` (the
// R = 0.5 m hemisphere: 25 frequencies, 200 samples of K), `wavebuoy hydro
// tests/data/bem/sphere.h5 --json -` (60 of its 240 frequencies with 255 samples of the file's K,
// without K, and with one K sample NaN), and a Gaussian B(omega) in the mapped encoding.
#include <cmath>
#include <cstring>

#include "fuzz_reader.hpp"
#include "wavebuoy/bem/database.hpp"

namespace {

struct Bytes {
  const std::uint8_t* data;
  std::size_t size, at = 3;
  double raw() {
    std::uint8_t b[8] = {};
    for (auto& x : b) x = at < size ? data[at++] : 0;
    double v = 0.0;
    std::memcpy(&v, b, sizeof v);
    return v;
  }
  double unit() {  // [0, 1]
    const unsigned lo = at < size ? data[at++] : 0;
    const unsigned hi = at < size ? data[at++] : 0;
    return static_cast<double>(lo | (hi << 8)) / 65535.0;
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace wavebuoy;
  if (size < 3) return 0;
  const std::size_t n = data[0] % 64, m = data[1];
  const bool mapped = (data[2] & 1) != 0;
  Bytes in{data, size};
  HeaveDatabase db;
  db.source = "fuzz";
  db.format = "fuzz";
  double w = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    w = mapped ? w + 0.01 + 0.5 * in.unit() : in.raw();
    db.omega.push_back(w);
  }
  for (std::size_t i = 0; i < n; ++i)
    db.added_mass.push_back(mapped ? 2e5 * in.unit() - 2e4 : in.raw());
  for (std::size_t i = 0; i < n; ++i)
    db.damping.push_back(mapped ? 1e5 * (in.unit() - 0.05) : in.raw());
  db.added_mass_inf = mapped ? 2e5 * in.unit() - 1e4 : in.raw();
  const double dt = mapped ? 0.001 + 0.5 * in.unit() : 0.0;
  for (std::size_t i = 0; i < m; ++i)
    db.irf_t.push_back(mapped ? dt * static_cast<double>(i) : in.raw());
  for (std::size_t i = 0; i < m; ++i)
    db.irf_k.push_back(mapped ? 1e5 * (in.unit() - 0.3) : in.raw());
  db.irf_computed = m == 0;
  RadiationFitOptions options;
  try {
    const RadiationFit f = fit_radiation(db, options);
    WAVEBUOY_FUZZ_REQUIRE(f.order >= 1 && f.order == f.model.order());
    WAVEBUOY_FUZZ_REQUIRE(f.order <= 2 * options.max_order);
    WAVEBUOY_FUZZ_REQUIRE(std::isfinite(f.r2) && f.r2 <= 1.0);
    WAVEBUOY_FUZZ_REQUIRE(std::isfinite(f.max_kernel_relative) && f.max_kernel_relative >= 0.0);
    WAVEBUOY_FUZZ_REQUIRE(std::isfinite(f.max_kernel_error) && f.max_kernel_error >= 0.0);
    WAVEBUOY_FUZZ_REQUIRE(std::isfinite(f.damping_error) && std::isfinite(f.added_mass_error));
    WAVEBUOY_FUZZ_REQUIRE(f.min_damping_relative >= -BemLimits::negative_damping);
    WAVEBUOY_FUZZ_REQUIRE(
        !f.met || (f.max_kernel_relative <= options.max_kernel_error && f.r2 >= options.min_r2));
    WAVEBUOY_FUZZ_REQUIRE(!f.candidates.empty());
    WAVEBUOY_FUZZ_REQUIRE(std::isfinite(f.model.added_mass_inf) && f.model.added_mass_inf > 0.0);
    for (const RadiationMode& x : f.model.modes) {
      WAVEBUOY_FUZZ_REQUIRE(std::isfinite(x.sigma) && x.sigma < 0.0);
      WAVEBUOY_FUZZ_REQUIRE(std::isfinite(x.omega) && std::isfinite(x.c1) && std::isfinite(x.c2));
    }
  } catch (const ConfigError& e) {
    fuzz::require(std::string(e.what()).starts_with("fuzz"), "the message names the input");
  }
  return 0;
}
