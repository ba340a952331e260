// The SIMD batch's tests (test_batch.cpp, test_batch_cummins.cpp): a configuration from overrides,
// a summary's fingerprint, the kernel variants this CPU runs, and the check of simulate_summaries()
// against simulate() with each of them.
#pragma once

#include <gtest/gtest.h>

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
