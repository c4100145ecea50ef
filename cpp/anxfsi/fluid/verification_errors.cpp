// Error norms via the functionals of forms/fluid_error.py.
#include "anxfsi/fluid/verification_errors.h"
#include "fluid_error.h"
#include <cmath>
#include <dolfinx/fem/assembler.h>
#include <dolfinx/fem/utils.h>
#include <dolfinx/mesh/Mesh.h>
#include <xtensor/xview.hpp>

namespace anxfsi::fluid
{
namespace
{
double sum_over_ranks(double local, MPI_Comm comm)
{
  double global = 0;
  MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_SUM, comm);
  return global;
}

/// A non-owning pointer for the form's coefficient map.
std::shared_ptr<const dolfinx::fem::Function<PetscScalar>>
borrow(const dolfinx::fem::Function<PetscScalar>& f)
{
  return {&f, [](const dolfinx::fem::Function<PetscScalar>*) {}};
}
} // namespace

double relative_velocity_error(const dolfinx::fem::Function<PetscScalar>& u_h,
                               const VelocityField& exact)
{
  auto mesh = std::const_pointer_cast<dolfinx::mesh::Mesh>(
      u_h.function_space()->mesh());
  auto V2 = std::make_shared<dolfinx::fem::FunctionSpace>(
      dolfinx::fem::create_functionspace(
          functionspace_form_fluid_error_velocity_error, "u_exact", mesh));
  auto u_exact = std::make_shared<dolfinx::fem::Function<PetscScalar>>(V2);
  u_exact->interpolate(
      [&](auto&& x) -> xt::xarray<PetscScalar>
      {
        xt::xarray<PetscScalar> values = xt::zeros_like(x);
        for (std::size_t i = 0; i < x.shape(1); ++i)
        {
          const auto u = exact(x(0, i), x(1, i), x(2, i));
          for (int c = 0; c < 3; ++c)
            values(c, i) = u[c];
        }
        return values;
      });
  std::map<std::string,
           std::shared_ptr<const dolfinx::fem::Function<PetscScalar>>>
      coefficients;
  coefficients["u_h"] = borrow(u_h);
  coefficients["u_exact"] = u_exact;
  auto error = dolfinx::fem::create_form<PetscScalar>(
      *form_fluid_error_velocity_error, {}, coefficients, {}, {}, mesh);
  auto norm = dolfinx::fem::create_form<PetscScalar>(
      *form_fluid_error_velocity_norm, {}, coefficients, {}, {}, mesh);
  return std::sqrt(
      sum_over_ranks(dolfinx::fem::assemble_scalar(error), mesh->comm()) /
      sum_over_ranks(dolfinx::fem::assemble_scalar(norm), mesh->comm()));
}

double relative_wss_error(const dolfinx::fem::Function<PetscScalar>& wss_h,
                          const dolfinx::mesh::MeshTags<std::int32_t>& facets,
                          const std::array<double, 3>& exact)
{
  auto mesh = wss_h.function_space()->mesh();
  auto tau = std::make_shared<dolfinx::fem::Constant<PetscScalar>>(
      std::vector<PetscScalar>(exact.begin(), exact.end()));
  std::map<std::string,
           std::shared_ptr<const dolfinx::fem::Function<PetscScalar>>>
      coefficients;
  coefficients["wss_h"] = borrow(wss_h);
  const std::map<dolfinx::fem::IntegralType,
                 const dolfinx::mesh::MeshTags<int>*>
      subdomains = {{dolfinx::fem::IntegralType::exterior_facet, &facets}};
  auto error = dolfinx::fem::create_form<PetscScalar>(
      *form_fluid_error_wss_error, {}, coefficients, {{"wss_exact", tau}},
      subdomains, mesh);
  auto norm = dolfinx::fem::create_form<PetscScalar>(
      *form_fluid_error_wss_norm, {}, coefficients, {{"wss_exact", tau}},
      subdomains, mesh);
  return std::sqrt(
      sum_over_ranks(dolfinx::fem::assemble_scalar(error), mesh->comm()) /
      sum_over_ranks(dolfinx::fem::assemble_scalar(norm), mesh->comm()));
}
} // namespace anxfsi::fluid
