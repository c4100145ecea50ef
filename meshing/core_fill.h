// Tetrahedral fill of a closed triangulated surface, reproducible bit for
// bit: the isotropic core of the layered meshes.
#pragma once

#include <cstdint>
#include <functional>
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
/// @throws std::runtime_error if TetGen fails (e.g. the surface
/// self-intersects)
CoreFill fill_closed_surface(const std::vector<double>& x,
                             const std::vector<std::int64_t>& triangles,
                             double size, const SizeField& size_field = {});
} // namespace anxfsi::meshing
