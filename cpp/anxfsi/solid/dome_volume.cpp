// The dome's patch, its loop and the cone-closed volume.
#include "anxfsi/solid/dome_volume.h"
#include "anxfsi/core/geometry_nodes.h"
#include "anxfsi/core/mpi.h"
#include "anxfsi/core/tet_geometry.h"
#include <algorithm>
#include <dolfinx/common/IndexMap.h>
#include <dolfinx/mesh/utils.h>
#include <map>
#include <mpi.h>
#include <stdexcept>

namespace anxfsi::solid
{
namespace
{
using Edge = std::pair<std::int64_t, std::int64_t>; // global vertices, sorted

Edge make_edge(std::int64_t a, std::int64_t b)
{
  return a < b ? Edge{a, b} : Edge{b, a};
}

/// The edges of `mine` (this rank's list, no repeats) that no other rank
/// lists.
std::vector<Edge> on_one_rank(MPI_Comm comm, const std::vector<Edge>& mine)
{
  std::vector<std::int64_t> flat;
  for (const Edge& e : mine)
    flat.insert(flat.end(), {e.first, e.second});
  const std::vector<std::int64_t> all = all_gather(comm, flat);
  std::map<Edge, int> seen;
  for (std::size_t i = 0; i + 1 < all.size(); i += 2)
    ++seen[{all[i], all[i + 1]}];
  std::vector<Edge> once;
  for (const Edge& e : mine)
    if (seen.at(e) == 1)
      once.push_back(e);
  return once;
}

/// The global vertex index of each geometry node.
std::vector<std::int64_t>
global_vertex_of_nodes(const dolfinx::mesh::Mesh& mesh)
{
  auto cell_vertex = mesh.topology().connectivity(3, 0);
  const std::vector<std::int32_t> node_vertex = at_geometry_nodes(
      mesh, [&](std::int32_t c) { return cell_vertex->links(c); });
  std::vector<std::int64_t> global_vertex(node_vertex.size());
  mesh.topology().index_map(0)->local_to_global(node_vertex, global_vertex);
  return global_vertex;
}

/// The owned Γ_FSI facets whose (single) cell has the tag `patch_tag`.
std::vector<std::int32_t> patch_facets(const TaggedMesh& m,
                                       std::int32_t patch_tag)
{
  const auto& topology = m.mesh->topology();
  auto facet_cell = topology.connectivity(2, 3);
  std::vector<std::int32_t> cell_tag(topology.index_map(3)->size_local() +
                                         topology.index_map(3)->num_ghosts(),
                                     -1);
  if (m.cell_tags)
    for (std::size_t k = 0; k < m.cell_tags->indices().size(); ++k)
      cell_tag[m.cell_tags->indices()[k]] = m.cell_tags->values()[k];
  std::vector<std::int32_t> facets;
  for (std::int32_t f : owned_facets(m, tags::fsi))
    if (cell_tag[facet_cell->links(f)[0]] == patch_tag)
      facets.push_back(f);
  return facets;
}

/// The patch edges by their global vertices, each with the node pairs of
/// the (one or two) triangles of this rank that have it.
using PatchEdges = std::map<Edge, std::vector<std::int32_t>>;

/// The loop edges' node pairs: the edges of one patch facet. An edge of
/// two of this rank's facets is inside the patch; one of a single facet
/// is on the loop unless another rank holds its other facet. Collective.
std::vector<std::int32_t> loop_edges(MPI_Comm comm, const PatchEdges& edges)
{
  std::vector<Edge> single;
  for (const auto& [e, pairs] : edges)
  {
    if (pairs.size() > 4)
      throw std::runtime_error("DomeVolume: the Γ_FSI patch is not a manifold "
                               "surface (an edge of three facets)");
    if (pairs.size() == 2)
      single.push_back(e);
  }
  std::vector<std::int32_t> loop;
  for (const Edge& e : on_one_rank(comm, single))
    loop.insert(loop.end(), edges.at(e).begin(), edges.at(e).end());
  return loop;
}

/// The patch's triangles (3 geometry nodes each), oriented out of the
/// lumen: the normal (b - a) x (d - a) points into the facet's wall cell;
/// and its edges.
struct OrientedPatch
{
  std::vector<std::int32_t> triangles;
  PatchEdges edges;
};

OrientedPatch orient_triangles(const dolfinx::mesh::Mesh& mesh,
                               const std::vector<std::int32_t>& facets,
                               const std::vector<std::int64_t>& global_vertex)
{
  auto facet_cell = mesh.topology().connectivity(2, 3);
  const std::vector<std::int32_t> facet_nodes =
      dolfinx::mesh::entities_to_geometry(mesh, 2, facets, false);
  std::span<const double> x = mesh.geometry().x();
  OrientedPatch patch;
  for (std::size_t f = 0; f < facets.size(); ++f)
  {
    std::array<std::int32_t, 3> n{facet_nodes[3 * f], facet_nodes[3 * f + 1],
                                  facet_nodes[3 * f + 2]};
    const geometry::Point inside =
        cell_centroid(mesh, facet_cell->links(facets[f])[0]);
    if (geometry::signed_volume({inside, node_point(x, n[0]),
                                 node_point(x, n[1]), node_point(x, n[2])}) > 0)
      std::swap(n[1], n[2]); // the normal pointed away
    patch.triangles.insert(patch.triangles.end(), n.begin(), n.end());
    for (int i = 0; i < 3; ++i)
    {
      const std::int32_t p = n[i], q = n[(i + 1) % 3];
      auto& pairs = patch.edges[make_edge(global_vertex[p], global_vertex[q])];
      pairs.insert(pairs.end(), {p, q});
    }
  }
  return patch;
}

/// The area of `triangles` (3 geometry nodes each) over all ranks.
/// Collective.
double patch_area(const dolfinx::mesh::Mesh& mesh,
                  const std::vector<std::int32_t>& triangles)
{
  std::span<const double> x = mesh.geometry().x();
  double area = 0;
  for (std::size_t t = 0; t < triangles.size(); t += 3)
    area += geometry::triangle_area(node_point(x, triangles[t]),
                                    node_point(x, triangles[t + 1]),
                                    node_point(x, triangles[t + 2]));
  double total = 0;
  MPI_Allreduce(&area, &total, 1, MPI_DOUBLE, MPI_SUM, mesh.comm());
  return total;
}
} // namespace

DomeVolume::DomeVolume(
    const TaggedMesh& m,
    std::shared_ptr<const dolfinx::fem::FunctionSpace> vertex_space,
    std::int32_t patch_tag)
    : _space(std::move(vertex_space)), _mesh(m.mesh)
{
  dolfinx::mesh::Mesh& mesh = *m.mesh;
  if (_space->mesh() != m.mesh || _space->dofmap()->index_map_bs() != 3 ||
      _space->element()->space_dimension() != 12)
    throw std::runtime_error("DomeVolume: the displacement space must be the "
                             "P1 vector space of the solid mesh");
  mesh.topology_mutable().create_connectivity(2, 3);
  const auto& u_dofmap = *_space->dofmap();
  _node_dof = at_geometry_nodes(mesh, [&](std::int32_t c)
                                { return u_dofmap.cell_dofs(c); });
  const std::vector<std::int32_t> facets = patch_facets(m, patch_tag);
  OrientedPatch patch =
      orient_triangles(mesh, facets, global_vertex_of_nodes(mesh));
  _triangles = std::move(patch.triangles);
  _loop_edges = loop_edges(mesh.comm(), patch.edges);

  const std::int64_t counts[2] = {
      static_cast<std::int64_t>(facets.size()),
      static_cast<std::int64_t>(_loop_edges.size() / 2)};
  std::int64_t totals[2] = {0, 0};
  MPI_Allreduce(counts, totals, 2, MPI_INT64_T, MPI_SUM, mesh.comm());
  _num_facets = totals[0];
  _num_loop_edges = totals[1];
  dolfinx::fem::Function<double> zero(_space);
  _reference_volume = volume(zero);
  _reference_area = patch_area(mesh, _triangles);
}

double DomeVolume::linearised_change(
    const dolfinx::fem::Function<double>& u_field) const
{
  std::span<const double> u = u_field.x()->array();
  std::span<const double> x = _mesh->geometry().x();
  auto at = [&](std::int32_t node) {
    return Point{x[3 * node], x[3 * node + 1], x[3 * node + 2]};
  };
  double flux = 0;
  for (std::size_t t = 0; t < _triangles.size(); t += 3)
  {
    const Point a = at(_triangles[t]);
    const Point n = geometry::cross(geometry::sub(at(_triangles[t + 1]), a),
                                    geometry::sub(at(_triangles[t + 2]), a));
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k)
        flux += u[3 * _node_dof[_triangles[t + i]] + k] * n[k] / 6;
  }
  double total = 0;
  MPI_Allreduce(&flux, &total, 1, MPI_DOUBLE, MPI_SUM, _mesh->comm());
  return total;
}

DomeVolume::Point DomeVolume::position(std::int32_t node,
                                       std::span<const double> u) const
{
  std::span<const double> x = _mesh->geometry().x();
  const std::int32_t dof = _node_dof[node];
  return {x[3 * node] + u[3 * dof], x[3 * node + 1] + u[3 * dof + 1],
          x[3 * node + 2] + u[3 * dof + 2]};
}

std::vector<std::array<double, 3>> DomeVolume::loop_points() const
{
  std::span<const double> x = _mesh->geometry().x();
  std::vector<Point> points;
  for (std::int32_t node : _loop_edges)
    points.push_back({x[3 * node], x[3 * node + 1], x[3 * node + 2]});
  return points;
}

double DomeVolume::volume(const dolfinx::fem::Function<double>& u_field) const
{
  if (u_field.function_space() != _space)
    throw std::runtime_error("DomeVolume::volume: the displacement is not on "
                             "the space the patch was built with");
  std::span<const double> u = u_field.x()->array();
  MPI_Comm comm = _mesh->comm();

  // The loop centroid: sum of |e| midpoint(e), sum of |e|.
  double local[4] = {0, 0, 0, 0}, sums[4];
  for (std::size_t e = 0; e < _loop_edges.size(); e += 2)
  {
    const Point p = position(_loop_edges[e], u),
                q = position(_loop_edges[e + 1], u);
    const double length = geometry::norm(geometry::sub(q, p));
    for (int i = 0; i < 3; ++i)
      local[i] += length * (p[i] + q[i]) / 2;
    local[3] += length;
  }
  MPI_Allreduce(local, sums, 4, MPI_DOUBLE, MPI_SUM, comm);
  const Point c = sums[3] > 0 ? Point{sums[0] / sums[3], sums[1] / sums[3],
                                      sums[2] / sums[3]}
                              : Point{0, 0, 0};

  double v = 0;
  for (std::size_t t = 0; t < _triangles.size(); t += 3)
    v += geometry::signed_volume({c, position(_triangles[t], u),
                                  position(_triangles[t + 1], u),
                                  position(_triangles[t + 2], u)});
  double total = 0;
  MPI_Allreduce(&v, &total, 1, MPI_DOUBLE, MPI_SUM, comm);
  return total;
}
} // namespace anxfsi::solid
