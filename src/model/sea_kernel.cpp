// docs/model.md §2.2, §3: the scalar reference of the sea kernels (sea_kernel.hpp), one component
// at a time in the order that defines the results (component i into partial sum i mod 8, the
// fixed reduction, sea_simd's functions), and the choice of the vector kernels at run time.
#include "sea_kernel.hpp"

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <string>
#include <utility>

#include "sea_simd.hpp"
#include "wavebuoy/errors.hpp"
#include "wavebuoy/model/simd.hpp"

namespace wavebuoy::sea_kernel {

extern const Kernels baseline_kernels;
extern const Kernels avx2_kernels;
extern const Kernels avx512_kernels;

namespace {

void phases(std::size_t n, const double* omega, const double* phase, double t, double* s,
            double* c) {
  for (std::size_t i = 0; i < padded(n); ++i) {
    const sea_simd::SinCos<double> r = sea_simd::sincos(omega[i] * t + phase[i]);
    s[i] = r.s;
    c[i] = r.c;
  }
}

void stage(std::size_t n, const double* amp, const double* rc, const double* rs, double* s,
           double* c, const double (&ramp)[3], double* rows, std::size_t stride, double (&eta)[3]) {
  double e0[lanes] = {}, e1[lanes] = {}, e2[lanes] = {};
  for (std::size_t i = 0; i < padded(n); ++i) {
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
    e0[i % lanes] += a0;
    e1[i % lanes] += a1;
    e2[i % lanes] += a2;
  }
  eta[0] = sea_simd::reduce8(e0);
  eta[1] = sea_simd::reduce8(e1);
  eta[2] = sea_simd::reduce8(e2);
}

double row(std::size_t n, const double* amp, const double* omega, const double* phase,
           const double* bs, const double* bc, double t, double since_base, double ramp,
           double* out) {
  double acc[lanes] = {};
  for (std::size_t i = 0; i < padded(n); ++i) {
    const double d = omega[i] * since_base;
    double s;
    if (std::abs(d) <= 0.5) {
      const sea_simd::SinCos<double> r = sea_simd::small_angle_sincos(d);
      s = bs[i] * r.c + bc[i] * r.s;
    } else {
      s = std::sin(omega[i] * t + phase[i]);
    }
    const double e = ramp * amp[i] * s;
    out[i] = e;
    acc[i % lanes] += e;
  }
  return sea_simd::reduce8(acc);
}

double antiderivative(double k, double inv_k, double u, double w, double inv_u) {
  const double x = k * u;
  const sea_simd::PsiChi<double> pc =
      std::abs(x) < 0.25 ? sea_simd::psi_chi_series(x) : sea_simd::psi_chi_exp(x, inv_k * inv_u);
  return x * u * (w * pc.psi - u * pc.chi);
}

double fk_deep(std::size_t n, const double* k, const double* inv_k, const double* /*k_min*/,
               const double* /*k_max*/, const double* eta_i, double scale, double u_t, double w_t,
               double u_b, double w_b) {
  double acc[lanes] = {};
  const double inv_ub = 1.0 / u_b;
  const double inv_ut = 1.0 / u_t;  // unused (infinite) when u_t = 0
  for (std::size_t i = 0; i < padded(n); ++i) {
    const double gb = antiderivative(k[i], inv_k[i], u_b, w_b, inv_ub);
    const double gt = u_t == 0.0 ? 0.0 : antiderivative(k[i], inv_k[i], u_t, w_t, inv_ut);
    acc[i % lanes] += eta_i[i] * (gt - gb);
  }
  return scale * sea_simd::reduce8(acc);
}

const Kernels scalar_kernels{phases, stage, row, fk_deep, "scalar"};

std::atomic<const Kernels*> override_kernels{nullptr};

}  // namespace

const Kernels& kernels(Isa isa) {
  switch (isa) {
    case Isa::scalar:
      return scalar_kernels;
    case Isa::baseline:
      return baseline_kernels;
    case Isa::avx2:
      return avx2_kernels;
    case Isa::avx512:
      return avx512_kernels;
  }
  return scalar_kernels;
}

bool supported(Isa isa) {
  switch (isa) {
    case Isa::scalar:
    case Isa::baseline:
      return true;
#if defined(__x86_64__) || defined(__i386__)
    case Isa::avx2:
      return __builtin_cpu_supports("avx2");
    case Isa::avx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
#else
    default:
      return false;
#endif
  }
  return false;
}

const Kernels& active() {
  if (const Kernels* k = override_kernels.load(std::memory_order_acquire)) return *k;
  // WAVEBUOY_SIMD (simd.hpp) chooses for these kernels too; unset, the fastest this CPU runs.
  static const Kernels& chosen =
      [] {
        const std::string env = simd_from_environment();
        if (env == "baseline") return std::cref(baseline_kernels);
        if (env == "avx2") return std::cref(avx2_kernels);
        if (env == "avx512") return std::cref(avx512_kernels);
        return std::cref(supported(Isa::avx512) ? avx512_kernels
                         : supported(Isa::avx2) ? avx2_kernels
                                                : baseline_kernels);
      }()
          .get();
  return chosen;
}

void set_override(const Kernels* k) {
  override_kernels.store(k, std::memory_order_release);
}

}  // namespace wavebuoy::sea_kernel

namespace wavebuoy {

std::string simd_from_environment() {
  const char* e = std::getenv("WAVEBUOY_SIMD");
  if (e == nullptr || *e == '\0') return "";
  const std::string s(e);
  using sea_kernel::Isa;
  for (const auto& [name, isa] :
       {std::pair{"baseline", Isa::baseline}, {"avx2", Isa::avx2}, {"avx512", Isa::avx512}}) {
    if (s != name) continue;
    if (!sea_kernel::supported(isa)) {
      throw ConfigError(SourceLocation{"WAVEBUOY_SIMD=" + s}, "",
                        "this CPU does not run that variant");
    }
    return s;
  }
  throw ConfigError(SourceLocation{"WAVEBUOY_SIMD=" + s}, "",
                    "unknown variant (expected baseline, avx2 or avx512, or unset)");
}

}  // namespace wavebuoy
