// Counts, tagged measures and element quality of tetrahedral meshes.
#include "anxfsi/core/mesh_measures.h"
#include "anxfsi/core/mpi.h"
#include "anxfsi/core/tet_geometry.h"
#include <array>
#include <cmath>
#include <dolfinx/common/IndexMap.h>
#include <numbers>

namespace anxfsi
{
namespace
{
using geometry::Point;

/// Coordinates of the nodes of cell c.
std::array<Point, 4> cell_points(const dolfinx::mesh::Mesh& mesh,
                                 std::int32_t c)
{
  const auto& dofmap = mesh.geometry().dofmap();
  std::span<const double> x = mesh.geometry().x();
  auto nodes = dofmap.links(c);
  std::array<Point, 4> p;
  for (int i = 0; i < 4; ++i)
    p[i] = {x[3 * nodes[i]], x[3 * nodes[i] + 1], x[3 * nodes[i] + 2]};
  return p;
}

template <typename T>
void sum_maps(MPI_Comm comm, std::map<std::int32_t, T>& m, MPI_Datatype type)
{
  // Tags are few: gather all keys, then reduce a dense vector.
  std::vector<std::int32_t> keys;
  keys.reserve(m.size());
  for (auto& [k, v] : m)
    keys.push_back(k);
  std::vector<std::int32_t> all = all_gather(comm, keys);
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  std::vector<T> local(all.size(), T(0)), global(all.size());
  for (std::size_t i = 0; i < all.size(); ++i)
    if (auto it = m.find(all[i]); it != m.end())
      local[i] = it->second;
  MPI_Allreduce(local.data(), global.data(), all.size(), type, MPI_SUM, comm);
  m.clear();
  for (std::size_t i = 0; i < all.size(); ++i)
    m[all[i]] = global[i];
}
} // namespace

std::vector<double> signed_cell_volumes(const dolfinx::mesh::Mesh& mesh)
{
  const int tdim = mesh.topology().dim();
  auto map = mesh.topology().index_map(tdim);
  const std::int32_t n = map->size_local() + map->num_ghosts();
  std::vector<double> v(n);
  for (std::int32_t c = 0; c < n; ++c)
    v[c] = geometry::signed_volume(cell_points(mesh, c));
  return v;
}

ElementQuality element_quality(const dolfinx::mesh::Mesh& mesh)
{
  MPI_Comm comm = mesh.comm();
  auto map = mesh.topology().index_map(3);
  const std::int32_t n = map->size_local();
  ElementQuality q;
  q.min_volume = std::numeric_limits<double>::max();
  std::int64_t positive = 0, negative = 0;
  double shape_sum = 0;
  for (std::int32_t c = 0; c < n; ++c)
  {
    const geometry::TetShape shape = geometry::tet_shape(cell_points(mesh, c));
    (shape.volume > 0 ? positive : negative) += 1;
    q.min_volume = std::min(q.min_volume, std::abs(shape.volume));
    q.min_dihedral_deg = std::min(q.min_dihedral_deg, shape.min_dihedral_deg);
    q.max_dihedral_deg = std::max(q.max_dihedral_deg, shape.max_dihedral_deg);
    q.min_shape = std::min(q.min_shape, shape.mean_ratio);
    shape_sum += shape.mean_ratio;
  }
  std::int64_t counts[2] = {positive, negative}, total[2];
  MPI_Allreduce(counts, total, 2, MPI_INT64_T, MPI_SUM, comm);
  q.num_inverted = std::min(total[0], total[1]);
  double mins[3] = {q.min_dihedral_deg, q.min_shape, q.min_volume}, gmins[3];
  MPI_Allreduce(mins, gmins, 3, MPI_DOUBLE, MPI_MIN, comm);
  q.min_dihedral_deg = gmins[0];
  q.min_shape = gmins[1];
  q.min_volume = gmins[2];
  MPI_Allreduce(MPI_IN_PLACE, &q.max_dihedral_deg, 1, MPI_DOUBLE, MPI_MAX,
                comm);
  double sum = 0;
  MPI_Allreduce(&shape_sum, &sum, 1, MPI_DOUBLE, MPI_SUM, comm);
  q.mean_shape = sum / (total[0] + total[1]);
  return q;
}

MeshMeasures measure(const TaggedMesh& m)
{
  m.mesh->topology_mutable().create_entities(2);
  m.mesh->topology_mutable().create_connectivity(2, 0);
  m.mesh->topology_mutable().create_connectivity(2, 3);
  const dolfinx::mesh::Mesh& mesh = *m.mesh;
  MPI_Comm comm = mesh.comm();
  MeshMeasures r;
  auto cmap = mesh.topology().index_map(3);
  r.num_cells = cmap->size_global();
  r.num_vertices = mesh.topology().index_map(0)->size_global();

  std::vector<double> volume = signed_cell_volumes(mesh);
  const std::int32_t num_owned = cmap->size_local();
  double total = 0;
  for (std::int32_t c = 0; c < num_owned; ++c)
    total += std::abs(volume[c]);
  MPI_Allreduce(&total, &r.volume, 1, MPI_DOUBLE, MPI_SUM, comm);

  if (m.cell_tags)
  {
    auto cells = m.cell_tags->indices();
    auto values = m.cell_tags->values();
    for (std::size_t i = 0; i < cells.size(); ++i)
      if (cells[i] < num_owned)
      {
        r.cells_per_tag[values[i]] += 1;
        r.volume_per_tag[values[i]] += std::abs(volume[cells[i]]);
      }
  }
  if (m.facet_tags)
  {
    auto fmap = mesh.topology().index_map(2);
    auto f2v = mesh.topology().connectivity(2, 0);
    auto c2v = mesh.topology().connectivity(3, 0);
    auto f2c = mesh.topology().connectivity(2, 3);
    std::span<const double> x = mesh.geometry().x();
    const auto& dofmap = mesh.geometry().dofmap();
    auto facets = m.facet_tags->indices();
    auto values = m.facet_tags->values();
    for (std::size_t i = 0; i < facets.size(); ++i)
    {
      const std::int32_t f = facets[i];
      if (f >= fmap->size_local())
        continue;
      // Vertex -> geometry node through an attached cell (P1: same order).
      const std::int32_t c = f2c->links(f)[0];
      auto cv = c2v->links(c);
      auto nodes = dofmap.links(c);
      std::array<Point, 3> p;
      auto fv = f2v->links(f);
      for (int j = 0; j < 3; ++j)
      {
        auto pos = std::find(cv.begin(), cv.end(), fv[j]) - cv.begin();
        std::int32_t node = nodes[pos];
        p[j] = {x[3 * node], x[3 * node + 1], x[3 * node + 2]};
      }
      r.facets_per_tag[values[i]] += 1;
      r.area_per_tag[values[i]] += geometry::triangle_area(p[0], p[1], p[2]);
    }
  }
  sum_maps(comm, r.cells_per_tag, MPI_INT64_T);
  sum_maps(comm, r.volume_per_tag, MPI_DOUBLE);
  sum_maps(comm, r.facets_per_tag, MPI_INT64_T);
  sum_maps(comm, r.area_per_tag, MPI_DOUBLE);
  r.quality = element_quality(mesh);
  return r;
}
} // namespace anxfsi
