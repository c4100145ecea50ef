// ctest-ranks: 1 2
// ctest-libs: anxfsi_fluid anxfsi_core anxfsi_meshing
//
// The consistent wall force the coupling passes to the solid, and the
// pressure-driven inlet: a fluid at rest under a uniform pressure P must
// push the wall with nodal forces f_i whose moments against any linear
// field are exact. With g = (x, y, 0), sum_i f_i . g(x_i) = P int_Γ g . n
// = 2 P |V| (divergence theorem; the end sections add nothing), to solver
// tolerance and independent of the mesh.
#include "anxfsi/core/mesh_measures.h"
#include "anxfsi/fluid/navier_stokes.h"
#include "test_fluid_tube.h"
#include <gtest/gtest.h>

using namespace anxfsi;
using namespace anxfsi::fluid;

TEST(FluidWallForce, UniformPressureIsExact)
{
  constexpr double radius = 1e-3, length = 3e-3, pressure = 1333.2;
  TaggedMesh tube = fluid_tube(radius, length, radius / 3);
  FluidParameters p;
  p.bdf_order = 1;
  p.scheme = FluidScheme::newton;
  p.viscosity_model = ViscosityModel::newtonian;
  p.mu = 0.004;
  p.pressure_inlet = true;
  p.outlet.p0 = pressure; // P = p0 + 0 * Q_out
  p.linear_solver = LinearSolver::direct;
  NavierStokes solver(tube, p);
  solver.set_inlet_pressure([](double) { return pressure; });
  const StepReport report = solver.step(1e-3, 1e-3);
  ASSERT_TRUE(report.converged);

  NavierStokes::Function force(solver.velocity_space());
  solver.wall_force(force);

  // sum over owned nodes of f_i . (x_i, y_i, 0), and of f_i . e_z
  auto V = solver.velocity_space();
  const std::vector<double> x = V->tabulate_dof_coordinates(false);
  const std::int32_t owned = V->dofmap()->index_map->size_local();
  std::span<const double> f = force.x()->array();
  double local[2] = {0, 0}, moment[2];
  for (std::int32_t i = 0; i < owned; ++i)
  {
    local[0] += f[3 * i] * x[3 * i] + f[3 * i + 1] * x[3 * i + 1];
    local[1] += f[3 * i + 2];
  }
  MPI_Allreduce(local, moment, 2, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  const double volume = measure(tube).volume;
  const double expected = 2 * pressure * volume;
  if (root())
    std::printf("sum f.(x,y,0) = %.12e N m, 2 P |V| = %.12e N m, rel. error "
                "%.2e; sum f_z = %.2e N\n",
                moment[0], expected, std::abs(moment[0] / expected - 1),
                moment[1]);
  EXPECT_NEAR(moment[0], expected, 1e-9 * expected);
  // Uniform pressure has no axial resultant on the lateral wall.
  EXPECT_NEAR(moment[1], 0.0, 1e-9 * pressure * radius * radius);
  // The fluid stays at rest.
  double umax = 0;
  for (double v : solver.velocity()->x()->array())
    umax = std::max(umax, std::abs(v));
  EXPECT_LT(umax, 1e-12);
}
