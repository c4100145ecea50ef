// Distributing a serial TetMesh into a DOLFINx mesh with tags.
#include "anxfsi/core/tagged_mesh.h"
#include <dolfinx/common/IndexMap.h>
#include <dolfinx/fem/CoordinateElement.h>
#include <dolfinx/graph/AdjacencyList.h>
#include <dolfinx/io/xdmf_utils.h>
#include <dolfinx/mesh/cell_types.h>

namespace anxfsi
{
namespace
{
/// Uniform-degree adjacency list (`width` entries per row).
template <typename T>
dolfinx::graph::AdjacencyList<T> rows_of(std::vector<T> data, int width)
{
  std::vector<std::int32_t> offsets(data.size() / width + 1);
  for (std::size_t i = 0; i < offsets.size(); ++i)
    offsets[i] = static_cast<std::int32_t>(i * width);
  return dolfinx::graph::AdjacencyList<T>(std::move(data), std::move(offsets));
}
} // namespace

std::vector<std::int32_t> owned_facets(const TaggedMesh& m,
                                       std::int32_t facet_tag)
{
  std::vector<std::int32_t> facets;
  if (!m.facet_tags)
    return facets;
  const std::int32_t num_owned = m.mesh->topology().index_map(2)->size_local();
  auto indices = m.facet_tags->indices();
  auto values = m.facet_tags->values();
  for (std::size_t k = 0; k < indices.size(); ++k)
    if (values[k] == facet_tag && indices[k] < num_owned)
      facets.push_back(indices[k]);
  return facets;
}

std::shared_ptr<dolfinx::mesh::MeshTags<std::int32_t>>
make_tags(const std::shared_ptr<dolfinx::mesh::Mesh>& mesh, int dim,
          std::span<const std::int64_t> entities,
          std::span<const std::int32_t> values)
{
  mesh->topology_mutable().create_entities(dim);
  mesh->topology_mutable().create_connectivity(dim, 0);
  auto [local_entities, local_values] =
      dolfinx::io::xdmf_utils::distribute_entity_data(*mesh, dim, entities,
                                                      values);
  const int width =
      dolfinx::mesh::num_cell_vertices(dolfinx::mesh::cell_entity_type(
          dolfinx::mesh::CellType::tetrahedron, dim, 0));
  return std::make_shared<dolfinx::mesh::MeshTags<std::int32_t>>(
      dolfinx::mesh::create_meshtags(
          mesh, dim, rows_of(std::move(local_entities), width),
          std::span<const std::int32_t>(local_values)));
}

TaggedMesh distribute(MPI_Comm comm, const TetMesh& on_root,
                      double length_scale)
{
  dolfinx::fem::CoordinateElement cmap(dolfinx::mesh::CellType::tetrahedron, 1);
  std::vector<double> x(on_root.x);
  for (double& xi : x)
    xi *= length_scale;
  auto mesh = std::make_shared<dolfinx::mesh::Mesh>(dolfinx::mesh::create_mesh(
      comm, rows_of(on_root.cells, 4), cmap, x, {x.size() / 3, 3},
      dolfinx::mesh::GhostMode::shared_facet));

  TaggedMesh tagged{mesh, nullptr, nullptr};
  tagged.cell_tags = make_tags(mesh, 3, on_root.cells, on_root.cell_tags);
  tagged.facet_tags = make_tags(mesh, 2, on_root.facets, on_root.facet_tags);
  return tagged;
}
} // namespace anxfsi
