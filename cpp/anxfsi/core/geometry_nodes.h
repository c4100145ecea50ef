// Per-node views of an affine tetrahedral mesh: what its cells say about
// each geometry node, and cell centroids.
#pragma once

#include "anxfsi/core/tet_geometry.h"
#include <cstdint>
#include <dolfinx/mesh/Mesh.h>
#include <vector>

namespace anxfsi
{
/// For each geometry node, the entry at the node's place in
/// `cell_entries(c)` of a cell c holding it (-1 for a node of no cell).
/// On affine tetrahedra a cell's geometry nodes, vertices and P1 dofs all
/// follow its vertex order, so `cell_entries` may be the cell's vertices or
/// its P1 dofs.
template <typename CellEntries>
std::vector<std::int32_t> at_geometry_nodes(const dolfinx::mesh::Mesh& mesh,
                                            CellEntries cell_entries)
{
  const auto& x_dofmap = mesh.geometry().dofmap();
  std::vector<std::int32_t> entry(mesh.geometry().x().size() / 3, -1);
  for (std::int32_t c = 0; c < x_dofmap.num_nodes(); ++c)
  {
    auto nodes = x_dofmap.links(c);
    auto entries = cell_entries(c);
    for (std::size_t i = 0; i < nodes.size(); ++i)
      entry[nodes[i]] = entries[i];
  }
  return entry;
}

/// The mean of the four nodes of the affine tetrahedron `cell`.
inline geometry::Point cell_centroid(const dolfinx::mesh::Mesh& mesh,
                                     std::int32_t cell)
{
  std::span<const double> x = mesh.geometry().x();
  geometry::Point centroid{0, 0, 0};
  for (std::int32_t node : mesh.geometry().dofmap().links(cell))
    for (int i = 0; i < 3; ++i)
      centroid[i] += x[3 * node + i] / 4;
  return centroid;
}

/// The coordinates of geometry node `node`.
inline geometry::Point node_point(std::span<const double> x, std::int32_t node)
{
  return {x[3 * node], x[3 * node + 1], x[3 * node + 2]};
}
} // namespace anxfsi
