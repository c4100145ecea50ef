// A 1 mm cube of tetrahedra tagged as artery wall, with every boundary facet
// tagged exterior: the small domain of the solid's unit tests.
#pragma once

#include "anxfsi/core/tagged_mesh.h"
#include "anxfsi/core/tags.h"
#include <dolfinx/mesh/generation.h>
#include <dolfinx/mesh/utils.h>
#include <numeric>

namespace anxfsi
{
inline TaggedMesh artery_box(MPI_Comm comm, std::size_t n)
{
  auto mesh = std::make_shared<dolfinx::mesh::Mesh>(
      dolfinx::mesh::create_box(comm, {{{0.0, 0.0, 0.0}, {1e-3, 1e-3, 1e-3}}},
                                {n, n, n}, dolfinx::mesh::CellType::tetrahedron,
                                dolfinx::mesh::GhostMode::shared_facet));
  const int num_cells = mesh->topology().index_map(3)->size_local() +
                        mesh->topology().index_map(3)->num_ghosts();
  std::vector<std::int32_t> cells(num_cells);
  std::iota(cells.begin(), cells.end(), 0);
  std::vector<std::int32_t> cell_values(num_cells, tags::artery);
  mesh->topology_mutable().create_connectivity(2, 3);
  std::vector<std::int32_t> facets =
      dolfinx::mesh::exterior_facet_indices(mesh->topology());
  std::vector<std::int32_t> facet_values(facets.size(), tags::exterior);
  auto cell_tags = std::make_shared<dolfinx::mesh::MeshTags<std::int32_t>>(
      mesh, 3, cells, cell_values);
  auto facet_tags = std::make_shared<dolfinx::mesh::MeshTags<std::int32_t>>(
      mesh, 2, facets, facet_values);
  return {mesh, cell_tags, facet_tags};
}
} // namespace anxfsi
