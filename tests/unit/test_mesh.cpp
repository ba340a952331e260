// docs/model.md §18.6: the panel meshes of a wetted surface of revolution and their files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <sstream>
#include <string>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/io/mesh.hpp"
#include "wavebuoy/model/hull.hpp"

namespace wavebuoy {
namespace {

using mesh::Meridian;
constexpr double kPi = std::numbers::pi;

// The flat-bottomed cylinder R 0.35, draft 0.63 (the WEC-Sim cylinder), walked down the wall and
// in along the bottom.
Meridian cylinder(double R = 0.35, double d = 0.63) {
  return {{R, 0.0}, {R, -d}, {0.0, -d}};
}
// RM3's float: annulus, outer wall r 10 to z -2, cone to r 5 at z -3, bottom to r 3, inner wall.
Meridian rm3() {
  return {{10, 0}, {10, -2}, {5, -3}, {3, -3}, {3, 0}};
}

void expect_closed_but_lid(const mesh::MeshCheck& c) {
  EXPECT_GT(c.boundary_edges, 0u);
  EXPECT_EQ(c.boundary_edges_off_waterline, 0u);
  EXPECT_EQ(c.nonmanifold_edges, 0u);
  EXPECT_EQ(c.misoriented_edges, 0u);
  EXPECT_EQ(c.degenerate_panels, 0u);
}

// The cylinder's mesh is the prism on the inscribed n-gon: its volume and waterplane are the
// n-gon's exactly (n/2 R^2 sin(2 pi / n) times d), and they converge as 1/n^2 = O(1/N).
TEST(Mesh, CylinderIsThePrismOnTheInscribedPolygon) {
  const double R = 0.35, d = 0.63;
  double previous = 0.0;
  for (std::size_t N : {250u, 1000u, 4000u}) {
    const mesh::PanelMesh m = mesh::revolve(cylinder(R, d), N);
    const mesh::MeshCheck c = mesh::check_mesh(m);
    expect_closed_but_lid(c);
    const auto n = static_cast<double>(m.circumferential);
    const double polygon = 0.5 * n * R * R * std::sin(2 * kPi / n);
    EXPECT_NEAR(c.waterplane, polygon, 1e-12 * polygon);
    EXPECT_NEAR(c.volume, polygon * d, 1e-12 * polygon * d);
    EXPECT_NEAR(c.z_buoyancy, -0.5 * d, 1e-12);
    EXPECT_EQ(c.boundary_edges, m.circumferential);
    EXPECT_EQ(c.triangles, m.circumferential);  // the bottom's centre
    EXPECT_NEAR(static_cast<double>(c.panels) / static_cast<double>(N), 1.0, 0.35) << N;
    const double err = 1.0 - c.volume / (kPi * R * R * d);
    std::printf("[mesh] cylinder N %zu: %zu panels, n_theta %zu, volume error %.3e\n", N, c.panels,
                m.circumferential, err);
    EXPECT_GT(err, 0.0);
    if (previous > 0.0) {
      EXPECT_LT(err, previous / 2.5);  // ~1/4 per 4 x N
    }
    previous = err;
  }
}

// RM3's annular float with its cone: watertight but for the two waterlines (outer and inner), the
// normals outward (positive volume; the inner wall's towards the axis), volume and waterplane
// within the discretisation error of the exact ones.
TEST(Mesh, AnnularFloatWithACone) {
  const double exact_v = kPi * (100.0 - 9.0) * 2.0 +                     // wall to z = -2
                         kPi / 3.0 * (100.0 + 50.0 + 25.0) - kPi * 9.0;  // the cone ring to -3
  const double exact_awp = kPi * (100.0 - 9.0);
  const mesh::PanelMesh m = mesh::revolve(rm3(), 2000);
  const mesh::MeshCheck c = mesh::check_mesh(m);
  expect_closed_but_lid(c);
  EXPECT_EQ(c.boundary_edges, 2 * m.circumferential);
  EXPECT_EQ(c.triangles, 0u);
  const auto n = static_cast<double>(m.circumferential);
  const double ratio = 0.5 * n * std::sin(2 * kPi / n) / kPi;  // polygon / circle
  EXPECT_NEAR(c.volume, exact_v * ratio, 1e-9 * exact_v);
  EXPECT_NEAR(c.waterplane, exact_awp * ratio, 1e-9 * exact_awp);
  EXPECT_LT(std::abs(c.volume / exact_v - 1.0), 0.005);
  std::printf("[mesh] rm3 float: %zu panels, V %.4f m^3 (exact %.4f), Awp %.4f m^2 (exact %.4f)\n",
              c.panels, c.volume, exact_v, c.waterplane, exact_awp);
}

// Reads a GDF back (ULEN, g, ISX ISY, NPAN, 4 x NPAN vertices) and sums z n_z dS over its panels.
double gdf_volume(const std::string& text, std::size_t& panels) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  double ulen = 0, g = 0;
  int isx = 0, isy = 0;
  in >> ulen >> g;
  std::getline(in, line);
  in >> isx >> isy;
  std::getline(in, line);
  in >> panels;
  double v = 0.0;
  for (std::size_t p = 0; p < panels; ++p) {
    double x[4][3];
    for (auto& q : x) in >> q[0] >> q[1] >> q[2];
    auto tri = [&](int a, int b, int c) {
      const double ux = x[b][0] - x[a][0], uy = x[b][1] - x[a][1];
      const double vx = x[c][0] - x[a][0], vy = x[c][1] - x[a][1];
      v += (x[a][2] + x[b][2] + x[c][2]) / 3.0 * 0.5 * (ux * vy - uy * vx);
    };
    tri(0, 1, 2);
    tri(0, 2, 3);
  }
  return v;
}

TEST(Mesh, FilesHoldTheSamePanels) {
  const mesh::PanelMesh m = mesh::revolve(cylinder(), 600);
  const mesh::MeshCheck c = mesh::check_mesh(m);
  const std::size_t tris = 2 * c.panels - c.triangles;
  // GDF: the panels read back give the same volume (to the 10 digits written).
  std::size_t np = 0;
  const std::string gdf = mesh::to_gdf(m, "wavebuoy hull test", 9.81);
  EXPECT_NEAR(gdf_volume(gdf, np), c.volume, 1e-8);
  EXPECT_EQ(np, c.panels);
  // Binary STL: 80 + 4 + 50 bytes per triangle, the count in the header.
  const std::string stl = mesh::to_stl_binary(m, "solid-looking title");
  ASSERT_EQ(stl.size(), 84 + 50 * tris);
  EXPECT_NE(stl.rfind("solid", 0), 0u);
  std::uint32_t count = 0;
  std::memcpy(&count, stl.data() + 80, 4);
  EXPECT_EQ(count, tris);
  // ASCII STL: one facet per triangle, normals unit and outward on the wall.
  const std::string ascii = mesh::to_stl_ascii(m, "cyl");
  std::size_t facets = 0;
  for (std::size_t at = 0; (at = ascii.find("facet normal", at)) != std::string::npos; ++at)
    ++facets;
  EXPECT_EQ(facets, tris);
  EXPECT_EQ(ascii.rfind("solid cyl\n", 0), 0u);
  // Nemoh: "2 0", the nodes, a zero line, the panels (1-based), a zero line.
  const std::string nemoh = mesh::to_nemoh(m);
  std::istringstream in(nemoh);
  int two = 0, sym = 1;
  in >> two >> sym;
  EXPECT_EQ(two, 2);
  EXPECT_EQ(sym, 0);
  std::size_t nodes = 0, panels = 0;
  for (;;) {
    std::size_t i = 0;
    double x, y, z;
    in >> i >> x >> y >> z;
    if (i == 0) break;
    EXPECT_EQ(i, ++nodes);
  }
  EXPECT_EQ(nodes, c.nodes);
  for (;;) {
    std::size_t a, b, cc, d;
    in >> a >> b >> cc >> d;
    if (a == 0) break;
    EXPECT_LE(std::max({a, b, cc, d}), nodes);
    ++panels;
  }
  EXPECT_EQ(panels, c.panels);
}

TEST(Mesh, RefusesBadInput) {
  EXPECT_THROW((void)mesh::revolve({{0.3, 0.0}}, 500), ConfigError);
  EXPECT_THROW((void)mesh::revolve({{0.0, 0.0}, {0.0, -1.0}}, 500), ConfigError);
  EXPECT_THROW((void)mesh::revolve({{-1.0, 0.0}, {0.0, -1.0}}, 500), ConfigError);
  EXPECT_THROW((void)mesh::revolve(cylinder(), 3), ConfigError);
}

// The hulls' wetted surfaces (hull.hpp): the mesh's volume, waterplane and centre of buoyancy
// against the hull's own at the draft, within the discretisation error, converging with N.
void expect_like_the_hull(const hull::Hull& h, double s, const char* name) {
  const double v = h.submerged_volume(s), awp = h.waterplane_area(s);
  const double zb = h.buoyancy_centre(s) - s;  // in mesh coordinates
  double previous = 1.0;
  for (std::size_t N : {500u, 2000u, 8000u}) {
    const mesh::PanelMesh m = mesh::revolve(mesh::wetted_meridian(h, s, N), N);
    const mesh::MeshCheck c = mesh::check_mesh(m);
    expect_closed_but_lid(c);
    const double ev = std::abs(c.volume / v - 1.0), ea = std::abs(c.waterplane / awp - 1.0);
    std::printf(
        "[mesh] %s N %zu: %zu panels; volume %.6g (hull %.6g, %.2e), waterplane %.6g "
        "(hull %.6g, %.2e), zB %.5g (hull %.5g)\n",
        name, N, c.panels, c.volume, v, ev, c.waterplane, awp, ea, c.z_buoyancy, zb);
    // The inscribed polygon's deficit 1 - sin(2 pi/n)/(2 pi/n) ~ (2 pi/n)^2 / 6, n = n_theta;
    // a curved wall's chords add theirs (the sphere's: about as much again).
    const double bound = 4.0 * std::pow(2 * kPi / static_cast<double>(m.circumferential), 2) / 6;
    EXPECT_LT(ev, bound) << name << " N " << N;
    EXPECT_LT(ea, bound) << name << " N " << N;
    EXPECT_NEAR(c.z_buoyancy, zb, 2 * bound * std::abs(zb) + 1e-12) << name;
    EXPECT_NEAR(c.z_max, 0.0, 1e-15);
    EXPECT_NEAR(c.z_min, h.keel() - s, 1e-12);
    EXPECT_LT(ev, previous) << name;
    previous = ev;
  }
}

TEST(Mesh, HullsWettedSurfacesMatchTheirHydrostatics) {
  // The WEC-Sim cylinder (R 0.35, height 1.26 about its centre, draft 0.63: s = 0).
  expect_like_the_hull(hull::Hull::cylinder(0.35, 1.26), 0.0, "cylinder");
  // The paper's sphere at 0.87 R draft (s = -0.13 R), its closed form and its zone.
  expect_like_the_hull(hull::Hull::sphere(0.5), -0.065, "sphere");
  expect_like_the_hull(hull::Hull::sphere(0.5, false), -0.065, "sphere (profile path)");
  // RM3's float as a profile (annulus and cone), z = 0 at the still water.
  const hull::Hull rm3 =
      hull::Hull::profile({{{-3.0, 5.0, 3.0}, {-2.0, 10.0, 3.0}, {2.0, 10.0, 3.0}}});
  expect_like_the_hull(rm3, 0.0, "rm3 float");
  // The WaveBot: cylinder r 0.88 down to -0.16, frustum to r 0.35 at -0.53.
  const hull::Hull wavebot =
      hull::Hull::profile({{{-0.53, 0.35, 0.0}, {-0.16, 0.88, 0.0}, {0.01, 0.88, 0.0}}});
  expect_like_the_hull(wavebot, 0.0, "wavebot");
  // Out of the water, or under it: refused.
  EXPECT_THROW((void)mesh::wetted_meridian(wavebot, -1.0, 500), ConfigError);
  EXPECT_THROW((void)mesh::wetted_meridian(wavebot, 0.5, 500), ConfigError);
}

}  // namespace
}  // namespace wavebuoy
