// The sea kernels (src/model/sea_kernel.hpp, docs/model.md §2.2): their expm1 against the C
// library's, every instruction-set variant this CPU runs bit for bit against the scalar reference
// (kernel by kernel and through whole runs), and the change against the previous algorithm (one
// component at a time, one running sum, std::expm1) bounded.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "sea_kernel.hpp"  // src/model: the kernels themselves
#include "sea_simd.hpp"
#include "wavebuoy/model/hydro.hpp"
#include "wavebuoy/run/simulate.hpp"
#include "wavebuoy/run/summary.hpp"

namespace wavebuoy {
namespace {

using sea_kernel::Isa;

// Distance in units in the last place between two finite doubles of the same sign.
std::int64_t ulps(double a, double b) {
  const auto ia = std::bit_cast<std::int64_t>(a), ib = std::bit_cast<std::int64_t>(b);
  return ia > ib ? ia - ib : ib - ia;
}

TEST(SeaKernel, Expm1WithinTwoUlpsOfTheLibrary) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> wide(-64.0, 64.0), near(-1.0, 1.0);
  std::int64_t worst = 0;
  auto check = [&](double x) {
    if (std::abs(x) < 0.25) return;  // the series branch of psi_chi takes these
    const double got = sea_simd::expm1(x), want = std::expm1(x);
    const std::int64_t d = ulps(got, want);
    worst = std::max(worst, d);
    EXPECT_LE(d, 2) << "x = " << x << ": " << got << " against " << want;
  };
  for (int i = 0; i < 200000; ++i) {
    check(wide(rng));
    check(near(rng));
  }
  for (double x :
       {0.25, -0.25, std::nextafter(0.25, 1.0), std::nextafter(-0.25, -1.0), 0.5 * std::log(2.0),
        -0.5 * std::log(2.0), std::log(2.0), -std::log(2.0), -37.0, -40.0, -63.9, 63.9}) {
    check(x);
  }
  EXPECT_EQ(sea_simd::expm1(-100.0), -1.0);
  EXPECT_EQ(sea_simd::expm1(-1e300), -1.0);
  RecordProperty("worst_ulps", static_cast<int>(worst));
}

// docs/model.md §3: the paper's path (hydro::psi_chi, one component) takes the same expm1 in its
// exact branch, so that the batch kernels, which evaluate it across lanes, and the sea kernels give
// its bits; the series branch below |x| = 1/4 is untouched.
TEST(SeaKernel, PsiChiTakesTheSameExpm1) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> near(-3.0, 3.0);
  for (int i = 0; i < 20000; ++i) {
    const double x = near(rng);
    if (std::abs(x) < 0.25) {
      const hydro::PsiChi a = hydro::psi_chi(x);
      const sea_simd::PsiChi<double> b = sea_simd::psi_chi_series(x);
      ASSERT_EQ(std::bit_cast<std::uint64_t>(a.psi), std::bit_cast<std::uint64_t>(b.psi)) << x;
      ASSERT_EQ(std::bit_cast<std::uint64_t>(a.chi), std::bit_cast<std::uint64_t>(b.chi)) << x;
      continue;
    }
    ASSERT_EQ(std::bit_cast<std::uint64_t>(hydro::expm1_large(x)),
              std::bit_cast<std::uint64_t>(sea_simd::expm1(x)))
        << x;
    const hydro::PsiChi a = hydro::psi_chi(x);
    const sea_simd::PsiChi<double> b = sea_simd::psi_chi_exp(x, 1.0 / x);
    ASSERT_EQ(std::bit_cast<std::uint64_t>(a.psi), std::bit_cast<std::uint64_t>(b.psi)) << x;
    ASSERT_EQ(std::bit_cast<std::uint64_t>(a.chi), std::bit_cast<std::uint64_t>(b.chi)) << x;
  }
}

// The phases' sine and cosine against libm's, over the phases of a 20-minute run and more.
TEST(SeaKernel, SinCosWithinAnUlpOrTwoOfTheLibrary) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> wide(-2e4, 2e4), near(-4.0, 4.0);
  std::int64_t worst = 0;
  double worst_abs = 0.0;
  auto check = [&](double p) {
    const sea_simd::SinCos<double> r = sea_simd::sincos(p);
    for (const auto& [got, want] : {std::pair{r.s, std::sin(p)}, std::pair{r.c, std::cos(p)}}) {
      if (std::abs(want) > 1e-3) {
        const std::int64_t d = ulps(got, want);
        worst = std::max(worst, d);
        EXPECT_LE(d, 2) << "p = " << p << ": " << got << " against " << want;
      } else {  // near a zero: the reduced argument's rounding, absolutely
        worst_abs = std::max(worst_abs, std::abs(got - want));
        EXPECT_LE(std::abs(got - want), 4.4e-19) << "p = " << p;  // 2 ulps of 1e-3
      }
    }
  };
  for (int i = 0; i < 200000; ++i) {
    check(wide(rng));
    check(near(rng));
  }
  for (int k = -2000; k <= 2000; ++k) check(k * 0.5 * std::numbers::pi);  // the quadrants' edges
  RecordProperty("worst_ulps", static_cast<int>(worst));
  char a[32];
  std::snprintf(a, sizeof a, "%.3g", worst_abs);
  RecordProperty("worst_abs_near_zero", a);
}

// psi and chi agree across the |x| = 1/4 switch and with hydro::psi_chi (std::expm1) above it.
TEST(SeaKernel, PsiChiAgreeAtTheSwitchAndWithTheLibraryForm) {
  for (double x : {0.25, -0.25}) {
    const auto a = sea_simd::psi_chi_series(x);
    const auto b = sea_simd::psi_chi_exp(x, 1.0 / x);
    EXPECT_NEAR(a.psi, b.psi, 1e-14 * std::abs(a.psi)) << x;
    EXPECT_NEAR(a.chi, b.chi, 1e-13 * std::abs(a.chi)) << x;
  }
  for (double x = -60.0; x <= -0.25; x += 0.013) {
    const auto a = sea_simd::psi_chi_exp(x, 1.0 / x);
    const hydro::PsiChi b = hydro::psi_chi(x);
    EXPECT_NEAR(a.psi, b.psi, 1e-14 * std::abs(b.psi)) << x;
    EXPECT_NEAR(a.chi, b.chi, 1e-13 * std::abs(b.chi)) << x;
  }
}

// Random rows of n components (padded), as BuoySystem keeps them.
struct Rows {
  std::size_t n, np;
  std::vector<double> amp, omega, phase, k, inv_k, k_min, k_max, rc, rs, s, c, bs, bc, eta_i;
  explicit Rows(std::size_t n_, std::uint64_t seed) : n(n_), np(sea_kernel::padded(n_)) {
    for (auto* v : {&amp, &omega, &phase, &rc, &rs, &s, &c, &bs, &bc, &eta_i}) v->assign(np, 0.0);
    k.assign(np, 1.0);
    inv_k.assign(np, 1.0);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (std::size_t i = 0; i < n; ++i) {
      amp[i] = 0.5 * u(rng);
      omega[i] = 0.3 + 3.0 * u(rng);
      phase[i] = 6.283 * u(rng);
      k[i] = omega[i] * omega[i] / 9.81;
      inv_k[i] = 1.0 / k[i];
      rc[i] = std::cos(0.01 * omega[i]);
      rs[i] = std::sin(0.01 * omega[i]);
      s[i] = std::sin(phase[i]);
      c[i] = std::cos(phase[i]);
      bs[i] = s[i];
      bc[i] = c[i];
      eta_i[i] = amp[i] * std::sin(phase[i] + 1.0);
    }
    // The blocks' k range, as BuoySystem keeps it (the padding has k = 1 here).
    for (std::size_t b = 0; b < np / sea_kernel::lanes; ++b) {
      const auto first = k.begin() + static_cast<std::ptrdiff_t>(b * sea_kernel::lanes);
      k_min.push_back(*std::min_element(first, first + sea_kernel::lanes));
      k_max.push_back(*std::max_element(first, first + sea_kernel::lanes));
    }
  }
};

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

std::vector<Isa> vector_isas() {
  std::vector<Isa> v;
  for (Isa isa : {Isa::baseline, Isa::avx2, Isa::avx512}) {
    if (sea_kernel::supported(isa)) v.push_back(isa);
  }
  return v;
}

TEST(SeaKernel, EveryVariantGivesTheReferenceBits) {
  const sea_kernel::Kernels& ref = sea_kernel::kernels(Isa::scalar);
  EXPECT_FALSE(vector_isas().empty());
  for (Isa isa : vector_isas()) {
    const sea_kernel::Kernels& ker = sea_kernel::kernels(isa);
    SCOPED_TRACE(ker.name);
    for (std::size_t n : {2, 7, 8, 9, 16, 200, 203}) {
      SCOPED_TRACE(n);
      const Rows base(n, 11 + n);
      // Fixed step, three consecutive steps (the rotation continues).
      Rows a = base, b = base;
      std::vector<double> rows_a(3 * a.np), rows_b(3 * b.np);
      const double ramp[3] = {0.3, 0.4, 1.0};
      for (int step = 0; step < 3; ++step) {
        double ea[3], eb[3];
        ref.stage(n, a.amp.data(), a.rc.data(), a.rs.data(), a.s.data(), a.c.data(), ramp,
                  rows_a.data(), a.np, ea);
        ker.stage(n, b.amp.data(), b.rc.data(), b.rs.data(), b.s.data(), b.c.data(), ramp,
                  rows_b.data(), b.np, eb);
        for (int j = 0; j < 3; ++j) EXPECT_TRUE(same_bits(ea[j], eb[j])) << ea[j] << " " << eb[j];
        EXPECT_EQ(std::memcmp(rows_a.data(), rows_b.data(), rows_a.size() * sizeof(double)), 0);
        EXPECT_EQ(std::memcmp(a.s.data(), b.s.data(), a.np * sizeof(double)), 0);
        EXPECT_EQ(std::memcmp(a.c.data(), b.c.data(), a.np * sizeof(double)), 0);
      }
      // The phases at a time of a 20-minute run.
      for (double t : {0.0, 13.37, 1199.98}) {
        std::vector<double> sa(base.np), ca(base.np), sb(base.np), cb(base.np);
        ref.phases(n, base.omega.data(), base.phase.data(), t, sa.data(), ca.data());
        ker.phases(n, base.omega.data(), base.phase.data(), t, sb.data(), cb.data());
        EXPECT_EQ(std::memcmp(sa.data(), sb.data(), sa.size() * sizeof(double)), 0) << t;
        EXPECT_EQ(std::memcmp(ca.data(), cb.data(), ca.size() * sizeof(double)), 0) << t;
      }
      // Adaptive: near the base (rotations), far (sines), a mix, and no base at all.
      for (double since : {0.0, 1e-3, 0.1, 0.3, 2.0, std::numeric_limits<double>::quiet_NaN()}) {
        std::vector<double> ra(base.np), rb(base.np);
        const double t = 17.0 + (std::isnan(since) ? 0.0 : since);
        const double sa = ref.row(n, base.amp.data(), base.omega.data(), base.phase.data(),
                                  base.bs.data(), base.bc.data(), t, since, 0.7, ra.data());
        const double sb = ker.row(n, base.amp.data(), base.omega.data(), base.phase.data(),
                                  base.bs.data(), base.bc.data(), t, since, 0.7, rb.data());
        EXPECT_TRUE(same_bits(sa, sb)) << since;
        EXPECT_EQ(std::memcmp(ra.data(), rb.data(), ra.size() * sizeof(double)), 0) << since;
      }
      // Froude-Krylov: the surface through the sphere (u_t = 0), a submerged top, and radii that
      // put k u on both sides of the series' 1/4.
      for (double R : {0.05, 0.5, 2.0, 8.0}) {
        for (double ut : {0.0, -0.3 * R}) {
          const double ub = -1.6 * R, wb = -R, wt = ut + 0.6 * R;
          const double fa =
              ref.fk_deep(n, base.k.data(), base.inv_k.data(), base.k_min.data(), base.k_max.data(),
                          base.eta_i.data(), -6.3e4, ut, wt, ub, wb);
          const double fb =
              ker.fk_deep(n, base.k.data(), base.inv_k.data(), base.k_min.data(), base.k_max.data(),
                          base.eta_i.data(), -6.3e4, ut, wt, ub, wb);
          EXPECT_TRUE(same_bits(fa, fb)) << R << " " << ut << ": " << fa << " " << fb;
        }
      }
    }
  }
}

Config irregular(const std::string& scheme, double duration, const std::string& extra = {}) {
  ConfigBuilder b;
  for (const std::string& s :
       {std::string("wave.type=jonswap"), std::string("wave.hs=2.0"), std::string("wave.te=7.0"),
        std::string("wave.components=200"), "sim.scheme=" + scheme,
        "sim.duration=" + std::to_string(duration)}) {
    b.apply_override(s);
  }
  if (!extra.empty()) b.apply_override(extra);
  return b.build();
}

std::string fingerprint(const Config& c) {
  return summary_to_json(simulate(c).summary, c).dump();
}

// Restores the default kernels however the test ends.
struct Override {
  explicit Override(const sea_kernel::Kernels* k) { sea_kernel::set_override(k); }
  ~Override() { sea_kernel::set_override(nullptr); }
  Override(const Override&) = delete;
  Override& operator=(const Override&) = delete;
};

TEST(SeaKernel, WholeRunsIdenticalWithEveryVariant) {
  for (const char* scheme : {"rk4", "adaptive"}) {
    for (const std::string& extra : {std::string(), std::string("wave.ramp=20")}) {
      const Config c = irregular(scheme, 60.0, extra);
      std::string want;
      {
        const Override o(&sea_kernel::kernels(Isa::scalar));
        want = fingerprint(c);
      }
      for (Isa isa : vector_isas()) {
        const Override o(&sea_kernel::kernels(isa));
        EXPECT_EQ(fingerprint(c), want)
            << scheme << " " << extra << " " << sea_kernel::kernels(isa).name;
      }
      EXPECT_EQ(fingerprint(c), want) << "the default kernels";
    }
  }
}

// The previous algorithm, as it was in BuoySystem before the kernels: one component at a time into
// one running sum, hydro::psi_chi with std::expm1.
namespace legacy {
void stage(std::size_t n, const double* amp, const double* rc, const double* rs, double* s,
           double* c, const double (&ramp)[3], double* rows, std::size_t stride, double (&eta)[3]) {
  double e0 = 0.0, e1 = 0.0, e2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double s0 = s[i], c0 = c[i];
    const double s1 = s0 * rc[i] + c0 * rs[i];
    const double c1 = c0 * rc[i] - s0 * rs[i];
    const double s2 = s1 * rc[i] + c1 * rs[i];
    s[i] = s2;
    c[i] = c1 * rc[i] - s1 * rs[i];
    const double a0 = ramp[0] * amp[i] * s0, a1 = ramp[1] * amp[i] * s1, a2 = ramp[2] * amp[i] * s2;
    rows[i] = a0;
    rows[stride + i] = a1;
    rows[2 * stride + i] = a2;
    e0 += a0;
    e1 += a1;
    e2 += a2;
  }
  eta[0] = e0;
  eta[1] = e1;
  eta[2] = e2;
}
double row(std::size_t n, const double* amp, const double* omega, const double* phase,
           const double* bs, const double* bc, double t, double since_base, double ramp,
           double* out) {
  double eta = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = omega[i] * since_base;
    double s;
    if (std::abs(d) <= 0.5) {
      const detail::SinCos r = detail::small_angle_sincos(d);
      s = bs[i] * r.c + bc[i] * r.s;
    } else {
      s = std::sin(omega[i] * t + phase[i]);
    }
    out[i] = ramp * amp[i] * s;
    eta += out[i];
  }
  return eta;
}
double g(double k, double u, double w) {
  if (u == 0.0) return 0.0;
  const double x = k * u;
  const hydro::PsiChi pc = hydro::psi_chi(x);
  return x * u * (w * pc.psi - u * pc.chi);
}
double fk_deep(std::size_t n, const double* k, const double*, const double*, const double*,
               const double* eta_i, double scale, double u_t, double w_t, double u_b, double w_b) {
  double f = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    f += scale * eta_i[i] * (g(k[i], u_t, w_t) - g(k[i], u_b, w_b));
  }
  return f;
}
void phases(std::size_t n, const double* omega, const double* phase, double t, double* s,
            double* c) {
  for (std::size_t i = 0; i < n; ++i) {
    s[i] = std::sin(omega[i] * t + phase[i]);
    c[i] = std::cos(omega[i] * t + phase[i]);
  }
}
const sea_kernel::Kernels kernels{phases, stage, row, fk_deep, "legacy"};
}  // namespace legacy

// docs/model.md §2.2: the force of one stage differs from the previous algorithm's by rounding
// only (relative to the sum of the terms' magnitudes).
TEST(SeaKernel, ForceWithinRoundingOfThePreviousAlgorithm) {
  const Rows r(200, 5);
  std::vector<double> abs_eta(r.np);
  for (std::size_t i = 0; i < r.np; ++i) abs_eta[i] = std::abs(r.eta_i[i]);
  for (double R : {0.05, 0.5, 2.0, 8.0}) {
    for (double ut : {0.0, -0.3 * R}) {
      const double ub = -1.6 * R, wb = -R, wt = ut + 0.6 * R;
      const double now =
          sea_kernel::active().fk_deep(r.n, r.k.data(), r.inv_k.data(), r.k_min.data(),
                                       r.k_max.data(), r.eta_i.data(), -6.3e4, ut, wt, ub, wb);
      const double before = legacy::fk_deep(r.n, r.k.data(), nullptr, nullptr, nullptr,
                                            r.eta_i.data(), -6.3e4, ut, wt, ub, wb);
      // The magnitudes' sum: |eta_i| |G_t - G_b| (every term positive).
      double scale_sum = 0.0;
      for (std::size_t i = 0; i < r.n; ++i) {
        scale_sum +=
            6.3e4 * abs_eta[i] * std::abs(legacy::g(r.k[i], ut, wt) - legacy::g(r.k[i], ub, wb));
      }
      EXPECT_LE(std::abs(now - before), 1e-14 * scale_sum) << R << " " << ut;
    }
  }
}

// A 20-minute 200-component sea: the mean power within 1e-9 relative of the previous algorithm's
// (the runs differ by rounding from the first stage on).
TEST(SeaKernel, MeanPowerWithinOnePartInABillionOfThePreviousAlgorithm) {
  for (const char* scheme : {"rk4", "adaptive"}) {
    const Config c = irregular(scheme, 1200.0);
    const double now = simulate(c).summary.mean_electrical_power_w;
    double before = 0.0;
    {
      const Override o(&legacy::kernels);
      before = simulate(c).summary.mean_electrical_power_w;
    }
    EXPECT_GT(now, 0.0);
    EXPECT_NEAR(now, before, 1e-9 * before) << scheme;
    char change[32];
    std::snprintf(change, sizeof change, "%.3g", std::abs(now - before) / before);
    RecordProperty(std::string(scheme) + "_relative_change", change);
  }
}

}  // namespace
}  // namespace wavebuoy
