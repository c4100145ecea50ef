// Node-to-surface distance by gathering the (small) tagged surface on every
// rank and searching it with a bounding-box tree.
#include "anxfsi/motion/interface_distance.h"
#include "anxfsi/core/mpi.h"
#include <algorithm>
#include <cmath>
#include <dolfinx/common/IndexMap.h>
#include <dolfinx/fem/CoordinateElement.h>
#include <dolfinx/geometry/BoundingBoxTree.h>
#include <dolfinx/geometry/utils.h>
#include <dolfinx/graph/AdjacencyList.h>
#include <dolfinx/mesh/Mesh.h>
#include <dolfinx/mesh/cell_types.h>
#include <dolfinx/mesh/utils.h>
#include <numeric>
#include <stdexcept>
#include <string>

namespace anxfsi::motion
{
namespace
{
/// The owned triangles tagged `facet_tag`: 3 node input indices and 9
/// coordinates each.
struct SurfaceTriangles
{
  std::vector<std::int64_t> nodes;
  std::vector<double> x;
};

SurfaceTriangles owned_tagged_triangles(const TaggedMesh& m,
                                        std::int32_t facet_tag)
{
  dolfinx::mesh::Mesh& mesh = *m.mesh;
  mesh.topology_mutable().create_connectivity(2, 0);
  mesh.topology_mutable().create_connectivity(2, 3);
  mesh.topology_mutable().create_connectivity(3, 0);
  const auto& topology = mesh.topology();
  const std::int32_t num_owned_facets = topology.index_map(2)->size_local();
  auto f2v = topology.connectivity(2, 0);
  auto f2c = topology.connectivity(2, 3);
  auto c2v = topology.connectivity(3, 0);
  const auto& dofmap = mesh.geometry().dofmap();
  std::span<const double> x = mesh.geometry().x();
  const std::vector<std::int64_t>& input =
      mesh.geometry().input_global_indices();

  SurfaceTriangles s;
  auto facets = m.facet_tags->indices();
  auto values = m.facet_tags->values();
  for (std::size_t i = 0; i < facets.size(); ++i)
  {
    const std::int32_t f = facets[i];
    // Owned only, so that each triangle is gathered once.
    if (values[i] != facet_tag || f >= num_owned_facets)
      continue;
    // P1 geometry: the cell's geometry nodes follow its vertex order.
    const std::int32_t c = f2c->links(f)[0];
    auto cv = c2v->links(c);
    auto cell_nodes = dofmap.links(c);
    for (std::int32_t v : f2v->links(f))
    {
      const auto pos = std::find(cv.begin(), cv.end(), v) - cv.begin();
      const std::int32_t node = cell_nodes[pos];
      s.nodes.push_back(input[node]);
      s.x.insert(s.x.end(), x.begin() + 3 * node, x.begin() + 3 * node + 3);
    }
  }
  return s;
}

} // namespace

std::vector<double> distance_to_tagged_facets(const TaggedMesh& m,
                                              std::int32_t facet_tag)
{
  if (!m.mesh || !m.facet_tags)
    throw std::runtime_error("distance_to_tagged_facets: the mesh needs "
                             "facet tags");
  MPI_Comm comm = m.mesh->comm();
  const SurfaceTriangles local = owned_tagged_triangles(m, facet_tag);
  const std::vector<std::int64_t> ids = all_gather(comm, local.nodes);
  const std::vector<double> coords = all_gather(comm, local.x);
  if (ids.empty())
    throw std::runtime_error("distance_to_tagged_facets: no facet is tagged " +
                             std::to_string(facet_tag));

  // Serial surface mesh with shared nodes (each node is in ~6 triangles).
  std::vector<std::int64_t> unique_ids(ids);
  std::sort(unique_ids.begin(), unique_ids.end());
  unique_ids.erase(std::unique(unique_ids.begin(), unique_ids.end()),
                   unique_ids.end());
  std::vector<double> surface_x(3 * unique_ids.size());
  std::vector<std::int64_t> triangles(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i)
  {
    const std::int64_t node =
        std::lower_bound(unique_ids.begin(), unique_ids.end(), ids[i]) -
        unique_ids.begin();
    triangles[i] = node;
    std::copy_n(coords.begin() + 3 * i, 3, surface_x.begin() + 3 * node);
  }
  std::vector<std::int32_t> offsets(triangles.size() / 3 + 1);
  for (std::size_t i = 0; i < offsets.size(); ++i)
    offsets[i] = static_cast<std::int32_t>(3 * i);
  const dolfinx::graph::AdjacencyList<std::int64_t> cells(std::move(triangles),
                                                          std::move(offsets));
  const dolfinx::fem::CoordinateElement cmap(dolfinx::mesh::CellType::triangle,
                                             1);
  const dolfinx::mesh::Mesh surface = dolfinx::mesh::create_mesh(
      MPI_COMM_SELF, cells, cmap, surface_x, {unique_ids.size(), 3},
      dolfinx::mesh::GhostMode::none);

  const std::int32_t num_triangles =
      surface.topology().index_map(2)->size_local();
  std::vector<std::int32_t> all_triangles(num_triangles);
  std::iota(all_triangles.begin(), all_triangles.end(), 0);
  const dolfinx::geometry::BoundingBoxTree tree(surface, 2, all_triangles);
  const dolfinx::geometry::BoundingBoxTree midpoints =
      dolfinx::geometry::create_midpoint_tree(surface, 2, all_triangles);

  std::span<const double> points = m.mesh->geometry().x();
  const std::vector<std::int32_t> closest =
      dolfinx::geometry::compute_closest_entity(tree, midpoints, surface,
                                                points);
  std::vector<double> d =
      dolfinx::geometry::squared_distance(surface, 2, closest, points);
  for (double& di : d)
    di = std::sqrt(di);
  return d;
}
} // namespace anxfsi::motion
