// docs/model.md §18.6: panel meshes of an axisymmetric wetted surface and their files.
#include "wavebuoy/io/mesh.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <numbers>
#include <utility>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/model/hull.hpp"

namespace wavebuoy::mesh {
namespace {

using Vec = std::array<double, 3>;

Vec sub(const Vec& a, const Vec& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
Vec cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double norm(const Vec& a) {
  return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

[[noreturn]] void bad(const std::string& what) {
  throw ConfigError(SourceLocation{"mesh"}, "", what);
}

// The triangles of a panel (one for a triangle, two for a quadrilateral: (a, b, c), (a, c, d)).
template <class F>
void for_triangles(const PanelMesh& m, const std::array<std::size_t, 4>& p, F&& f) {
  const Vec &a = m.nodes[p[0]], &b = m.nodes[p[1]], &c = m.nodes[p[2]], &d = m.nodes[p[3]];
  f(a, b, c);
  if (p[3] != p[2]) f(a, c, d);
}

}  // namespace

Meridian wetted_meridian(const hull::Hull& h, double s, std::size_t panels) {
  if (!(s > h.keel() && s < h.top()))
    bad(fmt::format(
        "the still water at {:g} m in body coordinates does not cut the hull (keel {:g} "
        "m, top {:g} m): the hull is {}",
        s, h.keel(), h.top(), s <= h.keel() ? "out of the water" : "submerged"));
  const auto& segs = h.segments();
  // The curved walls' sampling: half revolve()'s circumferential spacing (a chord's deficit goes
  // as the square of its angle: the meridian's then adds a quarter of the circumference's).
  double length = 0.0;
  for (const hull::Segment& g : segs) {
    if (g.zeta0 >= s) break;
    length += std::min(g.zeta1, s) - g.zeta0;
  }
  length += h.max_radius();
  const double spacing = std::sqrt(2.0 * std::numbers::pi * h.max_radius() * length /
                                   static_cast<double>(std::max<std::size_t>(panels, 1)));
  auto samples = [&](const hull::Segment& g, double t1) -> std::size_t {
    if (g.outer2.c2 == 0.0 && g.inner2.c2 == 0.0) return 1;  // a frustum: straight
    return std::max<std::size_t>(4, static_cast<std::size_t>(std::ceil(2.0 * t1 / spacing)));
  };
  auto radius = [](const hull::Quadratic& q, double t) { return std::sqrt(std::max(0.0, q(t))); };
  Meridian m;
  const double tiny = 1e-12 * (std::abs(s) + h.height());
  auto add = [&](double r, double z) {
    if (std::abs(z) <= tiny) z = 0.0;  // the waterline exactly on the still water
    // A segment's end and the next one's start, equal but for rounding: one point.
    if (m.empty() || std::abs(m.back().r - r) > tiny || std::abs(m.back().z - z) > tiny)
      m.push_back({r, z});
  };
  std::size_t top = 0;
  while (top + 1 < segs.size() && segs[top + 1].zeta0 < s) ++top;
  // Down the outer wall.
  for (std::size_t j = top + 1; j-- > 0;) {
    const hull::Segment& g = segs[j];
    const double t1 = std::min(g.zeta1, s) - g.zeta0;
    const std::size_t n = samples(g, t1);
    for (std::size_t k = n + 1; k-- > 0;) {
      const double t = t1 * static_cast<double>(k) / static_cast<double>(n);
      add(radius(g.outer2, t), g.zeta0 + t - s);
    }
  }
  // The bottom, then up the inner wall while the hole is open.
  const hull::Segment& keel = segs.front();
  add(radius(keel.inner2, 0.0), keel.zeta0 - s);
  if (radius(keel.inner2, 0.0) > 0.0) {
    for (std::size_t j = 0; j <= top; ++j) {
      const hull::Segment& g = segs[j];
      const double t1 = std::min(g.zeta1, s) - g.zeta0;
      const std::size_t n = samples(g, t1);
      for (std::size_t k = 0; k <= n; ++k) {
        const double t = t1 * static_cast<double>(k) / static_cast<double>(n);
        const double r = radius(g.inner2, t);
        add(r, g.zeta0 + t - s);
        if (r == 0.0) return m;  // the hole closes: the surface ends on the axis
      }
    }
  }
  return m;
}

PanelMesh revolve(const Meridian& meridian_in, std::size_t panels) {
  Meridian m;
  for (const MeridianPoint& p : meridian_in) {
    if (!std::isfinite(p.r) || !std::isfinite(p.z) || p.r < 0.0)
      bad(fmt::format("meridian point (r {:g}, z {:g}): r must be >= 0 and both finite", p.r, p.z));
    if (m.empty() || m.back().r != p.r || m.back().z != p.z) m.push_back(p);
  }
  if (m.size() < 2) bad("the wetted surface's meridian needs at least two distinct points");
  if (panels < 32 || panels > 10'000'000)
    throw ConfigError(SourceLocation{"--panels"}, "",
                      fmt::format("--panels = {}: give 32 to 10000000 panels", panels));
  double length = 0.0, r_max = 0.0;
  for (std::size_t i = 0; i + 1 < m.size(); ++i)
    length += std::hypot(m[i + 1].r - m[i].r, m[i + 1].z - m[i].z);
  for (const MeridianPoint& p : m) r_max = std::max(r_max, p.r);
  if (!(r_max > 0.0)) bad("the wetted surface's meridian lies on the axis");
  // n_theta x (length / h) panels with h = 2 pi r_max / n_theta.
  const double nt =
      std::sqrt(2.0 * std::numbers::pi * r_max * static_cast<double>(panels) / length);
  const std::size_t n_theta =
      std::max<std::size_t>(8, 4 * static_cast<std::size_t>(std::llround(nt / 4.0)));
  const double h = 2.0 * std::numbers::pi * r_max / static_cast<double>(n_theta);
  // The samples along the meridian.
  std::vector<MeridianPoint> s{m.front()};
  for (std::size_t i = 0; i + 1 < m.size(); ++i) {
    const double len = std::hypot(m[i + 1].r - m[i].r, m[i + 1].z - m[i].z);
    const auto pieces = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(len / h)));
    for (std::size_t k = 1; k <= pieces; ++k) {
      const double f = static_cast<double>(k) / static_cast<double>(pieces);
      s.push_back({k == pieces ? m[i + 1].r : m[i].r + f * (m[i + 1].r - m[i].r),
                   k == pieces ? m[i + 1].z : m[i].z + f * (m[i + 1].z - m[i].z)});
    }
  }
  PanelMesh out;
  out.circumferential = n_theta;
  // Node rows: one node on the axis, else n_theta.
  std::vector<std::size_t> first(s.size());
  std::vector<bool> axis(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    first[i] = out.nodes.size();
    axis[i] = s[i].r == 0.0;
    if (axis[i]) {
      out.nodes.push_back({0.0, 0.0, s[i].z});
      continue;
    }
    for (std::size_t j = 0; j < n_theta; ++j) {
      const double t =
          2.0 * std::numbers::pi * static_cast<double>(j) / static_cast<double>(n_theta);
      out.nodes.push_back({s[i].r * std::cos(t), s[i].r * std::sin(t), s[i].z});
    }
  }
  auto node = [&](std::size_t i, std::size_t j) {
    return axis[i] ? first[i] : first[i] + j % n_theta;
  };
  for (std::size_t i = 0; i + 1 < s.size(); ++i) {
    if (axis[i] && axis[i + 1]) continue;  // along the axis: no surface
    for (std::size_t j = 0; j < n_theta; ++j) {
      const std::size_t a = node(i, j), b = node(i + 1, j), c = node(i + 1, j + 1),
                        d = node(i, j + 1);
      // (a, b, c, d): along the meridian, then around: the normal d(s) x d(theta) points out of
      // the body for a meridian walked with the body on its left.
      if (axis[i]) {
        out.panels.push_back({b, c, a, a});
      } else if (axis[i + 1]) {
        out.panels.push_back({a, b, d, d});
      } else {
        out.panels.push_back({a, b, c, d});
      }
    }
  }
  return out;
}

MeshCheck check_mesh(const PanelMesh& mesh) {
  MeshCheck c;
  c.panels = mesh.panels.size();
  c.nodes = mesh.nodes.size();
  c.z_min = mesh.nodes.empty() ? 0.0 : mesh.nodes.front()[2];
  c.z_max = c.z_min;
  double scale = 0.0;
  for (const Vec& n : mesh.nodes) {
    c.z_min = std::min(c.z_min, n[2]);
    c.z_max = std::max(c.z_max, n[2]);
    scale = std::max({scale, std::abs(n[0]), std::abs(n[1]), std::abs(n[2])});
  }
  double z2nz = 0.0;
  std::map<std::pair<std::size_t, std::size_t>, std::vector<std::pair<std::size_t, std::size_t>>>
      edges;
  for (const auto& p : mesh.panels) {
    if (p[3] == p[2]) ++c.triangles;
    double panel_area = 0.0;
    for_triangles(mesh, p, [&](const Vec& a, const Vec& b, const Vec& q) {
      const Vec n = cross(sub(b, a), sub(q, a));  // 2 x the vector area
      const double az = 0.5 * n[2];
      panel_area += 0.5 * norm(n);
      const double z1 = a[2], z2 = b[2], z3 = q[2];
      c.volume += (z1 + z2 + z3) / 3.0 * az;
      c.waterplane -= az;
      z2nz += az * (z1 * z1 + z2 * z2 + z3 * z3 + z1 * z2 + z1 * z3 + z2 * z3) / 6.0;
    });
    c.area += panel_area;
    if (!(panel_area > 1e-14 * scale * scale)) ++c.degenerate_panels;
    const std::size_t k = p[3] == p[2] ? 3 : 4;
    for (std::size_t e = 0; e < k; ++e) {
      const std::size_t u = p[e], v = p[(e + 1) % k];
      edges[{std::min(u, v), std::max(u, v)}].emplace_back(u, v);
    }
  }
  c.z_buoyancy = c.volume != 0.0 ? z2nz / (2.0 * c.volume) : 0.0;
  const double tol = 1e-12 * std::max(scale, 1.0);
  for (const auto& [key, uses] : edges) {
    if (uses.size() == 1) {
      ++c.boundary_edges;
      if (std::abs(mesh.nodes[key.first][2]) > tol || std::abs(mesh.nodes[key.second][2]) > tol)
        ++c.boundary_edges_off_waterline;
    } else if (uses.size() > 2) {
      ++c.nonmanifold_edges;
    } else if (uses[0] == uses[1]) {
      ++c.misoriented_edges;
    }
  }
  return c;
}

namespace {

// Each panel as triangles with their unit normals (STL).
template <class F>
void stl_facets(const PanelMesh& mesh, F&& f) {
  for (const auto& p : mesh.panels)
    for_triangles(mesh, p, [&](const Vec& a, const Vec& b, const Vec& q) {
      Vec n = cross(sub(b, a), sub(q, a));
      const double l = norm(n);
      if (l > 0.0) n = {n[0] / l, n[1] / l, n[2] / l};
      f(n, a, b, q);
    });
}

void put_f32(std::string& s, double v) {
  const auto f = static_cast<float>(v);
  std::uint32_t u = 0;
  std::memcpy(&u, &f, 4);
  for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((u >> (8 * i)) & 0xFFu));
}

}  // namespace

std::string to_stl_ascii(const PanelMesh& mesh, const std::string& title) {
  std::string name = title;
  std::replace_if(
      name.begin(), name.end(), [](char ch) { return ch == ' ' || ch == '\n'; }, '_');
  std::string s = "solid " + name + "\n";
  stl_facets(mesh, [&](const Vec& n, const Vec& a, const Vec& b, const Vec& q) {
    s += fmt::format("facet normal {:.9e} {:.9e} {:.9e}\n outer loop\n", n[0], n[1], n[2]);
    for (const Vec* v : {&a, &b, &q})
      s += fmt::format("  vertex {:.9e} {:.9e} {:.9e}\n", (*v)[0], (*v)[1], (*v)[2]);
    s += " endloop\nendfacet\n";
  });
  s += "endsolid " + name + "\n";
  return s;
}

std::string to_stl_binary(const PanelMesh& mesh, const std::string& title) {
  std::string s(80, ' ');
  std::memcpy(s.data(), title.data(), std::min<std::size_t>(title.size(), 80));
  if (title.rfind("solid", 0) == 0) s[0] = 'S';  // a binary STL must not start with "solid"
  std::uint32_t count = 0;
  for (const auto& p : mesh.panels) count += p[3] == p[2] ? 1 : 2;
  for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((count >> (8 * i)) & 0xFFu));
  stl_facets(mesh, [&](const Vec& n, const Vec& a, const Vec& b, const Vec& q) {
    for (const Vec* v : {&n, &a, &b, &q})
      for (double x : *v) put_f32(s, x);
    s.push_back('\0');
    s.push_back('\0');
  });
  return s;
}

std::string to_gdf(const PanelMesh& mesh, const std::string& title, double gravity) {
  std::string s = title.substr(0, title.find('\n')) + "\n";
  s += fmt::format("  1.0  {:.6g}   ULEN GRAV\n  0  0   ISX ISY\n  {}\n", gravity,
                   mesh.panels.size());
  for (const auto& p : mesh.panels)
    for (std::size_t k = 0; k < 4; ++k) {
      const Vec& v = mesh.nodes[p[k]];
      s += fmt::format("  {:.9e}  {:.9e}  {:.9e}\n", v[0], v[1], v[2]);
    }
  return s;
}

std::string to_nemoh(const PanelMesh& mesh) {
  std::string s = "    2   0\n";
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i)
    s += fmt::format("  {}  {:.9e}  {:.9e}  {:.9e}\n", i + 1, mesh.nodes[i][0], mesh.nodes[i][1],
                     mesh.nodes[i][2]);
  s += "  0  0.00  0.00  0.00\n";
  for (const auto& p : mesh.panels)
    s += fmt::format("  {}  {}  {}  {}\n", p[0] + 1, p[1] + 1, p[2] + 1, p[3] + 1);
  s += "  0  0  0  0\n";
  return s;
}

}  // namespace wavebuoy::mesh
