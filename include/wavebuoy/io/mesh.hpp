// docs/model.md §18.6: panel meshes of an axisymmetric wetted surface, for a BEM solver
// (Capytaine, NEMOH, WAMIT): the surface of revolution of a meridian polyline, its checks
// (watertight but for the waterline, normals outward, volume and waterplane by the divergence
// theorem) and its files (STL binary or ASCII, WAMIT low-order GDF, Nemoh .dat).
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace wavebuoy::hull {
class Hull;
}

namespace wavebuoy::mesh {

// A point (r, z) of a meridian: radius r >= 0 [m], height z [m] (z up, z = 0 the still water).
struct MeridianPoint {
  double r = 0.0, z = 0.0;
};

// The wetted surface's meridian in the (r, z) half-plane: down the outer wall from the waterline,
// along the bottom inwards, and (an annulus) up the inner wall to the waterline (the body on the
// right of the direction of travel). Consecutive equal points are dropped; a point with r = 0
// closes the surface at the axis.
using Meridian = std::vector<MeridianPoint>;

// The meridian of `hull`'s wetted surface with the still water at height s in body coordinates
// (the reference point at z = -s), in mesh coordinates (z = zeta - s: 0 at the still water). The
// walls are the hull's own: a frustum is one straight piece, a spherical zone is sampled at about
// the spacing `panels` gives revolve(). An annulus's inner wall is wetted when its hole is open at
// the keel. Throws ConfigError when the hull is not cut by the water at s (airborne or submerged).
Meridian wetted_meridian(const hull::Hull& hull, double s, std::size_t panels);

// Quadrilateral panels on shared nodes; a triangle repeats its last node (panel[3] == panel[2]),
// as WAMIT's low-order GDF writes one. Vertices in the order whose right-hand normal points out of
// the body, into the water.
struct PanelMesh {
  std::vector<std::array<double, 3>> nodes;
  std::vector<std::array<std::size_t, 4>> panels;
  std::size_t circumferential = 0;  // panels around the axis
};

// The surface of revolution of `meridian`, with about `panels` panels (at least 4 x 8): n_theta
// around the axis (a multiple of 4, at least 8) and, along each meridian segment, pieces about as
// long as the circumferential spacing at the largest radius, so the panels are near square there.
// Throws ConfigError (key --panels or the meridian's) for fewer than two points or a bad count.
PanelMesh revolve(const Meridian& meridian, std::size_t panels);

// What the checks of docs/model.md §18.6 measure on a mesh.
struct MeshCheck {
  std::size_t panels = 0, triangles = 0, nodes = 0;
  double area = 0.0;        // wetted area [m^2]
  double volume = 0.0;      // int z n_z dS over the panels (the lid at z = 0 adds nothing) [m^3]
  double waterplane = 0.0;  // -int n_z dS: the area of the missing lid [m^2]
  double z_buoyancy = 0.0;  // centre of buoyancy: int z^2 n_z dS / (2 V) [m]
  double z_min = 0.0, z_max = 0.0;
  // Edges used by one panel only (the waterline's, when the mesh is closed but for its lid), by
  // more than two, and interior edges walked twice the same way (inconsistent orientation).
  std::size_t boundary_edges = 0, nonmanifold_edges = 0, misoriented_edges = 0;
  // The boundary edges off the plane z = 0 (a hole elsewhere than the waterline).
  std::size_t boundary_edges_off_waterline = 0;
  std::size_t degenerate_panels = 0;  // of zero area
};
MeshCheck check_mesh(const PanelMesh& mesh);

// The files. `title` is the first line of the GDF (and the ASCII STL's solid name).
std::string to_stl_ascii(const PanelMesh& mesh, const std::string& title);
std::string to_stl_binary(const PanelMesh& mesh, const std::string& title);
// WAMIT low-order GDF: ULEN = 1, the gravity g, no symmetry planes (ISX = ISY = 0).
std::string to_gdf(const PanelMesh& mesh, const std::string& title, double gravity);
// Nemoh's mesh (.dat, Nemoh 2 / Capytaine "nemoh" format): "2 0", the nodes, "0 0. 0. 0.", the
// panels by 1-based nodes, "0 0 0 0".
std::string to_nemoh(const PanelMesh& mesh);

}  // namespace wavebuoy::mesh
