// Tetrahedral fill of a closed triangulated surface, reproducible bit for
// bit: the isotropic core of the layered meshes.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace anxfsi::meshing
{
/// Tetrahedra filling a closed surface. Nodes 0..n-1 are the surface's own
/// nodes (unchanged); nodes n.. are the interior nodes in `interior_x`.
struct CoreFill
{
  std::vector<double> interior_x;  ///< 3 coordinates per interior node
  std::vector<std::int64_t> cells; ///< 4 node indices per tetrahedron
};

/// A target edge length at a point (3 coordinates).
using SizeField = std::function<double(const double*)>;

/// The pairs of triangles of the surface (`x`, `triangles`) that share no
/// node and cross (an edge of one passes through the interior of the
/// other), with a point of each crossing; at most `limit` of them (0: all).
/// Triangles are bucketed on a grid of the longest edge, so the cost grows
/// like the number of triangles.
struct Crossing
{
  std::size_t first, second;
  std::array<double, 3> at;
};
std::vector<Crossing>
surface_crossings(const std::vector<double>& x,
                  const std::vector<std::int64_t>& triangles,
                  std::size_t limit = 0);

/// The surface given to fill_closed_surface intersects itself.
struct SelfIntersection : std::runtime_error
{
  std::array<double, 3> where;
  SelfIntersection(const std::array<double, 3>& p, const std::string& message)
      : std::runtime_error(message), where(p)
  {
  }
};

/// Fill the closed, manifold surface (`x`, `triangles`) with quality
/// tetrahedra of edge length about `size` (TetGen: radius-edge ratio and
/// minimum dihedral angle bounded, volume at most twice that of the regular
/// tetrahedron of edge `size`). With a `size_field` (values <= `size`) the
/// same volume bound holds with the field's value at each tetrahedron's
/// centroid, so the fill is graded. The surface triangles are kept as they are
/// (no nodes are added on them), so the fill conforms to whatever meshes
/// share the surface.
///
/// gmsh 4.8's 3D mesher is not used here because its result depends on
/// heap addresses (a different mesh in every process, and for every
/// repetition in one process); TetGen's depends only on its input.
/// @throws SelfIntersection if the surface intersects itself (checked
/// first: TetGen 1.5 can crash on its way out of that error)
/// @throws std::runtime_error if TetGen fails
CoreFill fill_closed_surface(const std::vector<double>& x,
                             const std::vector<std::int64_t>& triangles,
                             double size, const SizeField& size_field = {});
} // namespace anxfsi::meshing
