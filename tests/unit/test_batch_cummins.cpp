// The SIMD batch of fixed-step Cummins runs (docs/model.md §14.7; batch_cummins.cpp) gives bit for
// bit the summaries of simulate(): Hulme's and a BEM file's radiation, random designs, waves and
// windows, every group size, mixed with the paper's runs and the Cummins runs it leaves scalar, on
// every kernel variant this CPU runs; and the kernel's compilations agree bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "batch_cummins_kernel.hpp"  // src/run: the kernel itself
#include "batch_kernel.hpp"
#include "common/batch_testing.hpp"
#include "wavebuoy/run/batch.hpp"

namespace wavebuoy {
namespace {

using namespace batch_testing;  // NOLINT(google-build-using-namespace): a test file

const std::string sphere_h5 =
    "hydro.bem_file=\"" + std::string(WAVEBUOY_TEST_DATA_DIR) + "/bem/sphere.h5\"";

// The OES sphere (R = 5 m) on the paper's chain in a regular wave, its radiation from sphere.h5.
std::vector<std::string> bem_sphere(std::vector<std::string> o) {
  for (const std::string& s :
       {std::string("buoy.radius=5"), std::string("buoy.mass=261800"),
        std::string("water.density=1000"), std::string("hydro.radiation=bem"), sphere_h5,
        std::string("wave.amplitude=1"), std::string("wave.frequency=0.125"),
        std::string("pto.gear_ratio=20"), std::string("pto.inertia=20"),
        std::string("control.threshold_rpm=100")}) {
    o.insert(o.begin(), s);
  }
  return o;
}

TEST(BatchCummins, TheFastCasesAreBatchedTheOthersNot) {
  EXPECT_TRUE(batchable(make({"hydro.radiation=hulme"})));
  EXPECT_TRUE(batchable(make({"hydro.radiation=hulme", "sim.initial_z=-0.1"})));
  EXPECT_TRUE(batchable(make({"sim.initial_zdot=0.2"})));  // Cummins, no radiation
  EXPECT_TRUE(batchable(make(bem_sphere({}))));
  EXPECT_FALSE(batchable(make({"hydro.radiation=hulme", "pto.type=linear"})));
  EXPECT_FALSE(batchable(make({"hydro.radiation=hulme", "pto.type=none"})));
  EXPECT_FALSE(batchable(make({"hydro.radiation=hulme", "hydro.hydrostatics=linear"})));
  EXPECT_FALSE(batchable(make({"hydro.radiation=hulme", "sim.scheme=adaptive"})));
  EXPECT_FALSE(batchable(make({"hydro.radiation=hulme", "wave.depth=5"})));
}

TEST(BatchCummins, Table1WithHulmeAndTheGridCornersMatchSimulate) {
  std::vector<Config> cs;
  for (double inertia : {0.05, 0.5}) {
    for (double gr : {0.5, 2.2, 5.0}) {
      for (double l : {0.0, 190.0}) {
        cs.push_back(
            make({"hydro.radiation=hulme", "sim.duration=20",
                  "pto.inertia=" + std::to_string(inertia), "pto.gear_ratio=" + std::to_string(gr),
                  "control.threshold_rpm=" + std::to_string(l)}));
      }
    }
  }
  expect_same(cs);  // 12 cases: three groups of four, one and a half of eight
}

TEST(BatchCummins, ABemFileLaneMatchesSimulate) {
  std::vector<Config> cs;
  for (double gr : {10.0, 20.0, 40.0}) {
    cs.push_back(make(bem_sphere({"sim.duration=40", "pto.gear_ratio=" + std::to_string(gr)})));
  }
  cs.push_back(make(bem_sphere({"sim.duration=40", "sim.initial_z=-0.5"})));
  expect_same(cs);
}

// Every group size from 1 to 8, of mixed designs.
TEST(BatchCummins, EveryGroupSizeMatchesSimulate) {
  for (std::size_t n = 1; n <= 8; ++n) {
    std::vector<Config> cs;
    for (std::size_t i = 0; i < n; ++i) {
      const double d = static_cast<double>(i);
      cs.push_back(make({"hydro.radiation=hulme", "pto.inertia=" + std::to_string(0.05 + 0.05 * d),
                         "pto.gear_ratio=" + std::to_string(1.0 + 0.4 * d),
                         "control.threshold_rpm=" + std::to_string(i % 3 == 0 ? 0.0 : 150.0),
                         "hydro.froude_krylov=" + std::string(i % 4 == 3 ? "false" : "true"),
                         "wave.amplitude=" + std::to_string(0.3 + 0.1 * d), "sim.duration=6"}));
    }
    SCOPED_TRACE(n);
    expect_same(cs);
  }
}

// Random designs, waves, windows, ramps and initial states, with the paper's runs, the Cummins
// runs the batch leaves scalar and other shapes (no radiation, a BEM file) in the same call.
TEST(BatchCummins, RandomDesignsMixedWithOtherRunsMatchSimulate) {
  std::mt19937_64 rng(20261217);
  auto u = [&](double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
  };
  std::vector<Config> cs;
  for (int i = 0; i < 19; ++i) {
    std::vector<std::string> o = {
        "pto.inertia=" + std::to_string(u(0.05, 0.5)),
        "pto.gear_ratio=" + std::to_string(u(0.5, 5.0)),
        "control.threshold_rpm=" + std::to_string(i % 3 == 0 ? 0.0 : u(40.0, 200.0)),
        "control.hysteresis_rpm=" + std::to_string(i % 4 == 1 && i % 3 != 0 ? u(0.0, 30.0) : 0.0),
        "generator.start_torque=" + std::to_string(u(0.0, 40.0)),
        "wave.amplitude=" + std::to_string(u(0.05, 1.2)),
        "wave.frequency=" + std::to_string(u(0.1, 0.9)),
        "wave.phase=" + std::to_string(u(0.0, 6.28)),
        "hydro.froude_krylov=" + std::string(i % 5 == 2 ? "false" : "true"),
        "sim.duration=" + std::string(i % 2 ? "12" : "16"),
        "sim.average_start=" + std::string(i % 3 == 1 ? "4" : "0"),
    };
    if (i % 7 != 6) o.push_back("hydro.radiation=hulme");  // else: Cummins without radiation
    if (i % 7 == 3) o.push_back("wave.ramp=4");
    if (i % 6 == 4) o.push_back("sim.initial_z=" + std::to_string(u(-0.3, 0.3)));
    if (i % 6 == 5) o.push_back("sim.initial_zdot=" + std::to_string(u(-0.5, 0.5)));
    if (i % 8 == 7) o.push_back("sim.dt=0.005");
    cs.push_back(make(o));
    if (i % 4 == 0) {  // the paper's run of the same design, in the paper's batch
      std::vector<std::string> p;
      for (const auto& s : o) {
        if (s.rfind("hydro.radiation", 0) != 0 && s.rfind("sim.initial", 0) != 0) p.push_back(s);
      }
      cs.push_back(make(p));
    }
  }
  cs.push_back(make(bem_sphere({"sim.duration=24"})));
  cs.push_back(
      make({"hydro.radiation=hulme", "pto.type=linear", "pto.damping=500", "sim.duration=10"}));
  cs.push_back(make({"hydro.radiation=hulme", "sim.scheme=adaptive", "sim.duration=10"}));
  cs.push_back(make({"hydro.radiation=hulme", "wave.depth=4", "sim.duration=10"}));
  expect_same(cs);
}

// Random lanes in every mode of the fixed-step scheme, with a radiation realisation of
// n_osc oscillating and n_real real modes.
template <std::size_t lanes>
struct KernelCase {
  batch_cummins_kernel::ConstantsT<lanes> k{};
  batch_cummins_kernel::StepStateT<lanes> s{};
  double x[batch_cummins_kernel::max_state][lanes];
};

template <std::size_t lanes>
KernelCase<lanes> random_kernel_case(std::mt19937_64& rng, std::size_t n_osc, std::size_t n_real,
                                     std::size_t nr) {
  namespace ck = batch_cummins_kernel;
  auto u = [&](double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
  };
  KernelCase<lanes> c;
  auto& k = c.k;
  auto& s = c.s;
  k.n_osc = n_osc;
  k.n_real = n_real;
  k.n_state = 12 + nr;
  for (std::size_t l = 0; l < lanes; ++l) {
    random_buoy_constants(k, l, u, rng);
    for (std::size_t i = 0; i < n_osc; ++i) {
      k.osc_sigma[i][l] = -u(0.1, 5);
      k.osc_omega[i][l] = u(0.1, 5);
      k.osc_c1[i][l] = u(-1e3, 1e3);
      k.osc_c2[i][l] = u(-1e3, 1e3);
    }
    for (std::size_t i = 0; i < n_real; ++i) {
      k.real_sigma[i][l] = -u(0.1, 5);
      k.real_c1[i][l] = u(-1e3, 1e3);
    }
    const int mode = static_cast<int>(rng() % 3);
    s.stuck[l] = mode == 0 ? -1 : 0;
    s.free[l] = mode == 1 ? -1 : 0;
    s.coupled[l] = mode == 2 ? -1 : 0;
    s.spinning[l] = mode == 1 && rng() % 2 ? -1 : 0;
    s.c[l] = rng() % 2 ? 1.0 : 0.0;
    s.cached[l] = rng() % 2 ? -1 : 0;
    s.f0[l] = u(-3000, 3000);
    s.eta0[l] = u(-1.2, 1.2);
    s.eta_mid[l] = u(-1.2, 1.2);
    s.eta_end[l] = u(-1.2, 1.2);
    for (std::size_t j = 0; j < ck::max_state; ++j) c.x[j][l] = u(-1.0, 1.0);
  }
  return c;
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// The compilations agree bit for bit: the four-lane ones lane for lane, the eight-lane one against
// two four-lane calls, for realisations of every room (0, 4, 8, 16 states).
TEST(BatchCumminsKernel, AllCompilationsAgreeBitForBit) {
  namespace bk = batch_kernel;
  namespace ck = batch_cummins_kernel;
  const bool avx2 = bk::supported(bk::Variant::avx2), avx512 = bk::supported(bk::Variant::avx512);
  if (!avx2 && !avx512) GTEST_SKIP() << "neither AVX2 nor AVX-512 on this CPU";
  std::mt19937_64 rng(11);
  const std::size_t shapes[][3] = {{0, 0, 0}, {2, 0, 4},  {1, 2, 4},
                                   {3, 1, 8}, {6, 2, 16}, {2, 3, 16}};
  for (const auto& sh : shapes) {
    for (int trial = 0; trial < 100; ++trial) {
      KernelCase<8> c = random_kernel_case<8>(rng, sh[0], sh[1], sh[2]);
      double ref[ck::max_state][8];
      ck::StepOutT<8> ref_out{};
      for (std::size_t half = 0; half < 2; ++half) {
        KernelCase<4> q;
        q.k.n_osc = c.k.n_osc;
        q.k.n_real = c.k.n_real;
        q.k.n_state = c.k.n_state;
        auto split = [&](auto& dst, const auto& src) {
          for (std::size_t l = 0; l < 4; ++l) dst[l] = src[4 * half + l];
        };
        split(q.k.R, c.k.R), split(q.k.sphere, c.k.sphere), split(q.k.pi_rr, c.k.pi_rr);
        split(q.k.rho_g, c.k.rho_g), split(q.k.weight, c.k.weight);
        split(q.k.fk_scale, c.k.fk_scale), split(q.k.drag_scale, c.k.drag_scale);
        split(q.k.inv_m, c.k.inv_m), split(q.k.inv_inertia, c.k.inv_inertia);
        split(q.k.inv_coupled_mass, c.k.inv_coupled_mass), split(q.k.k, c.k.k);
        split(q.k.T0, c.k.T0), split(q.k.G, c.k.G), split(q.k.inertia, c.k.inertia);
        split(q.k.friction, c.k.friction), split(q.k.back, c.k.back);
        split(q.k.start, c.k.start), split(q.k.fk_on, c.k.fk_on);
        for (std::size_t i = 0; i < ck::max_order; ++i) {
          split(q.k.osc_sigma[i], c.k.osc_sigma[i]), split(q.k.osc_omega[i], c.k.osc_omega[i]);
          split(q.k.osc_c1[i], c.k.osc_c1[i]), split(q.k.osc_c2[i], c.k.osc_c2[i]);
          split(q.k.real_sigma[i], c.k.real_sigma[i]), split(q.k.real_c1[i], c.k.real_c1[i]);
        }
        split(q.s.stuck, c.s.stuck), split(q.s.free, c.s.free), split(q.s.coupled, c.s.coupled);
        split(q.s.spinning, c.s.spinning), split(q.s.c, c.s.c), split(q.s.f0, c.s.f0);
        split(q.s.cached, c.s.cached), split(q.s.eta0, c.s.eta0);
        split(q.s.eta_mid, c.s.eta_mid), split(q.s.eta_end, c.s.eta_end);
        for (std::size_t j = 0; j < ck::max_state; ++j) split(q.x[j], c.x[j]);
        double a[ck::max_state][4], b[ck::max_state][4];
        std::memcpy(a, q.x, sizeof a);
        std::memcpy(b, q.x, sizeof b);
        ck::StepOutT<4> ao{}, bo{};
        ck::rk4_step_baseline(q.k, q.s, a, 0.02, ao);
        if (avx2) {
          ck::rk4_step_avx2(q.k, q.s, b, 0.02, bo);
          for (std::size_t l = 0; l < 4; ++l) {
            for (std::size_t j = 0; j < c.k.n_state; ++j) {
              EXPECT_TRUE(same_bits(a[j][l], b[j][l])) << "avx2, component " << j;
            }
            EXPECT_TRUE(same_bits(ao.f4[l], bo.f4[l]) && same_bits(ao.z4[l], bo.z4[l]) &&
                        same_bits(ao.v4[l], bo.v4[l]) && same_bits(ao.f_end[l], bo.f_end[l]) &&
                        ao.asks[l] == bo.asks[l]);
          }
        }
        for (std::size_t l = 0; l < 4; ++l) {
          for (std::size_t j = 0; j < ck::max_state; ++j) ref[j][4 * half + l] = a[j][l];
          ref_out.f4[4 * half + l] = ao.f4[l];
          ref_out.z4[4 * half + l] = ao.z4[l];
          ref_out.v4[4 * half + l] = ao.v4[l];
          ref_out.f_end[4 * half + l] = ao.f_end[l];
          ref_out.asks[4 * half + l] = ao.asks[l];
        }
      }
      if (avx512) {
        double b[ck::max_state][8];
        std::memcpy(b, c.x, sizeof b);
        ck::StepOutT<8> bo{};
        ck::rk4_step_avx512(c.k, c.s, b, 0.02, bo);
        for (std::size_t l = 0; l < 8; ++l) {
          for (std::size_t j = 0; j < c.k.n_state; ++j) {
            EXPECT_TRUE(same_bits(ref[j][l], b[j][l])) << "avx512, component " << j;
          }
          EXPECT_TRUE(same_bits(ref_out.f4[l], bo.f4[l]) && same_bits(ref_out.z4[l], bo.z4[l]) &&
                      same_bits(ref_out.v4[l], bo.v4[l]) &&
                      same_bits(ref_out.f_end[l], bo.f_end[l]) && ref_out.asks[l] == bo.asks[l]);
        }
      }
    }
  }
}

}  // namespace
}  // namespace wavebuoy
