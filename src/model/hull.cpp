// docs/model.md §18: axisymmetric hulls, their hydrostatics and Froude-Krylov force.
#include "wavebuoy/model/hull.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "wavebuoy/model/hydro.hpp"

namespace wavebuoy::hull {

namespace {

constexpr double kPi = std::numbers::pi;

std::string num(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

// The 8-point Gauss-Legendre rule on [-1, 1] (positive half; symmetric).
constexpr std::array<double, 4> kGlNodes = {0.1834346424956498, 0.5255324099163290,
                                            0.7966664774136267, 0.9602898564975363};
constexpr std::array<double, 4> kGlWeights = {0.3626837833783620, 0.3137066458778873,
                                              0.2223810344533745, 0.1012285362903763};

double bessel_j0(double x) {
  return std::cyl_bessel_j(0.0, x);
}

// int_0^r J0(k r') 2 pi r' dr' = 2 pi r J1(k r) / k  (pi r^2 when k = 0).
double disc_integral(double k, double r) {
  if (r <= 0.0) return 0.0;
  if (k == 0.0) return kPi * r * r;
  return 2.0 * kPi * r * std::cyl_bessel_j(1.0, k * r) / k;
}

bool vertical(const Quadratic& q) {
  return q.c1 == 0.0 && q.c2 == 0.0;
}

// pi [J0(k r_o) d(r_o^2)/dt - J0(k r_i) d(r_i^2)/dt] at t: the walls' dA weighted by J0.
double wall_density(const Segment& seg, double k, double t) {
  double w = 0.0;
  if (!vertical(seg.outer2)) {
    w += bessel_j0(k * std::sqrt(std::max(0.0, seg.outer2(t)))) * seg.outer2.slope(t);
  }
  if (!vertical(seg.inner2)) {
    w -= bessel_j0(k * std::sqrt(std::max(0.0, seg.inner2(t)))) * seg.inner2.slope(t);
  }
  return kPi * w;
}

// Length of the walls' generator over t in [0, tau] (the longer of the two), for the panels.
double wall_length(const Segment& seg, double tau) {
  auto len = [&](const Quadratic& q) {
    const double r0 = std::sqrt(std::max(0.0, q(0.0)));
    const double r1 = std::sqrt(std::max(0.0, q(tau)));
    return std::hypot(tau, r1 - r0) + (q.c2 < 0.0 ? tau : 0.0);  // a zone bulges: add tau
  };
  return std::max(len(seg.outer2), len(seg.inner2));
}

// int_0^tau weight(t) * wall_density(t) dt by 8-point Gauss-Legendre on ring_panels panels.
template <class Weight>
double wall_integral(const Segment& seg, double k, double tau, Weight&& weight) {
  if (tau <= 0.0 || (vertical(seg.outer2) && vertical(seg.inner2))) return 0.0;
  const int panels = ring_panels(k, wall_length(seg, tau));
  const double width = tau / panels;
  const double half = 0.5 * width;
  double sum = 0.0;
  for (int p = 0; p < panels; ++p) {
    const double mid = (p + 0.5) * width;
    double s = 0.0;
    for (std::size_t i = 0; i < kGlNodes.size(); ++i) {
      const double d = half * kGlNodes[i];
      s += kGlWeights[i] * (weight(mid - d) * wall_density(seg, k, mid - d) +
                            weight(mid + d) * wall_density(seg, k, mid + d));
    }
    sum += half * s;
  }
  return sum;
}

double face_integral(const Face& f, double k) {
  return (disc_integral(k, f.outer_to) - disc_integral(k, f.outer_from)) -
         (disc_integral(k, f.inner_to) - disc_integral(k, f.inner_from));
}

}  // namespace

int ring_panels(double k, double ell) {
  const double n = std::ceil(std::abs(k) * ell);
  return n < 1.0 ? 1 : static_cast<int>(std::min(n, 1e6));
}

std::string shape_name(Shape shape) {
  switch (shape) {
    case Shape::sphere:
      return "sphere";
    case Shape::cylinder:
      return "cylinder";
    case Shape::profile:
      return "profile";
  }
  return "profile";
}

std::string fk_pressure_name(FkPressure p) {
  return p == FkPressure::ring ? "ring" : "axis";
}

double Segment::moment(double tau) const {
  return tau * tau * (0.5 * a + tau * (b / 3.0 + tau * (0.25 * c)));
}

void validate(const Profile& profile) {
  const auto& pts = profile.points;
  if (pts.size() < 2) {
    throw std::invalid_argument("a profile needs at least 2 points (z, r_outer, r_inner), got " +
                                std::to_string(pts.size()));
  }
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Point& p = pts[i];
    const std::string where = "profile point " + std::to_string(i + 1) + ": ";
    if (!std::isfinite(p.z) || !std::isfinite(p.r_outer) || !std::isfinite(p.r_inner)) {
      throw std::invalid_argument(where + "z, r_outer and r_inner must be finite numbers");
    }
    if (p.r_inner < 0.0) {
      throw std::invalid_argument(where + "r_inner = " + num(p.r_inner) + " is negative");
    }
    if (p.r_inner > p.r_outer) {
      throw std::invalid_argument(where + "r_inner = " + num(p.r_inner) +
                                  " exceeds r_outer = " + num(p.r_outer));
    }
    if (i > 0 && p.z < pts[i - 1].z) {
      throw std::invalid_argument(where + "z = " + num(p.z) +
                                  " is below the previous point's z = " + num(pts[i - 1].z) +
                                  " (the points go from the keel up)");
    }
  }
  if (!(pts.back().z > pts.front().z)) {
    throw std::invalid_argument("the profile has no height: every point is at z = " +
                                num(pts.front().z));
  }
  double volume = 0.0;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const double h = pts[i + 1].z - pts[i].z;
    auto frustum = [h](double r0, double r1) { return h * (r0 * r0 + r0 * r1 + r1 * r1) / 3.0; };
    volume += kPi * (frustum(pts[i].r_outer, pts[i + 1].r_outer) -
                     frustum(pts[i].r_inner, pts[i + 1].r_inner));
  }
  if (!(volume > 0.0)) throw std::invalid_argument("the profile encloses no volume");
}

Hull Hull::sphere(double R, bool closed_form) {
  if (!(R > 0.0) || !std::isfinite(R)) {
    throw std::invalid_argument("the sphere's radius must be positive, got " + num(R));
  }
  Hull h;
  h.shape_ = Shape::sphere;
  h.closed_form_sphere_ = closed_form;
  h.R_ = R;
  h.profile_.points = {{-R, 0.0, 0.0}, {0.0, R, 0.0}, {R, 0.0, 0.0}};
  // One spherical zone: r^2 = R^2 - (zeta - 0)^2 = 2 R t - t^2 with t = zeta + R.
  Segment s;
  s.zeta0 = -R;
  s.zeta1 = R;
  s.outer2 = {0.0, 2.0 * R, -1.0};
  s.a = 0.0;
  s.b = 2.0 * kPi * R;
  s.c = -kPi;
  h.segments_.push_back(s);
  h.finish();
  return h;
}

Hull Hull::cylinder(double R, double H) {
  if (!(R > 0.0) || !std::isfinite(R)) {
    throw std::invalid_argument("the cylinder's radius must be positive, got " + num(R));
  }
  if (!(H > 0.0) || !std::isfinite(H)) {
    throw std::invalid_argument("the cylinder's height must be positive, got " + num(H));
  }
  Hull h = profile(Profile{{{-0.5 * H, R, 0.0}, {0.5 * H, R, 0.0}}});
  h.shape_ = Shape::cylinder;
  return h;
}

Hull Hull::profile(const Profile& profile) {
  validate(profile);
  Hull h;
  h.shape_ = Shape::profile;
  h.profile_ = profile;
  const auto& pts = profile.points;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const Point& p0 = pts[i];
    const Point& p1 = pts[i + 1];
    const double dz = p1.z - p0.z;
    if (dz > 0.0) {
      Segment s;
      s.zeta0 = p0.z;
      s.zeta1 = p1.z;
      const double mo = (p1.r_outer - p0.r_outer) / dz;
      const double mi = (p1.r_inner - p0.r_inner) / dz;
      s.outer2 = {p0.r_outer * p0.r_outer, 2.0 * p0.r_outer * mo, mo * mo};
      s.inner2 = {p0.r_inner * p0.r_inner, 2.0 * p0.r_inner * mi, mi * mi};
      h.segments_.push_back(s);
    } else {
      h.faces_.push_back({p0.z, p0.r_outer, p1.r_outer, p0.r_inner, p1.r_inner});
    }
  }
  for (auto& s : h.segments_) {
    s.a = kPi * (s.outer2.c0 - s.inner2.c0);
    s.b = kPi * (s.outer2.c1 - s.inner2.c1);
    s.c = kPi * (s.outer2.c2 - s.inner2.c2);
  }
  const Point& first = pts.front();
  const Point& last = pts.back();
  h.faces_.insert(h.faces_.begin(),
                  Face{first.z, first.r_inner, first.r_outer, first.r_inner, first.r_inner});
  h.faces_.push_back(Face{last.z, last.r_outer, last.r_inner, last.r_inner, last.r_inner});
  h.finish();
  return h;
}

void Hull::finish() {
  // Drop the faces of zero area change.
  std::erase_if(faces_, [](const Face& f) {
    return f.outer_from == f.outer_to && f.inner_from == f.inner_to;
  });
  for (Segment& s : segments_) s.c3 = s.c / 3.0;
  keel_ = segments_.front().zeta0;
  top_ = segments_.back().zeta1;
  const std::size_t n = segments_.size();
  zeta0_.resize(n);
  vol_below_.assign(n, 0.0);
  mom_below_.assign(n, 0.0);
  amax_below_.assign(n, 0.0);
  double vol = 0.0, mom = 0.0, amax = 0.0;
  max_radius_ = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    const Segment& s = segments_[j];
    zeta0_[j] = s.zeta0;
    vol_below_[j] = vol;
    mom_below_[j] = mom;
    amax_below_[j] = amax;
    const double h = s.height();
    vol += s.volume(h);
    mom += s.zeta0 * s.volume(h) + s.moment(h);
    amax = std::max({amax, s.area(0.0), s.area(h)});
    if (s.c < 0.0) {
      const double tv = -s.b / (2.0 * s.c);
      if (tv > 0.0 && tv < h) amax = std::max(amax, s.area(tv));
    }
    max_radius_ = std::max({max_radius_, std::sqrt(std::max(0.0, s.outer2(0.0))),
                            std::sqrt(std::max(0.0, s.outer2(h)))});
    if (s.outer2.c2 < 0.0) {
      const double tv = -s.outer2.c1 / (2.0 * s.outer2.c2);
      if (tv > 0.0 && tv < h) max_radius_ = std::max(max_radius_, std::sqrt(s.outer2(tv)));
    }
  }
  total_volume_ = closed_form_sphere_ ? hydro::sphere_volume(R_) : vol;
}

std::size_t Hull::segment_at(double s) const {
  if (zeta0_.size() == 1) return 0;
  const auto it = std::upper_bound(zeta0_.begin(), zeta0_.end(), s);
  if (it == zeta0_.begin()) return 0;
  return static_cast<std::size_t>(it - zeta0_.begin()) - 1;
}

double Hull::cross_section(double zeta) const {
  if (zeta < keel_ || zeta >= top_) return 0.0;
  const Segment& seg = segments_[segment_at(zeta)];
  return seg.area(zeta - seg.zeta0);
}

double Hull::submerged_volume(double s) const {
  if (closed_form_sphere_) return hydro::submerged_volume(R_, s);
  if (s <= keel_) return 0.0;
  if (s >= top_) return total_volume_;
  const std::size_t j = segment_at(s);
  return vol_below_[j] + segments_[j].volume(s - segments_[j].zeta0);
}

double Hull::waterplane_area(double s) const {
  if (closed_form_sphere_) return (s <= -R_ || s >= R_) ? 0.0 : hydro::pi * (R_ * R_ - s * s);
  return cross_section(s);
}

double Hull::projected_area(double s) const {
  if (closed_form_sphere_) return hydro::projected_area(R_, s);
  if (s <= keel_) return 0.0;
  const double st = std::min(s, top_);
  const std::size_t j = segment_at(st);
  const Segment& seg = segments_[j];
  const double tau = st - seg.zeta0;
  double m = std::max({amax_below_[j], seg.area(0.0), seg.area(tau)});
  if (seg.c < 0.0) {
    const double tv = -seg.b / (2.0 * seg.c);
    if (tv > 0.0 && tv < tau) m = std::max(m, seg.area(tv));
  }
  return m;
}

double Hull::buoyancy_centre(double s) const {
  if (s <= keel_) return keel_;
  const double st = std::min(s, top_);
  const std::size_t j = segment_at(st);
  const Segment& seg = segments_[j];
  const double tau = st - seg.zeta0;
  const double v = vol_below_[j] + seg.volume(tau);
  if (!(v > 0.0)) return keel_;
  return (mom_below_[j] + seg.zeta0 * seg.volume(tau) + seg.moment(tau)) / v;
}

double Hull::equilibrium_height(double rho, double g, double m, double T0) const {
  if (closed_form_sphere_) return hydro::equilibrium_height(rho, g, R_, m, T0);
  const double target = (m * g + T0) / (rho * g);
  if (!(target > 0.0) || target >= total_volume_) {
    throw std::domain_error(
        "the buoy cannot float: weight + spool tension exceed the buoyancy "
        "of the fully submerged hull");
  }
  double lo = keel_, hi = top_;  // V(s) increases monotonically in s
  const double span = height();
  for (int i = 0; i < 200 && hi - lo > 1e-15 * span; ++i) {
    const double s = 0.5 * (lo + hi);
    (submerged_volume(s) < target ? lo : hi) = s;
  }
  double s = 0.5 * (lo + hi);
  for (int i = 0; i < 3; ++i) {  // polish: dV/ds = A(s)
    const double dv = cross_section(s);
    if (dv <= 0.0) break;
    const double next = s - (submerged_volume(s) - target) / dv;
    if (!(next > keel_ && next < top_)) break;
    s = next;
  }
  return -s;
}

double Hull::equilibrium_mass(double rho, double draft) const {
  if (!(draft > 0.0) || !(draft < height())) {
    throw std::domain_error("the draft " + num(draft) +
                            " m is not between 0 and the hull's height " + num(height()) + " m");
  }
  return rho * submerged_volume(keel_ + draft);
}

double Hull::natural_period(double rho, double g, double m, double added_mass, double T0) const {
  const double s = -equilibrium_height(rho, g, m, T0);
  const double c33 = heave_stiffness(rho, g, s);
  if (!(c33 > 0.0)) {
    throw std::domain_error("the hull has no waterplane at its equilibrium: no heave period");
  }
  return 2.0 * kPi * std::sqrt((m + added_mass) / c33);
}

// ---------------------------------------------------------------------------------------------
// Froude-Krylov (docs/model.md §18.3).

FkComponent::FkComponent(std::shared_ptr<const Hull> hull, double k, double depth,
                         FkPressure pressure)
    : hull_(std::move(hull)), k_(k), depth_(depth), pressure_(pressure) {
  if (!hull_) throw std::invalid_argument("FkComponent: no hull");
  // q = e^{-2kh}; below 1e-200 the e^{-k u} part is negligible (and its integrals could overflow).
  if (depth_ > 0.0) {
    q_ = std::exp(-2.0 * k_ * depth_);
    if (q_ < 1e-200) q_ = 0.0;
  }
  const auto& segs = hull_->segments();
  const std::size_t n = segs.size();
  if (pressure_ == FkPressure::axis) {
    ep_.resize(n);
    prefix_p_.assign(n + 1, 0.0);
    prefix_m_.assign(n + 1, 0.0);
    for (std::size_t j = 0; j < n; ++j) {
      const Segment& s = segs[j];
      const double h = s.height();
      ep_[j] = std::exp(k_ * s.zeta0);
      // int_{zeta0}^{zeta1} A e^{k zeta} = e^{k zeta1} int_0^h A(h - sigma) e^{-k sigma}.
      const double e_h = std::exp(-k_ * h);
      prefix_p_[j + 1] =
          prefix_p_[j] + std::exp(k_ * s.zeta1) * detail::top_weighted(s, h, k_, +1, e_h);
      if (q_ > 0.0) {
        prefix_m_[j + 1] =
            prefix_m_[j] + std::exp(-k_ * s.zeta1) * detail::top_weighted(s, h, k_, -1, 1.0 / e_h);
      }
    }
  } else {
    ring_p_.assign(n, 0.0);
    ring_m_.assign(n, 0.0);
    // Walls of whole segments and the faces, by height.
    std::vector<std::pair<double, std::pair<double, double>>> parts;  // (zeta, (p, m))
    for (const Segment& s : segs) {
      const double wp =
          wall_integral(s, k_, s.height(), [&](double t) { return std::exp(k_ * (s.zeta0 + t)); });
      const double wm = q_ > 0.0
                            ? wall_integral(s, k_, s.height(),
                                            [&](double t) { return std::exp(-k_ * (s.zeta0 + t)); })
                            : 0.0;
      parts.push_back({s.zeta0, {wp, wm}});  // counted once segment j lies wholly below the cut
    }
    // parts[j] belongs below segment j + 1; the faces at or below segment j's bottom below j.
    const auto& faces = hull_->faces();
    for (std::size_t j = 0; j < n; ++j) {
      double p = j > 0 ? ring_p_[j - 1] + parts[j - 1].second.first : 0.0;
      double m = j > 0 ? ring_m_[j - 1] + parts[j - 1].second.second : 0.0;
      for (const Face& f : faces) {
        const bool below = f.zeta <= segs[j].zeta0 && (j == 0 || f.zeta > segs[j - 1].zeta0);
        if (!below) continue;
        const double fi = face_integral(f, k_);
        p += std::exp(k_ * f.zeta) * fi;
        if (q_ > 0.0) m += std::exp(-k_ * f.zeta) * fi;
      }
      ring_p_[j] = p;
      ring_m_[j] = m;
    }
    ring_all_p_ = ring_p_[n - 1] + parts[n - 1].second.first;
    ring_all_m_ = ring_m_[n - 1] + parts[n - 1].second.second;
    for (const Face& f : faces) {
      if (f.zeta > segs[n - 1].zeta0) {
        const double fi = face_integral(f, k_);
        ring_all_p_ += std::exp(k_ * f.zeta) * fi;
        if (q_ > 0.0) ring_all_m_ += std::exp(-k_ * f.zeta) * fi;
      }
    }
  }
}

double FkComponent::force(double rho, double g, double z, double eta_i, double eta) const {
  if (pressure_ == FkPressure::axis && hull_->is_sphere()) {
    const double R = hull_->max_radius();
    return depth_ > 0.0 ? hydro::froude_krylov_finite(rho, g, R, z, eta_i, eta, k_, depth_)
                        : hydro::froude_krylov_deep(rho, g, R, z, eta_i, eta, k_);
  }
  const double unit = pressure_ == FkPressure::axis ? axis(z, eta) : ring(z, eta);
  return rho * g * eta_i * unit;
}

// By parts (p_dyn = 0 on the waterline, A = 0 above a closed top): F = -int A dp/dzeta, so
// F / (rho g eta_i) = -k/(1+q) [int A e^{k(zeta - s)} - q int A e^{-k(zeta - s)}].
double FkComponent::axis(double z, double eta) const {
  const Hull& h = *hull_;
  const double s = eta - z;
  if (s <= h.keel()) return 0.0;
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  double jp, jm = 0.0;
  if (s >= h.top()) {
    const double es = std::exp(-k_ * s);
    const std::size_t n = h.segments().size();
    jp = es * prefix_p_[n];
    if (q_ > 0.0) jm = prefix_m_[n] / es;
  } else {
    const std::size_t j = h.segment_at(s);
    const Segment& seg = h.segments()[j];
    const double tau = s - seg.zeta0;
    // The one exp of the call, e^{-k s}: not needed on the first segment in deep water with
    // k tau < 1/4 (the series of psi need no exponential).
    const bool need = j > 0 || q_ > 0.0 || k_ * tau >= detail::kPsiSeries;
    const double es = need ? std::exp(-k_ * s) : nan;
    const double e_tau = need ? ep_[j] * es : nan;  // e^{-k tau}
    jp = detail::top_weighted(seg, tau, k_, +1, e_tau);
    if (j > 0) jp += es * prefix_p_[j];
    if (q_ > 0.0) jm = prefix_m_[j] / es + detail::top_weighted(seg, tau, k_, -1, 1.0 / e_tau);
  }
  return -k_ * (jp - q_ * jm) / (1.0 + q_);
}

// The pressure integral itself: F / (rho g eta_i) = int_wet f J0(k r) dA - A(s) (the second
// term is int_wet (-1) dA, zero when fully submerged), f = (e^{k u} + q e^{-k u}) / (1 + q).
double FkComponent::ring(double z, double eta) const {
  const Hull& h = *hull_;
  const double s = eta - z;
  if (s <= h.keel()) return 0.0;
  const double es = std::exp(-k_ * s);
  const double inv = 1.0 / (1.0 + q_);
  if (s >= h.top()) {
    return (es * ring_all_p_ + (q_ > 0.0 ? q_ * ring_all_m_ / es : 0.0)) * inv;
  }
  const auto& segs = h.segments();
  const std::size_t j = h.segment_at(s);
  const Segment& seg = segs[j];
  const double tau = s - seg.zeta0;
  double below = es * ring_p_[j] + (q_ > 0.0 ? q_ * ring_m_[j] / es : 0.0);
  const double cut = wall_integral(seg, k_, tau, [&](double t) {
    const double u = t - tau;  // zeta - s
    return std::exp(k_ * u) + (q_ > 0.0 ? q_ * std::exp(-k_ * u) : 0.0);
  });
  return (below + cut) * inv - h.waterplane_area(s);
}

}  // namespace wavebuoy::hull
