// Measuring tagged facet discs and filling the parabolic inlet profile.
#include "anxfsi/fluid/parabolic_inlet.h"
#include "anxfsi/core/tet_geometry.h"
#include <cmath>
#include <dolfinx/fem/FunctionSpace.h>
#include <dolfinx/mesh/Mesh.h>
#include <dolfinx/mesh/utils.h>
#include <numbers>
#include <stdexcept>
#include <string>

namespace anxfsi::fluid
{
namespace
{
using Vec3 = geometry::Point;
using geometry::cross;
using geometry::dot;
using geometry::sub;
} // namespace

FacetDisc
measure_facet_disc(const dolfinx::mesh::MeshTags<std::int32_t>& facets,
                   std::int32_t tag)
{
  const dolfinx::mesh::Mesh& mesh = *facets.mesh();
  const int tdim = mesh.topology().dim();
  auto& topology = const_cast<dolfinx::mesh::Topology&>(mesh.topology());
  topology.create_connectivity(tdim - 1, tdim);
  auto f_to_c = topology.connectivity(tdim - 1, tdim);
  const std::int32_t num_owned = topology.index_map(tdim - 1)->size_local();

  // Owned facets only, so that a facet counts once over the ranks.
  std::vector<std::int32_t> tagged;
  for (std::int32_t f : facets.find(tag))
    if (f < num_owned)
      tagged.push_back(f);
  const auto facet_nodes =
      dolfinx::mesh::entities_to_geometry(mesh, tdim - 1, tagged, false);
  std::span<const double> x = mesh.geometry().x();
  const auto& x_dofmap = mesh.geometry().dofmap();
  auto point = [&](std::int32_t node) -> Vec3 {
    return {x[3 * node], x[3 * node + 1], x[3 * node + 2]};
  };

  // sums: area, area * centroid (3), area * outward normal (3)
  std::array<double, 7> sums{};
  for (std::size_t i = 0; i < tagged.size(); ++i)
  {
    const Vec3 p0 = point(facet_nodes[3 * i]),
               p1 = point(facet_nodes[3 * i + 1]),
               p2 = point(facet_nodes[3 * i + 2]);
    Vec3 n = cross(sub(p1, p0), sub(p2, p0)); // |n| = 2 area
    const Vec3 mid = {(p0[0] + p1[0] + p2[0]) / 3, (p0[1] + p1[1] + p2[1]) / 3,
                      (p0[2] + p1[2] + p2[2]) / 3};
    // Orient outwards: away from the centroid of the facet's only cell.
    const std::int32_t cell = f_to_c->links(tagged[i])[0];
    Vec3 cell_mid{};
    auto cell_nodes = x_dofmap.links(cell);
    for (std::int32_t node : cell_nodes)
      for (int c = 0; c < 3; ++c)
        cell_mid[c] += x[3 * node + c] / cell_nodes.size();
    const double sign = dot(n, sub(mid, cell_mid)) > 0 ? 0.5 : -0.5;
    const double area = 0.5 * std::sqrt(dot(n, n));
    sums[0] += area;
    for (int c = 0; c < 3; ++c)
    {
      sums[1 + c] += area * mid[c];
      sums[4 + c] += sign * n[c];
    }
  }
  MPI_Allreduce(MPI_IN_PLACE, sums.data(), sums.size(), MPI_DOUBLE, MPI_SUM,
                mesh.comm());
  if (sums[0] <= 0)
    throw std::runtime_error("measure_facet_disc: no facet tagged " +
                             std::to_string(tag));

  FacetDisc disc;
  disc.area = sums[0];
  const double norm =
      std::sqrt(sums[4] * sums[4] + sums[5] * sums[5] + sums[6] * sums[6]);
  for (int c = 0; c < 3; ++c)
  {
    disc.centre[c] = sums[1 + c] / sums[0];
    disc.normal[c] = sums[4 + c] / norm;
  }
  double radius = 0;
  for (std::size_t i = 0; i < tagged.size(); ++i)
    for (int v = 0; v < 3; ++v)
    {
      const Vec3 d = sub(point(facet_nodes[3 * i + v]), disc.centre);
      const double dn = dot(d, disc.normal);
      radius = std::max(radius, std::sqrt(std::max(dot(d, d) - dn * dn, 0.0)));
    }
  MPI_Allreduce(&radius, &disc.radius, 1, MPI_DOUBLE, MPI_MAX, mesh.comm());
  return disc;
}

ParabolicInlet::ParabolicInlet(
    const dolfinx::fem::FunctionSpace& V,
    const dolfinx::mesh::MeshTags<std::int32_t>& facets, std::int32_t tag)
    : _disc(measure_facet_disc(facets, tag))
{
  const auto x = V.tabulate_dof_coordinates(false);
  const double r = _disc.radius;
  const double peak = 2.0 / (std::numbers::pi * r * r); // V for Q = 1
  const std::size_t num_nodes = x.size() / 3;           // row-major (node, xyz)
  _unit.assign(3 * num_nodes, 0.0);
  for (std::size_t i = 0; i < num_nodes; ++i)
  {
    const Vec3 d = sub({x[3 * i], x[3 * i + 1], x[3 * i + 2]}, _disc.centre);
    const double dn = dot(d, _disc.normal);
    const double d2 = std::max(dot(d, d) - dn * dn, 0.0);
    const double shape = std::max(1.0 - d2 / (r * r), 0.0);
    for (int c = 0; c < 3; ++c)
      _unit[3 * i + c] = -peak * shape * _disc.normal[c];
  }
}

void ParabolicInlet::fill(double flow_rate,
                          dolfinx::fem::Function<PetscScalar>& g) const
{
  std::span<PetscScalar> values = g.x()->mutable_array();
  assert(values.size() == _unit.size());
  for (std::size_t i = 0; i < values.size(); ++i)
    values[i] = flow_rate * _unit[i];
}
} // namespace anxfsi::fluid
