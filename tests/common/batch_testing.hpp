// The SIMD batch's tests (test_batch.cpp, test_batch_cummins.cpp): a configuration from overrides,
// a summary's fingerprint, the kernel variants this CPU runs, and the check of simulate_summaries()
// against simulate() with each of them.
#pragma once

#include <gtest/gtest.h>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "batch_kernel.hpp"  // src/run
#include "wavebuoy/run/batch.hpp"
#include "wavebuoy/wavebuoy.hpp"

namespace wavebuoy::batch_testing {

inline Config make(const std::vector<std::string>& overrides) {
  ConfigBuilder b;
  b.apply_override("sim.scheme=rk4");
  for (const auto& o : overrides) b.apply_override(o);
  return b.build();
}

// Every output, compared as text with all digits (and the event counts).
inline std::string fingerprint(const Summary& s, const Config& c) {
  return summary_to_json(s, c).dump();
}

// The kernel variants this CPU runs (batch_kernel.hpp).
inline std::vector<batch_kernel::Variant> variants() {
  std::vector<batch_kernel::Variant> out;
  for (auto v : {batch_kernel::Variant::baseline, batch_kernel::Variant::avx2,
                 batch_kernel::Variant::avx512}) {
    if (batch_kernel::supported(v)) out.push_back(v);
  }
  return out;
}

// Forces a kernel variant for the scope.
struct ForceVariant {
  explicit ForceVariant(batch_kernel::Variant v) { batch_kernel::force_variant(v); }
  ~ForceVariant() { batch_kernel::force_variant(std::nullopt); }
  ForceVariant(const ForceVariant&) = delete;
  ForceVariant& operator=(const ForceVariant&) = delete;
};

// Lane l of either kernel's constants K (BuoyLanes::set_buoy_constants's: the forces and the
// drivetrain) at random, with u(lo, hi) a uniform draw from rng; k up to 1.5 m^-1 reaches
// |k u| >= 1/4, the Froude-Krylov exact branch.
template <class K, class U, class Rng>
void random_buoy_constants(K& k, std::size_t l, U& u, Rng& rng) {
  constexpr double pi = 3.141592653589793;
  const double R = u(0.2, 1.0);
  k.R[l] = R;
  k.sphere[l] = 4.0 / 3.0 * pi * R * R * R;
  k.pi_rr[l] = pi * R * R;
  k.rho_g[l] = u(9000, 10100);
  k.weight[l] = u(500, 3000);
  k.fk_scale[l] = -u(5e4, 7e4);
  k.drag_scale[l] = u(0, 500);
  k.inv_m[l] = 1.0 / u(50, 400);
  k.inv_inertia[l] = 1.0 / u(0.05, 0.5);
  k.k[l] = u(0.01, 1.5);
  k.T0[l] = u(0, 200);
  k.inv_coupled_mass[l] = 1.0 / u(50, 4000);
  k.G[l] = u(5, 100);
  k.inertia[l] = u(0.05, 0.5);
  k.friction[l] = u(0, 1);
  k.back[l] = u(1, 10);
  k.start[l] = u(0, 10);
  k.fk_on[l] = rng() % 4 ? -1 : 0;
}

// The batch with every kernel variant this CPU runs against simulate().
inline void expect_same(const std::vector<Config>& cs) {
  std::vector<std::string> one;
  for (const Config& c : cs) one.push_back(fingerprint(simulate(c).summary, c));
  for (batch_kernel::Variant v : variants()) {
    const ForceVariant force(v);
    const std::vector<Summary> batch = simulate_summaries(cs);
    ASSERT_EQ(batch.size(), cs.size());
    for (std::size_t i = 0; i < cs.size(); ++i) {
      EXPECT_EQ(fingerprint(batch[i], cs[i]), one[i])
          << "case " << i << ", kernel " << batch_kernel::name(v);
    }
  }
}

}  // namespace wavebuoy::batch_testing
