// The lane helpers and the forces of BasicBuoySystem's fast path (buoy_system.hpp: net_force with
// hydro::submerged_volume, fk_antiderivative, psi_chi, projected_area; docs/model.md §3) shared by
// the batch kernels (batch_kernel.inc, batch_cummins_kernel.inc). Included inside their anonymous
// namespace after `lanes`, V (the lanes' double vector), M (its mask vector) and `pi`, so that
// every compilation keeps its own copy (internal linkage).

inline V load(const double (&a)[lanes]) {
  V v;
  for (std::size_t l = 0; l < lanes; ++l) v[l] = a[l];
  return v;
}
inline M load(const std::int64_t (&a)[lanes]) {
  M v;
  for (std::size_t l = 0; l < lanes; ++l) v[l] = a[l];
  return v;
}
inline V splat(double a) {
  return V{} + a;
}
inline V fabs_v(V a) {
  return reinterpret_cast<V>(reinterpret_cast<M>(a) & INT64_MAX);
}
inline V select(M m, V a, V b) {
  return m ? a : b;
}
inline bool any(M m) {
  std::int64_t r = 0;
  for (std::size_t l = 0; l < lanes; ++l) r |= m[l];
  return r != 0;
}

// hydro::fk_antiderivative: the series of hydro::psi_chi for |x| < 1/4, its exact form otherwise
// (with hydro::expm1_large, the same operations: sea_simd::expm1 and sea_simd::psi_chi_exp).
inline V fk_antiderivative(V zp, V z, V eta, V k) {
  const V u = zp - eta;
  const V w = zp - z;
  const V x = k * u;
  const sea_simd::PsiChi<V> series = sea_simd::psi_chi_series(x);
  V psi = series.psi, chi = series.chi;
  const M exact = ~(fabs_v(x) < 0.25);
  if (any(exact)) {
    const V xe = select(exact, x, splat(1.0));  // no division by 0 in the series' lanes
    const sea_simd::PsiChi<V> e = sea_simd::psi_chi_exp(xe, 1.0 / xe);
    psi = select(exact, e.psi, psi);
    chi = select(exact, e.chi, chi);
  }
  return select(u == 0.0, splat(0.0), x * u * (w * psi - u * chi));
}

// BasicBuoySystem::net_force, fast path (docs/model.md §3); L: either kernel's Lanes.
template <class L>
inline V net_force(const L& p, V eta, V z, V v) {
  const V R = p.R;
  const V lo = -R;
  const V t = eta - z;
  const V s = select(t < lo, lo, select(R < t, R, t));  // std::clamp(eta - z, -R, R)
  constexpr double third = 1.0 / 3.0;
  const V cap = pi * (R * R * (2.0 * third * R + s) - third * s * s * s);
  const V volume = select(s <= lo, splat(0.0), select(s >= R, p.sphere, cap));
  V net = p.rho_g * volume - p.weight;
  const M fk = p.fk_on & (eta > z - R);
  if (any(fk)) {
    const V zr = z + R;
    const V zt = select(zr < eta, zr, eta);  // std::min(eta, z + R)
    const V top = fk_antiderivative(zt, z, eta, p.k);
    const V bottom = fk_antiderivative(z - R, z, eta, p.k);
    net = select(fk, net + p.fk_scale * eta * (top - bottom), net);
  }
  const V area = select(s <= lo, splat(0.0), select(s >= 0.0, p.pi_rr, pi * (R * R - s * s)));
  net -= p.drag_scale * area * fabs_v(v) * v;
  return net;
}
