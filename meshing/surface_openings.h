// The openings of a vessel surface (where the segmentation cut the inlet and
// the outlets): found as open boundary loops, fitted with a plane disc,
// named, and capped.
#pragma once

#include "meshing/layered_mesh.h"
#include <optional>
#include <string>
#include <vector>

namespace anxfsi::meshing
{
/// "(x, y, z)" with `precision` decimals, for messages.
std::string point_text(const Point& p, int precision = 2);

/// One opening: its rim and the disc fitted to it.
struct Opening
{
  std::string name;              ///< "inlet", "outlet_1", ...
  std::vector<std::int64_t> rim; ///< nodes in the wall's edge direction
  Point centre{};                ///< area centroid of the fan cap
  Point normal{};                ///< unit, pointing out of the lumen
  double area = 0;               ///< of the cap, projected on its plane
  double radius = 0;             ///< equivalent radius sqrt(area / pi)
  double off_plane = 0;          ///< largest rim distance from the plane
  std::string solid_name;        ///< closed multi-solid input: the cap's
};

/// The closed boundary loops of `wall`, each in the direction its
/// triangles traverse their boundary edges.
/// @throws std::runtime_error naming `where` if a node is on two loops
/// (a non-manifold node)
std::vector<std::vector<std::int64_t>> boundary_loops(const LumenSurface& wall,
                                                      const std::string& where);

/// A cap solid removed from a closed multi-solid surface.
struct CapSolid
{
  std::string name; ///< its solid name in the file
  Point centre;     ///< mean of its nodes
};

/// A closed multi-solid surface (an STL with the wall and the caps as
/// separate solids, `solid_names` by patch) becomes the wall alone, open
/// where the caps were; returns the caps removed (none, and `wall`
/// unchanged, for a single-solid surface). The wall is the solid named
/// "wall", else the one with the most faces.
std::vector<CapSolid>
remove_cap_solids(LumenSurface& wall,
                  const std::vector<std::string>& solid_names);

/// Find, fit and name the openings of `wall` (cleaned, coherently
/// oriented, open), and orient `wall` so its normals point out of the
/// lumen (the closed volume with the fan caps is positive). Naming: the
/// inlet is the opening nearest `inlet_near` if given, else the cap solid
/// whose name starts with "inlet", else the largest; the others are
/// outlet_1, outlet_2, ... by decreasing radius, equal radii (to 1e-9
/// relative) by increasing x, then y, then z of the centre.
/// @throws std::runtime_error naming `where`: "no openings", "only one
/// opening"
std::vector<Opening> find_openings(LumenSurface& wall, const std::string& where,
                                   const std::optional<Point>& inlet_near = {},
                                   const std::vector<CapSolid>& caps = {});

/// Move every rim node onto its opening's plane (so that the sections of
/// the mesh are plane), refusing openings that are not planar.
/// @throws std::runtime_error naming the opening if a rim node lies
/// farther than `tolerance` x its radius from the fitted plane
void flatten_openings(LumenSurface& wall, std::vector<Opening>& openings,
                      double tolerance, const std::string& where);

/// Extend the vessel straight out of every (flattened) opening by
/// `length` x its radius: rings of the rim moved along the opening's
/// normal, about one rim edge apart. The section then lies on a straight
/// prism, whose surface normals at the rim are in the section's plane, as
/// the layered extrusion needs (an oblique cut tilts them and the extruded
/// rims leave the plane); it also lets the inflow develop. The openings
/// move to the extensions' ends.
void add_flow_extensions(LumenSurface& wall, std::vector<Opening>& openings,
                         double length);

/// `wall` closed by a fan of triangles from each opening's centre: patch 0
/// for the wall, k + 1 for opening k; outward oriented like the wall.
LumenSurface capped_surface(const LumenSurface& wall,
                            const std::vector<Opening>& openings);

/// The volume a closed, outward-oriented surface encloses.
double enclosed_volume(const LumenSurface& closed);

/// The total area of the triangles of `surface` (of patch `patch`, or all
/// with -1).
double surface_area(const LumenSurface& surface, int patch = -1);

/// The openings as a Markdown table (name, centre, normal, radius, area,
/// off-plane), lengths in `unit`.
std::string openings_table(const std::vector<Opening>& openings,
                           const std::string& unit);
} // namespace anxfsi::meshing
