// The wall solver gives the same answer on any number of ranks: the coarse
// shell is inflated (statics and a few dynamic steps) on all ranks and on
// rank 0 alone, and the two results are compared, for the P1-P1 and the
// P2-P1 wall.
// ctest-ranks: 1 2
// ctest-libs: anxfsi_solid anxfsi_meshing
#include "anxfsi/core/tagged_mesh.h"
#include "anxfsi/solid/hyperelasticity.h"
#include "anxfsi/solid/wall_quantities.h"
#include "meshing/spherical_shell.h"
#include <array>
#include <cmath>
#include <gtest/gtest.h>
#include <iostream>

using namespace anxfsi;

namespace
{
/// Mean radial displacement after inflation, max |u| after inflation, and
/// mean radial displacement after 5 further dynamic steps at 2x pressure.
std::array<double, 3> run(MPI_Comm comm, const TetMesh& on_root, int degree)
{
  solid::SolidParameters p;
  p.displacement_degree = degree;
  p.material_constants["youngs_modulus"] = {{tags::aneurysm, 0.69e6}};
  p.clamped_facets = {};
  p.newton_monitor = false;
  p.newton_rtol = 1e-12;
  solid::Hyperelasticity wall(distribute(comm, on_root, 1e-3), p);
  for (int axis = 0; axis < 3; ++axis)
    wall.add_symmetry_plane(axis);
  wall.set_pressure(5332.9);
  wall.solve_static(0.5);
  wall.solve_static(1.0);
  solid::WallQuantities q(wall);
  std::array<double, 3> result{q.mean_radial_displacement(),
                               q.max_displacement(), 0};
  wall.set_pressure(2 * 5332.9);
  for (int n = 0; n < 5; ++n)
    wall.step(n * 2e-5, 2e-5);
  result[2] = q.mean_radial_displacement();
  return result;
}
} // namespace

class SolidParallel : public testing::TestWithParam<int>
{
};

TEST_P(SolidParallel, SameResultOnAllRanksAndOnOne)
{
  const int degree = GetParam();
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  TetMesh serial;
  if (rank == 0)
  {
    meshing::SphericalShellOptions options;
    options.mesh_size = 0.2;
    serial = meshing::spherical_shell(options);
  }
  const std::array<double, 3> parallel = run(MPI_COMM_WORLD, serial, degree);
  std::array<double, 3> alone{0, 0, 0};
  if (rank == 0)
    alone = run(MPI_COMM_SELF, serial, degree);
  MPI_Bcast(alone.data(), 3, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  const char* names[3] = {"static mean u_r", "static max |u|",
                          "dynamic mean u_r"};
  for (int k = 0; k < 3; ++k)
  {
    const double difference = std::abs(parallel[k] - alone[k]) / alone[k];
    if (rank == 0)
      std::cout << "P" << degree << " " << names[k] << ": " << size << " ranks "
                << parallel[k] << " m, 1 rank " << alone[k]
                << " m, rel. difference " << difference << "\n";
    EXPECT_LT(difference, 1e-9) << names[k];
  }
}

INSTANTIATE_TEST_SUITE_P(DisplacementDegree, SolidParallel,
                         testing::Values(1, 2),
                         [](const testing::TestParamInfo<int>& info)
                         {
                           // (not "P" + to_string: GCC 12 -Wrestrict)
                           std::string name(1, 'P');
                           name += std::to_string(info.param);
                           return name;
                         });
