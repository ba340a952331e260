// docs/model.md §14.4: Hulme's floating hemisphere in heave, deep water, from his table.
#include <fmt/format.h>

#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "bem_detail.hpp"

namespace wavebuoy {
namespace {

// Hulme, A. (1982) "The wave forces acting on a floating hemisphere undergoing forced periodic
// oscillations", J. Fluid Mech. 121:443-463: kA, A = a33 / (rho (2/3) pi A^3),
// B = b33 / (rho (2/3) pi A^3 omega), k = omega^2 / g.
// Transcription: LHEEA/Hulme_Heaving_Sphere @ a0a892b482a3bc30b4966830e03952ca095904f2,
// comparison/HulmeResult.dat (GPL-3.0 repository; the numbers are Hulme's published table).
struct Row {
  double ka, a, b;
};
constexpr std::array<Row, 26> kHulme = {{
    {0.0, 0.8310, 0.0000}, {0.05, 0.8764, 0.1036}, {0.1, 0.8627, 0.1816}, {0.2, 0.7938, 0.2793},
    {0.3, 0.7157, 0.3254}, {0.4, 0.6452, 0.3410},  {0.5, 0.5861, 0.3391}, {0.6, 0.5381, 0.3271},
    {0.7, 0.4999, 0.3098}, {0.8, 0.4698, 0.2899},  {0.9, 0.4464, 0.2691}, {1.0, 0.4284, 0.2484},
    {1.2, 0.4047, 0.2096}, {1.4, 0.3924, 0.1756},  {1.6, 0.3871, 0.1469}, {1.8, 0.3864, 0.1229},
    {2.0, 0.3884, 0.1031}, {2.5, 0.3988, 0.0674},  {3.0, 0.4111, 0.0452}, {4.0, 0.4322, 0.0219},
    {5.0, 0.4471, 0.0116}, {6.0, 0.4574, 0.0066},  {7.0, 0.4647, 0.0040}, {8.0, 0.4700, 0.0026},
    {9.0, 0.4740, 0.0017}, {10.0, 0.4771, 0.0012},
}};

// Monotone piecewise-cubic Hermite interpolation (Fritsch-Carlson) of y(x) at xs.
std::vector<double> pchip(const std::vector<double>& x, const std::vector<double>& y,
                          const std::vector<double>& xs) {
  const std::size_t n = x.size();
  std::vector<double> h(n - 1), d(n - 1), m(n, 0.0);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    h[i] = x[i + 1] - x[i];
    d[i] = (y[i + 1] - y[i]) / h[i];
  }
  m[0] = d[0];
  m[n - 1] = d[n - 2];
  for (std::size_t i = 1; i + 1 < n; ++i) {
    if (d[i - 1] * d[i] <= 0.0) {
      m[i] = 0.0;
    } else {
      const double w1 = 2.0 * h[i] + h[i - 1], w2 = h[i] + 2.0 * h[i - 1];
      m[i] = (w1 + w2) / (w1 / d[i - 1] + w2 / d[i]);
    }
  }
  std::vector<double> out(xs.size());
  std::size_t k = 0;
  for (std::size_t j = 0; j < xs.size(); ++j) {
    const double v = xs[j];
    while (k + 2 < n && v > x[k + 1]) ++k;
    const double t = (v - x[k]) / h[k];
    const double h00 = (1 + 2 * t) * (1 - t) * (1 - t), h10 = t * (1 - t) * (1 - t);
    const double h01 = t * t * (3 - 2 * t), h11 = t * t * (t - 1);
    out[j] = h00 * y[k] + h10 * h[k] * m[k] + h01 * y[k + 1] + h11 * h[k] * m[k + 1];
  }
  return out;
}

}  // namespace

HeaveDatabase hulme_hemisphere(double radius, double rho, double g) {
  if (!(radius > 0.0) || !(rho > 0.0) || !(g > 0.0))
    bem_detail::fail("hulme", "radius, rho and g must be positive");
  HeaveDatabase db;
  db.source = "hulme";
  db.format = "hulme";
  db.rho = rho;
  db.g = g;
  db.depth = 0.0;
  const double vol = 2.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  const double m0 = rho * vol;
  // The hemisphere's mass rho (2/3) pi R^3 and stiffness rho g pi R^2 must be normal finite
  // numbers: a radius whose cube underflows (1e-300, 1e-310) made the fit loop on zeros for ever
  // (and took 9.6 GB), one whose cube overflows gives no finite coefficient.
  const double stiffness = rho * g * std::numbers::pi * radius * radius;
  for (const double v : {m0, stiffness, m0 * g}) {
    if (!(v >= std::numeric_limits<double>::min() && std::isfinite(v))) {
      bem_detail::fail("hulme", fmt::format("the hemisphere's mass ({} kg) and stiffness ({} N/m) "
                                            "are not normal finite numbers at radius {} m",
                                            m0, stiffness, radius));
    }
  }
  auto omega_of = [&](double ka) { return std::sqrt(ka * g / radius); };
  for (const Row& r : kHulme) {
    if (r.ka <= 0.0) continue;
    const double w = omega_of(r.ka);
    db.omega.push_back(w);
    db.added_mass.push_back(r.a * m0);
    db.damping.push_back(r.b * m0 * w);
  }
  db.volume = vol;
  db.stiffness = stiffness;
  // A_inf: the table stops at kA = 10 (A = 0.4771, rising like 0.5 - 0.23/kA); the
  // infinite-frequency limit of the floating hemisphere is A = 1/2 (WAMIT's sphere.out gives
  // 130.8768 / (2/3 pi 5^3) = 0.49991).
  db.added_mass_inf = 0.5 * m0;
  db.added_mass_inf_computed = false;
  // K(t): B interpolated (PCHIP in kA) on a fine omega grid up to kA = 10, continued beyond by the
  // power law B = b10 (kA / 10)^-p fitted (least squares in log-log) to kA = 7, 8, 9, 10, up to
  // kA = 1000 (omega x 10).
  std::vector<double> ka, bh;
  for (const Row& r : kHulme) {
    ka.push_back(r.ka);
    bh.push_back(r.b);
  }
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 22; i < 26; ++i) {
    const double lx = std::log(kHulme[i].ka), ly = std::log(kHulme[i].b);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  const double slope = (4.0 * sxy - sx * sy) / (4.0 * sxx - sx * sx);  // -p
  const double intercept = (sy - slope * sx) / 4.0;
  const double w10 = omega_of(10.0);
  const std::size_t n_fine = 4000, n_tail = 4000;
  std::vector<double> wf, kaf;
  for (std::size_t i = 0; i <= n_fine; ++i) {
    const double w = w10 * static_cast<double>(i) / static_cast<double>(n_fine);
    wf.push_back(w);
    kaf.push_back(w * w * radius / g);
  }
  std::vector<double> bf = pchip(ka, bh, kaf);
  for (std::size_t i = 0; i < wf.size(); ++i) bf[i] = std::max(0.0, bf[i]) * m0 * wf[i];
  const std::vector<double> t = bem_detail::default_irf_grid(wf, bf);
  for (std::size_t i = 1; i <= n_tail; ++i) {
    const double w = w10 * std::pow(10.0, static_cast<double>(i) / static_cast<double>(n_tail));
    const double kaw = w * w * radius / g;
    wf.push_back(w);
    bf.push_back(std::exp(intercept + slope * std::log(kaw)) * m0 * w);
  }
  db.irf_t = t;
  db.irf_k = bem_detail::kernel_from_damping(wf, bf, t);
  db.irf_computed = true;
  db.note =
      "Hulme (1982) table, kA = 0.05 ... 10; A_inf = 0.5 rho (2/3) pi R^3 (the limit); K(t) "
      "from B interpolated (PCHIP) and continued beyond kA = 10 by B ~ kA^" +
      std::to_string(slope);
  bem_detail::finish(db);
  return db;
}

}  // namespace wavebuoy
