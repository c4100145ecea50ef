// Patch test of the wall solver: an affine displacement prescribed on the
// whole boundary of a box must be reproduced in the interior to round-off
// (P1 is exact for it, and the pressure stabilisation vanishes for a
// constant pressure), together with the exact pressure p = U'(J).
// ctest-ranks: 1 2
// ctest-libs: anxfsi_solid
#include "anxfsi/core/tags.h"
#include "anxfsi/solid/hyperelasticity.h"
#include "test_solid_box.h"
#include <cmath>
#include <dolfinx/fem/CoordinateElement.h>
#include <dolfinx/mesh/generation.h>
#include <dolfinx/mesh/utils.h>
#include <gtest/gtest.h>
#include <iostream>
#include <petscsys.h>
#include <xtensor/xview.hpp>

using namespace anxfsi;

namespace
{
/// A 1 mm box (metres) of tetrahedra: cells `artery`, all boundary facets
/// tagged `exterior`.
constexpr double G[3][3] = {
    {0.10, 0.05, 0.00}, {0.02, -0.05, 0.03}, {0.00, 0.04, 0.08}};
constexpr double c[3] = {1e-5, -2e-5, 3e-5};

xt::xarray<double> affine(const xt::xtensor<double, 2>& X)
{
  xt::xarray<double> u = xt::zeros<double>({std::size_t(3), X.shape(1)});
  for (std::size_t p = 0; p < X.shape(1); ++p)
    for (int i = 0; i < 3; ++i)
    {
      u(i, p) = c[i];
      for (int j = 0; j < 3; ++j)
        u(i, p) += G[i][j] * X(j, p);
    }
  return u;
}

double det3(const double F[3][3])
{
  return F[0][0] * (F[1][1] * F[2][2] - F[1][2] * F[2][1]) -
         F[0][1] * (F[1][0] * F[2][2] - F[1][2] * F[2][0]) +
         F[0][2] * (F[1][0] * F[2][1] - F[1][1] * F[2][0]);
}
} // namespace

TEST(SolidPatch, AffineDisplacementIsReproduced)
{
  solid::SolidParameters parameters;
  parameters.material_constants["youngs_modulus"] = {{tags::artery, 1e6}};
  parameters.poisson_ratio = 0.45;
  parameters.clamped_facets = {};
  parameters.newton_monitor = false;
  solid::Hyperelasticity wall(artery_box(MPI_COMM_WORLD, 4), parameters);
  wall.prescribe_displacement(tags::exterior, affine);
  const solid::NewtonReport report = wall.solve_static();

  // Nodal error of u against the affine field.
  auto exact = dolfinx::fem::Function<double>(wall.displacement_space());
  exact.interpolate(affine);
  std::span<const double> u = wall.displacement()->x()->array();
  std::span<const double> ue = exact.x()->array();
  double error = 0, scale = 0;
  for (std::size_t i = 0; i < u.size(); ++i)
  {
    error = std::max(error, std::abs(u[i] - ue[i]));
    scale = std::max(scale, std::abs(ue[i]));
  }
  MPI_Allreduce(MPI_IN_PLACE, &error, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  MPI_Allreduce(MPI_IN_PLACE, &scale, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);

  // The pressure must be U'(J) = kappa/2 (J - 1/J) everywhere.
  double F[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      F[i][j] = (i == j) + G[i][j];
  const double J = det3(F);
  const double E = 1e6, nu = 0.45;
  const double kappa = E / (3 * (1 - 2 * nu));
  const double p_exact = kappa / 2 * (J - 1 / J);
  double p_error = 0;
  for (double p : wall.pressure_field()->x()->array())
    p_error = std::max(p_error, std::abs(p - p_exact));
  MPI_Allreduce(MPI_IN_PLACE, &p_error, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);

  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0)
    std::cout << "patch test: Newton iterations " << report.iterations
              << ", max |u - u_affine| / max |u_affine| = " << error / scale
              << ", max |p - U'(J)| / |U'(J)| = " << p_error / std::abs(p_exact)
              << " (J = " << J << ")\n";
  EXPECT_LT(error / scale, 1e-10);
  EXPECT_LT(p_error / std::abs(p_exact), 1e-10);
  EXPECT_GT(report.iterations, 1); // nonlinear: more than one Newton step
  EXPECT_NEAR(report.min_det_F, J, 1e-12);
}

TEST(SolidPatch, IterativeLinearSolverThroughOptions)
{
  // The same patch with GMRES + ASM/ILU instead of MUMPS, chosen only
  // through the PETSc options of the solver's prefix.
  const std::string prefix = "-solid_gmres_";
  PetscOptionsSetValue(nullptr, (prefix + "ksp_type").c_str(), "gmres");
  PetscOptionsSetValue(nullptr, (prefix + "pc_type").c_str(), "asm");
  PetscOptionsSetValue(nullptr, (prefix + "sub_pc_type").c_str(), "ilu");
  PetscOptionsSetValue(nullptr, (prefix + "ksp_rtol").c_str(), "1e-12");
  PetscOptionsSetValue(nullptr, (prefix + "ksp_max_it").c_str(), "2000");
  solid::SolidParameters parameters;
  parameters.material_constants["youngs_modulus"] = {{tags::artery, 1e6}};
  parameters.clamped_facets = {};
  parameters.newton_monitor = false;
  parameters.petsc_prefix = "solid_gmres_";
  solid::Hyperelasticity wall(artery_box(MPI_COMM_WORLD, 4), parameters);
  wall.prescribe_displacement(tags::exterior, affine);
  const solid::NewtonReport report = wall.solve_static();
  auto exact = dolfinx::fem::Function<double>(wall.displacement_space());
  exact.interpolate(affine);
  std::span<const double> u = wall.displacement()->x()->array();
  std::span<const double> ue = exact.x()->array();
  double error = 0;
  for (std::size_t i = 0; i < u.size(); ++i)
    error = std::max(error, std::abs(u[i] - ue[i]));
  MPI_Allreduce(MPI_IN_PLACE, &error, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0)
    std::cout << "patch test, GMRES+ASM/ILU: Newton iterations "
              << report.iterations << ", max |u - u_affine| = " << error
              << " m\n";
  EXPECT_LT(error, 1e-10 * 2e-4); // |u_affine| ~ 2e-4 m
}
