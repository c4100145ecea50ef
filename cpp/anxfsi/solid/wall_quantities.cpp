// Assembly of the wall's scalar quantities.
#include "anxfsi/solid/wall_quantities.h"
#include "anxfsi/core/geometry_nodes.h"
#include "anxfsi/core/tags.h"
#include "solid_functionals.h"
#include "solid_p2_functionals.h"
#include <cmath>
#include <dolfinx/fem/assembler.h>
#include <dolfinx/fem/utils.h>
#include <dolfinx/mesh/utils.h>

namespace anxfsi::solid
{
namespace fem = dolfinx::fem;
using T = PetscScalar;

WallQuantities::WallQuantities(const Hyperelasticity& wall) : _wall(wall)
{
  _rho = std::make_shared<fem::Constant<T>>(wall.parameters().density);
  const std::map<std::string, std::shared_ptr<const fem::Function<T>>>
      coefficients{{"u", wall.displacement()}, {"velocity", wall.velocity()}};
  const std::map<std::string, std::shared_ptr<const fem::Constant<T>>>
      constants{{"rho_s", _rho}};
  const std::map<fem::IntegralType, const dolfinx::mesh::MeshTags<int>*>
      subdomains{
          {fem::IntegralType::exterior_facet, wall.mesh().facet_tags.get()}};
  auto make = [&](ufcx_form* form)
  {
    // A functional uses only some coefficients/constants: pass those.
    std::map<std::string, std::shared_ptr<const fem::Function<T>>> used_c;
    for (const std::string& name : fem::get_coefficient_names(*form))
      used_c[name] = coefficients.at(name);
    std::map<std::string, std::shared_ptr<const fem::Constant<T>>> used_k;
    for (const std::string& name : fem::get_constant_names(*form))
      used_k[name] = constants.at(name);
    return std::make_shared<fem::Form<T>>(fem::create_form<T>(
        *form, {}, used_c, used_k, subdomains, wall.mesh().mesh));
  };
  if (wall.displacement_degree() == 2)
  {
    _fsi_area = make(form_solid_p2_functionals_fsi_area);
    _radial = make(form_solid_p2_functionals_fsi_radial_displacement);
    _lumen_volume = make(form_solid_p2_functionals_lumen_volume);
    _kinetic_energy = make(form_solid_p2_functionals_kinetic_energy);
  }
  else
  {
    _fsi_area = make(form_solid_functionals_fsi_area);
    _radial = make(form_solid_functionals_fsi_radial_displacement);
    _lumen_volume = make(form_solid_functionals_lumen_volume);
    _kinetic_energy = make(form_solid_functionals_kinetic_energy);
  }
}

double WallQuantities::assemble(const fem::Form<T>& form) const
{
  double local = fem::assemble_scalar(form);
  double global = 0;
  MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_SUM,
                _wall.mesh().mesh->comm());
  return global;
}

double WallQuantities::fsi_area() const { return assemble(*_fsi_area); }

double WallQuantities::mean_radial_displacement() const
{
  return assemble(*_radial) / fsi_area();
}

double WallQuantities::lumen_volume() const { return assemble(*_lumen_volume); }

double WallQuantities::strain_energy() const
{
  return assemble(*_wall.strain_energy_form());
}

double WallQuantities::kinetic_energy() const
{
  return assemble(*_kinetic_energy);
}

namespace
{
using geometry::Point;

/// Half the cross product of a triangle's edges: its area vector.
Point area_vector(const std::array<Point, 3>& p)
{
  const Point n =
      geometry::cross(geometry::sub(p[1], p[0]), geometry::sub(p[2], p[0]));
  return {0.5 * n[0], 0.5 * n[1], 0.5 * n[2]};
}

/// Adds to `volume` `sign` times the volume a triangle sweeps as its
/// nodes move straight from `X` by `d`, positive along the area vector of
/// X: Simpson in the path parameter s, the area vector of X + s d being
/// quadratic in s. (Added term by term: the sum's rounding is that of the
/// whole patch's loop.)
void add_swept_volume(const std::array<Point, 3>& X,
                      const std::array<Point, 3>& d, double sign,
                      double& volume)
{
  auto moved = [&](double s)
  {
    std::array<Point, 3> p;
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < 3; ++i)
        p[k][i] = X[k][i] + s * d[k][i];
    return p;
  };
  const Point N0 = area_vector(moved(0)), Nh = area_vector(moved(0.5)),
              N1 = area_vector(moved(1));
  for (int i = 0; i < 3; ++i)
  {
    const double mean_d = (d[0][i] + d[1][i] + d[2][i]) / 3;
    volume += sign * mean_d * (N0[i] + 4 * Nh[i] + N1[i]) / 6;
  }
}
} // namespace

double WallQuantities::fsi_swept_volume(
    const std::function<bool(const std::array<double, 3>&)>& in_region) const
{
  const dolfinx::mesh::Mesh& mesh = *_wall.mesh().mesh;
  const std::vector<std::int32_t> facets =
      owned_facets(_wall.mesh(), tags::fsi);
  // A P2 wall's facets are swept as straight triangles through their
  // vertices.
  const auto& u_dofmap = *_wall.vertex_space()->dofmap();
  const std::vector<std::int32_t> node_dof = at_geometry_nodes(
      mesh, [&](std::int32_t c) { return u_dofmap.cell_dofs(c); });
  auto facet_cell = mesh.topology().connectivity(2, 3);
  if (!facet_cell)
    throw std::runtime_error("fsi_swept_volume: facet-cell connectivity "
                             "missing");
  // Three geometry nodes per facet, row-major.
  const std::vector<std::int32_t> facet_nodes =
      dolfinx::mesh::entities_to_geometry(mesh, 2, facets, false);
  std::span<const double> x = mesh.geometry().x();
  std::span<const T> u = _wall.vertex_displacement()->x()->array();
  double local = 0;
  for (std::size_t f = 0; f < facets.size(); ++f)
  {
    std::array<Point, 3> X, d;
    for (int k = 0; k < 3; ++k)
    {
      const std::int32_t node = facet_nodes[3 * f + k];
      X[k] = node_point(x, node);
      d[k] = node_point(u, node_dof[node]);
    }
    const Point centroid{(X[0][0] + X[1][0] + X[2][0]) / 3,
                         (X[0][1] + X[1][1] + X[2][1]) / 3,
                         (X[0][2] + X[1][2] + X[2][2]) / 3};
    if (in_region && !in_region(centroid))
      continue;
    // Out of the lumen: into the solid cell of the facet.
    const Point inside = cell_centroid(mesh, facet_cell->links(facets[f])[0]);
    const double side =
        geometry::dot(area_vector(X), geometry::sub(inside, centroid));
    add_swept_volume(X, d, side > 0 ? 1.0 : -1.0, local);
  }
  double global = 0;
  MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_SUM, mesh.comm());
  return global;
}

double WallQuantities::max_displacement() const
{
  std::span<const T> u = _wall.displacement()->x()->array();
  double local = 0;
  for (std::size_t i = 0; i + 2 < u.size(); i += 3)
    local = std::max(local, std::sqrt(u[i] * u[i] + u[i + 1] * u[i + 1] +
                                      u[i + 2] * u[i + 2]));
  double global = 0;
  MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_MAX,
                _wall.mesh().mesh->comm());
  return global;
}
} // namespace anxfsi::solid
