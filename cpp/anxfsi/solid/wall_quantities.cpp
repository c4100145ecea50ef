// Assembly of the wall's scalar quantities.
#include "anxfsi/solid/wall_quantities.h"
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
  _nu = std::make_shared<fem::Constant<T>>(wall.parameters().poisson_ratio);
  _rho = std::make_shared<fem::Constant<T>>(wall.parameters().density);
  const std::map<std::string, std::shared_ptr<const fem::Function<T>>>
      coefficients{{"u", wall.displacement()},
                   {"velocity", wall.velocity()},
                   {"E", wall.youngs_modulus()}};
  const std::map<std::string, std::shared_ptr<const fem::Constant<T>>>
      constants{{"nu", _nu}, {"rho_s", _rho}};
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
    _strain_energy = make(form_solid_p2_functionals_strain_energy);
    _kinetic_energy = make(form_solid_p2_functionals_kinetic_energy);
  }
  else
  {
    _fsi_area = make(form_solid_functionals_fsi_area);
    _radial = make(form_solid_functionals_fsi_radial_displacement);
    _lumen_volume = make(form_solid_functionals_lumen_volume);
    _strain_energy = make(form_solid_functionals_strain_energy);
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
  return assemble(*_strain_energy);
}

double WallQuantities::kinetic_energy() const
{
  return assemble(*_kinetic_energy);
}

double WallQuantities::fsi_swept_volume(
    const std::function<bool(const std::array<double, 3>&)>& in_region) const
{
  const dolfinx::mesh::Mesh& mesh = *_wall.mesh().mesh;
  const auto& tags = *_wall.mesh().facet_tags;
  const std::int32_t num_owned_facets =
      mesh.topology().index_map(2)->size_local();
  std::vector<std::int32_t> facets;
  for (std::size_t k = 0; k < tags.indices().size(); ++k)
    if (tags.values()[k] == tags::fsi && tags.indices()[k] < num_owned_facets)
      facets.push_back(tags.indices()[k]);

  // Geometry node -> vertex displacement dof: both follow the cell's
  // vertex order. (A P2 wall's facets are swept as straight triangles
  // through their vertices.)
  const auto& x_dofmap = mesh.geometry().dofmap();
  const auto& u_dofmap = *_wall.vertex_space()->dofmap();
  std::vector<std::int32_t> node_dof(mesh.geometry().x().size() / 3, -1);
  for (std::int32_t c = 0; c < x_dofmap.num_nodes(); ++c)
  {
    auto nodes = x_dofmap.links(c);
    auto dofs = u_dofmap.cell_dofs(c);
    for (std::size_t i = 0; i < nodes.size(); ++i)
      node_dof[nodes[i]] = dofs[i];
  }
  auto facet_cell = mesh.topology().connectivity(2, 3);
  if (!facet_cell)
    throw std::runtime_error("fsi_swept_volume: facet-cell connectivity "
                             "missing");
  // Three geometry nodes per facet, row-major.
  const std::vector<std::int32_t> facet_nodes =
      dolfinx::mesh::entities_to_geometry(mesh, 2, facets, false);
  std::span<const double> x = mesh.geometry().x();
  std::span<const T> u = _wall.vertex_displacement()->x()->array();
  using Vec3 = std::array<double, 3>;
  auto at = [&](std::int32_t node, double s)
  {
    const std::int32_t dof = node_dof[node];
    return Vec3{x[3 * node] + s * u[3 * dof],
                x[3 * node + 1] + s * u[3 * dof + 1],
                x[3 * node + 2] + s * u[3 * dof + 2]};
  };
  auto area_vector = [&](const std::int32_t* n, double s)
  {
    const Vec3 a = at(n[0], s), b = at(n[1], s), c = at(n[2], s);
    const Vec3 e1{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const Vec3 e2{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    return Vec3{0.5 * (e1[1] * e2[2] - e1[2] * e2[1]),
                0.5 * (e1[2] * e2[0] - e1[0] * e2[2]),
                0.5 * (e1[0] * e2[1] - e1[1] * e2[0])};
  };
  double local = 0;
  for (std::size_t f = 0; f < facets.size(); ++f)
  {
    const std::int32_t* n = &facet_nodes[3 * f];
    const Vec3 X0 = at(n[0], 0), X1 = at(n[1], 0), X2 = at(n[2], 0);
    const Vec3 centroid{(X0[0] + X1[0] + X2[0]) / 3,
                        (X0[1] + X1[1] + X2[1]) / 3,
                        (X0[2] + X1[2] + X2[2]) / 3};
    if (in_region && !in_region(centroid))
      continue;
    // Orientation: out of the lumen = into the solid cell of the facet.
    const std::int32_t cell = facet_cell->links(facets[f])[0];
    Vec3 inside{0, 0, 0};
    for (std::int32_t node : x_dofmap.links(cell))
      for (int i = 0; i < 3; ++i)
        inside[i] += x[3 * node + i] / 4;
    const Vec3 N0 = area_vector(n, 0);
    const double side = N0[0] * (inside[0] - centroid[0]) +
                        N0[1] * (inside[1] - centroid[1]) +
                        N0[2] * (inside[2] - centroid[2]);
    const double sign = side > 0 ? 1.0 : -1.0;
    const Vec3 Nh = area_vector(n, 0.5), N1 = area_vector(n, 1);
    for (int i = 0; i < 3; ++i)
    {
      const double mean_u =
          (u[3 * node_dof[n[0]] + i] + u[3 * node_dof[n[1]] + i] +
           u[3 * node_dof[n[2]] + i]) /
          3;
      local += sign * mean_u * (N0[i] + 4 * Nh[i] + N1[i]) / 6;
    }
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
