// A thick spherical shell (or its octant x, y, z >= 0) meshed with gmsh
// OpenCASCADE: the verification geometry of the wall solver.
#pragma once

#include "anxfsi/core/tags.h"
#include "anxfsi/core/tet_mesh.h"
#include "meshing/gmsh_model.h"

namespace anxfsi::meshing
{
/// Geometry and mesh size of a spherical shell centred at the origin, in
/// the mesh's unit (mm for the benchmark values below).
struct SphericalShellOptions
{
  double inner_radius = 2.2; ///< lumen radius
  double thickness = 0.2;    ///< wall thickness
  double mesh_size = 0.1;    ///< target edge length (uniform)
  /// Only the octant x, y, z >= 0; its three plane faces are left untagged
  /// (symmetry planes through the origin, constrained by the solver).
  bool octant = true;
  std::int32_t cell_tag = tags::aneurysm; ///< tag of every cell
  GmshOptions gmsh;
};

/// Mesh the shell. Cells carry `cell_tag`; the inner sphere is tagged
/// tags::fsi, the outer tags::exterior.
/// @throws std::runtime_error on non-positive sizes or if gmsh fails
TetMesh spherical_shell(const SphericalShellOptions& options);
} // namespace anxfsi::meshing
