// ctest-ranks: 1 2
// ctest-timeout: 300
// ctest-libs: anxfsi_fluid anxfsi_core anxfsi_meshing
//
// The inlet profile of any cross-section (SectionPoissonInlet) on an
// elliptic tube made here (a circular gmsh tube squeezed to semi-axes a, b)
// against the exact Poiseuille profile of the ellipse,
// u = 2Q/(pi a b) (1 - x^2/a^2 - y^2/b^2): the nodal error over three
// meshes and its rate, for P1 and P2; on the circle (a = b) the exact
// profile is today's parabola (ParabolicInlet's nodal values).
// The profile is the same on all ranks and on rank 0 alone.
#include "anxfsi/core/tagged_mesh.h"
#include "anxfsi/core/tags.h"
#include "anxfsi/fluid/section_poisson_inlet.h"
#include "meshing/benchmark_family.h"
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <dolfinx/fem/DirichletBC.h>
#include <dolfinx/fem/utils.h>
#include <fluid_error.h>
#include <gtest/gtest.h>
#include <numbers>

using namespace anxfsi;
using namespace anxfsi::fluid;

namespace
{
constexpr double a = 1e-3, length = 0.3e-3; // [m]

/// The tube of radius a along z, its y squeezed by b / a; inlet at z = 0.
TetMesh elliptic_tube(double b, double h)
{
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  TetMesh tube;
  if (rank != 0)
    return tube;
  tube = meshing::mesh_tube({a * 1e3, length * 1e3, 0.0},
                            meshing::fluid_tube_sizes(h * 1e3));
  for (std::size_t i = 1; i < tube.x.size(); i += 3)
    tube.x[i] *= b / a;
  return tube;
}

struct ProfileError
{
  double max_error = 0;   ///< max nodal |u_h - u| / u_peak on the inlet
  double sum_squares = 0; ///< sum of u_h^2 / u_peak^2 over owned inlet dofs
  /// max nodal |u_h / c - u| / u_peak, c the least-squares scale of u_h to
  /// u: the shape's error alone (the solver rescales the profile to the
  /// flux through the faceted section anyway)
  double shape_error = 0;
  int iterations = 0;
};

ProfileError profile_error(MPI_Comm comm, const TetMesh& on_root, double b,
                           int degree)
{
  TaggedMesh tube = distribute(comm, on_root, 1e-3);
  auto V = std::make_shared<dolfinx::fem::FunctionSpace>(
      dolfinx::fem::create_functionspace(
          functionspace_form_fluid_error_velocity_error,
          degree == 1 ? "u_h" : "u_exact", tube.mesh));
  const SectionPoissonInlet inlet(*V, *tube.facet_tags, tags::inlet, degree);
  dolfinx::fem::Function<PetscScalar> g(V);
  inlet.fill(1.0, g); // Q = 1 m^3/s
  const double peak = 2.0 / (std::numbers::pi * a * b);
  const auto x = V->tabulate_dof_coordinates(false);
  std::span<const PetscScalar> u = g.x()->array();
  const std::int32_t owned = V->dofmap()->index_map->size_local();
  ProfileError e;
  e.iterations = inlet.iterations();
  std::vector<std::array<double, 2>> nodal; // (u_h, u) / u_peak
  for (std::int32_t i : dolfinx::fem::locate_dofs_topological(
           *V, 2, tube.facet_tags->find(tags::inlet)))
  {
    const double xi = x[3 * i] / a, yi = x[3 * i + 1] / b;
    nodal.push_back(
        {u[3 * i + 2] / peak, std::max(1 - xi * xi - yi * yi, 0.0)});
    e.max_error =
        std::max(e.max_error, std::abs(nodal.back()[0] - nodal.back()[1]));
    if (i < owned)
      e.sum_squares += std::pow(nodal.back()[0], 2);
  }
  std::array<double, 2> dots{}; // sum u_h u, sum u_h^2 (ghosts twice: fine)
  for (const auto& [uh, ue] : nodal)
    dots = {dots[0] + uh * ue, dots[1] + uh * uh};
  MPI_Allreduce(MPI_IN_PLACE, dots.data(), 2, MPI_DOUBLE, MPI_SUM, comm);
  for (const auto& [uh, ue] : nodal)
    e.shape_error =
        std::max(e.shape_error, std::abs(uh * dots[0] / dots[1] - ue));
  MPI_Allreduce(MPI_IN_PLACE, &e.max_error, 1, MPI_DOUBLE, MPI_MAX, comm);
  MPI_Allreduce(MPI_IN_PLACE, &e.shape_error, 1, MPI_DOUBLE, MPI_MAX, comm);
  MPI_Allreduce(MPI_IN_PLACE, &e.sum_squares, 1, MPI_DOUBLE, MPI_SUM, comm);
  return e;
}

bool root()
{
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank == 0;
}
} // namespace

class InletSection : public testing::TestWithParam<double>
{
};

INSTANTIATE_TEST_SUITE_P(Sections, InletSection, testing::Values(0.5, 1.0),
                         [](const auto& info)
                         { return info.param < 1 ? "ellipse" : "circle"; });

TEST_P(InletSection, PoiseuilleOfTheSectionConverges)
{
  const double b = GetParam() * a;
  const std::vector<double> sizes{0.4 * a, 0.2 * a, 0.1 * a};
  for (int degree : {1, 2})
  {
    std::vector<double> errors;
    for (double h : sizes)
    {
      const ProfileError e =
          profile_error(MPI_COMM_WORLD, elliptic_tube(b, h), b, degree);
      errors.push_back(e.max_error);
      if (root())
        std::printf(
            "b/a %.2f P%d h/a %.3f: max nodal error %.3e of the peak "
            "(shape alone %.3e; CG %d its)%s\n",
            b / a, degree, h / a, e.max_error, e.shape_error, e.iterations,
            errors.size() > 1
                ? (", rate " + std::to_string(std::log2(
                                   errors[errors.size() - 2] / errors.back())))
                      .c_str()
                : "");
    }
    EXPECT_LT(errors.back(), 0.02);
    // Second order (the straight-edged rim limits P2 to it too).
    EXPECT_GT(std::log2(errors[1] / errors[2]), 1.5);
  }
}

TEST(InletSectionParallel, SameProfileOnAllRanksAndOnOne)
{
  const double b = 0.5 * a;
  const TetMesh tube = elliptic_tube(b, 0.2 * a);
  for (int degree : {1, 2})
  {
    const ProfileError all = profile_error(MPI_COMM_WORLD, tube, b, degree);
    ProfileError alone;
    if (root())
      alone = profile_error(MPI_COMM_SELF, tube, b, degree);
    MPI_Bcast(&alone.max_error, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
    MPI_Bcast(&alone.sum_squares, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
    if (root())
      std::printf("P%d: sum of squares %.15e (all ranks) %.15e (rank 0)\n",
                  degree, all.sum_squares, alone.sum_squares);
    EXPECT_NEAR(all.sum_squares, alone.sum_squares, 1e-10 * alone.sum_squares);
    EXPECT_NEAR(all.max_error, alone.max_error, 1e-9);
  }
}
