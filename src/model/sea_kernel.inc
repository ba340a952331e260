// The body of the sea kernels (sea_kernel.hpp), included by sea_kernel_baseline.cpp, _avx2.cpp and
// _avx512.cpp with WAVEBUOY_SEA_KERNELS set to the name of the Kernels object. Eight components per
// vector (one partial sum per lane: component i in lane i mod 8); the instruction set only decides
// how the compiler splits the vector (4 x SSE2, 2 x AVX2, 1 x AVX-512). Everything here has
// internal linkage, so the compilations never mix.
#pragma GCC diagnostic ignored "-Wpsabi"  // vector arguments of internal functions only

#include <cmath>
#include <cstdint>
#include <cstring>

#include "sea_kernel.hpp"
#include "sea_simd.hpp"

namespace wavebuoy::sea_kernel {

namespace {

using V = double __attribute__((vector_size(lanes * sizeof(double))));
using M = std::int64_t __attribute__((vector_size(lanes * sizeof(double))));

inline V load(const double* p) {
  V v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void store(double* p, const V& v) {
  std::memcpy(p, &v, sizeof v);
}
inline double reduce(const V& v) {
  double a[lanes];
  std::memcpy(a, &v, sizeof a);
  return sea_simd::reduce8(a);
}
inline bool all(const M& m) {
  bool r = true;
  for (std::size_t l = 0; l < lanes; ++l) r &= m[l] != 0;
  return r;
}

void phases(std::size_t n, const double* omega, const double* phase, double t, double* s,
            double* c) {
  for (std::size_t i = 0; i < n; i += lanes) {
    const sea_simd::SinCos<V> r = sea_simd::sincos(load(omega + i) * t + load(phase + i));
    store(s + i, r.s);
    store(c + i, r.c);
  }
}

void stage(std::size_t n, const double* amp, const double* rc_row, const double* rs_row, double* s,
           double* c, const double (&ramp)[3], double* rows, std::size_t stride, double (&eta)[3]) {
  V e0{}, e1{}, e2{};
  const double r0 = ramp[0], r1 = ramp[1], r2 = ramp[2];
  for (std::size_t i = 0; i < n; i += lanes) {
    const V s0 = load(s + i), c0 = load(c + i), rc = load(rc_row + i), rs = load(rs_row + i),
            a = load(amp + i);
    const V s1 = s0 * rc + c0 * rs;
    const V c1 = c0 * rc - s0 * rs;
    const V s2 = s1 * rc + c1 * rs;
    store(s + i, s2);
    store(c + i, c1 * rc - s1 * rs);
    const V a0 = r0 * a * s0, a1 = r1 * a * s1, a2 = r2 * a * s2;
    store(rows + i, a0);
    store(rows + stride + i, a1);
    store(rows + 2 * stride + i, a2);
    e0 += a0;
    e1 += a1;
    e2 += a2;
  }
  eta[0] = reduce(e0);
  eta[1] = reduce(e1);
  eta[2] = reduce(e2);
}

double row(std::size_t n, const double* amp, const double* omega, const double* phase,
           const double* bs, const double* bc, double t, double since_base, double ramp,
           double* out) {
  V acc{};
  for (std::size_t i = 0; i < n; i += lanes) {
    const V om = load(omega + i);
    const V d = om * since_base;
    const sea_simd::SinCos<V> r = sea_simd::small_angle_sincos(d);
    V s = load(bs + i) * r.c + load(bc + i) * r.s;
    const M near = (d <= 0.5) & (d >= -0.5);
    if (!all(near)) {
      for (std::size_t l = 0; l < lanes; ++l) {
        if (near[l] == 0) s[l] = std::sin(omega[i + l] * t + phase[i + l]);
      }
    }
    const V e = ramp * load(amp + i) * s;
    store(out + i, e);
    acc += e;
  }
  return reduce(acc);
}

// G_k(u, w) of sea_kernel.hpp for one limit of one block; inv_u = 1 / u (u < 0). The block's
// k_min u and k_max u are its extreme x (rounding is monotonic): they choose the branch.
[[gnu::always_inline]] inline V antiderivative(const V& k, const V& inv_k, double k_min,
                                               double k_max, double u, double w, double inv_u) {
  const V x = k * u;
  sea_simd::PsiChi<V> pc;
  if (k_max * u > -0.25) {  // every |x| < 1/4
    pc = sea_simd::psi_chi_series(x);
  } else if (k_min * u <= -0.25) {  // none
    pc = sea_simd::psi_chi_exp(x, inv_k * inv_u);
  } else {
    const M series = (x < 0.25) & (x > -0.25);
    const sea_simd::PsiChi<V> a = sea_simd::psi_chi_series(x);
    const sea_simd::PsiChi<V> b = sea_simd::psi_chi_exp(x, inv_k * inv_u);
    pc = {sea_simd::select(series, a.psi, b.psi), sea_simd::select(series, a.chi, b.chi)};
  }
  return x * u * (w * pc.psi - u * pc.chi);
}

double fk_deep(std::size_t n, const double* k_row, const double* inv_k_row, const double* k_min,
               const double* k_max, const double* eta_i, double scale, double u_t, double w_t,
               double u_b, double w_b) {
  V acc{};
  const double inv_ub = 1.0 / u_b;
  if (u_t == 0.0) {  // the surface cuts the sphere: G vanishes at the top limit
    for (std::size_t i = 0, b = 0; i < n; i += lanes, ++b) {
      const V gb = antiderivative(load(k_row + i), load(inv_k_row + i), k_min[b], k_max[b], u_b,
                                  w_b, inv_ub);
      acc += load(eta_i + i) * (0.0 - gb);
    }
  } else {
    const double inv_ut = 1.0 / u_t;
    for (std::size_t i = 0, b = 0; i < n; i += lanes, ++b) {
      const V k = load(k_row + i), inv_k = load(inv_k_row + i);
      const V gt = antiderivative(k, inv_k, k_min[b], k_max[b], u_t, w_t, inv_ut);
      const V gb = antiderivative(k, inv_k, k_min[b], k_max[b], u_b, w_b, inv_ub);
      acc += load(eta_i + i) * (gt - gb);
    }
  }
  return scale * reduce(acc);
}

}  // namespace

extern const Kernels WAVEBUOY_SEA_KERNELS;
const Kernels WAVEBUOY_SEA_KERNELS{phases, stage, row, fk_deep, WAVEBUOY_SEA_KERNEL_LABEL};

}  // namespace wavebuoy::sea_kernel
