// Serial tetrahedral meshes as the mesh generators and file readers produce
// them, before they are distributed into DOLFINx meshes.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace anxfsi
{
/// A tetrahedral mesh held on one process: nodes, tagged cells and tagged
/// boundary triangles. Lengths are in the mesh's own unit (mm for the
/// generated benchmark family).
struct TetMesh
{
  std::vector<double> x;                ///< 3 coordinates per node
  std::vector<std::int64_t> cells;      ///< 4 node indices per tetrahedron
  std::vector<std::int32_t> cell_tags;  ///< one tag per cell (tags::Cell)
  std::vector<std::int64_t> facets;     ///< 3 node indices per tagged triangle
  std::vector<std::int32_t> facet_tags; ///< one tag per triangle (tags::Facet)

  std::int64_t num_nodes() const { return x.size() / 3; }
  std::int64_t num_cells() const { return cells.size() / 4; }
  std::int64_t num_facets() const { return facets.size() / 3; }
};

/// The fluid and solid meshes of one FSI domain. Both are numbered so that
/// their first `num_interface_nodes` nodes are the Γ_FSI nodes, in the same
/// order: node i < num_interface_nodes of the fluid is node i of the solid.
/// This is the interface map; it survives any later partitioning because
/// DOLFINx keeps each node's input index.
struct DomainMeshes
{
  TetMesh fluid;
  TetMesh solid; ///< empty for fluid-only geometries
  std::int64_t num_interface_nodes = 0;
  /// Free-form description written next to the mesh (family, level, sizes).
  std::map<std::string, std::string> metadata;
};

/// Split one mesh holding fluid and solid cells (tags::Cell) into the
/// interface-first pair above. Facets go to the meshes their tag bounds
/// (tags::is_fluid_facet / is_solid_facet); unused nodes are dropped.
/// @throws std::runtime_error if a facet's nodes are not all in the mesh it
/// is assigned to, or if Γ_FSI facets are present but no solid cells.
DomainMeshes split_fluid_solid(const TetMesh& whole);
} // namespace anxfsi
