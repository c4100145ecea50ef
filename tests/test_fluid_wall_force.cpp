// ctest-ranks: 1 2
// ctest-libs: anxfsi_fluid anxfsi_core anxfsi_meshing
//
// The consistent wall force the coupling passes to the solid, and the
// pressure-driven inlet: a fluid at rest under a uniform pressure P must
// push the wall with nodal forces f_i whose moments against any linear
// field are exact. With g = (x, y, 0), sum_i f_i . g(x_i) = P int_Γ g . n
// = 2 P |V| (divergence theorem; the end sections add nothing), to solver
// tolerance and independent of the mesh.
// The P2 velocity's interface (FSI): the wall velocity is a vertex field v
// interpolated into P2 (I v, exact for a linear v at every P2 wall dof),
// the force goes back to the vertices by I^T, and the interface work is the
// same on both sides: sum over the P2 wall dofs f . (I v) = sum over the
// vertices (I^T f) . v, to round-off.
#include "anxfsi/core/mesh_measures.h"
#include "anxfsi/fluid/navier_stokes.h"
#include "test_fluid_tube.h"
#include <cmath>
#include <gtest/gtest.h>
#include <xtensor/xmath.hpp>
#include <xtensor/xview.hpp>

using namespace anxfsi;
using namespace anxfsi::fluid;

TEST(FluidWallForce, UniformPressureIsExact)
{
  constexpr double radius = 1e-3, length = 3e-3, pressure = 1333.2;
  TaggedMesh tube = fluid_tube(radius, length, radius / 3);
  FluidParameters p;
  p.bdf_order = 1;
  p.scheme = FluidScheme::newton;
  p.set_viscosity_law("newtonian", {{"viscosity", 0.004}});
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

namespace
{
/// sum over the owned dofs of a . b (two fields of one space), all ranks.
double global_dot(const NavierStokes::Function& a,
                  const NavierStokes::Function& b)
{
  const auto& map = *a.function_space()->dofmap()->index_map;
  const int bs = a.function_space()->dofmap()->index_map_bs();
  std::span<const double> x = a.x()->array(), y = b.x()->array();
  double local = 0, global = 0;
  for (std::int32_t i = 0; i < map.size_local() * bs; ++i)
    local += x[i] * y[i];
  MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  return global;
}
} // namespace

TEST(FluidWallForce, P2InterfaceWorkIsConserved)
{
  constexpr double radius = 1e-3, length = 3e-3, pressure = 1333.2;
  TaggedMesh tube = fluid_tube(radius, length, radius / 2);
  FluidParameters p;
  p.velocity_degree = 2;
  p.set_viscosity_law("newtonian", {{"viscosity", 0.004}});
  p.pressure_inlet = true;
  p.outlet.p0 = 0;
  NavierStokes solver(tube, p);
  solver.set_inlet_pressure([](double) { return pressure; });
  ASSERT_NE(solver.velocity_space(), solver.vertex_velocity_space());

  // A linear vertex field reaches every P2 wall dof exactly.
  const double rate = 1e-2; // [1/s]: the wall's radial velocity / r
  auto V1 = solver.vertex_velocity_space();
  NavierStokes::Function v(V1);
  v.interpolate(
      [rate](auto& x) -> xt::xarray<double>
      {
        xt::xarray<double> values =
            xt::zeros<double>({std::size_t(3), x.shape(1)});
        xt::row(values, 0) = rate * xt::row(x, 0);
        xt::row(values, 1) = rate * xt::row(x, 1);
        return values;
      });
  solver.set_wall_velocity(v);
  auto V2 = solver.velocity_space();
  const std::vector<double> x2 = V2->tabulate_dof_coordinates(false);
  std::span<const double> g = solver.wall_velocity()->x()->array();
  double worst = 0;
  for (std::size_t i = 0; i < g.size() / 3; ++i)
    worst = std::max({worst, std::abs(g[3 * i] - rate * x2[3 * i]),
                      std::abs(g[3 * i + 1] - rate * x2[3 * i + 1]),
                      std::abs(g[3 * i + 2])});
  EXPECT_LT(worst, 1e-15 * rate * radius);

  const StepReport report = solver.solve_step(1e-3, 1e-3);
  ASSERT_TRUE(report.converged);
  NavierStokes::Function force(V2), vertex_force(V1);
  solver.wall_force(force);
  solver.vertex_wall_force(vertex_force);

  // Any vertex velocity: a smooth one that is not linear.
  v.interpolate(
      [](auto& x) -> xt::xarray<double>
      {
        xt::xarray<double> values =
            xt::zeros<double>({std::size_t(3), x.shape(1)});
        xt::row(values, 0) = xt::sin(3e3 * xt::row(x, 2));
        xt::row(values, 1) = xt::cos(2e3 * xt::row(x, 0));
        xt::row(values, 2) = xt::row(x, 1) * 1e3;
        return values;
      });
  solver.set_wall_velocity(v);
  const double fluid_side = global_dot(force, *solver.wall_velocity());
  const double vertex_side = global_dot(vertex_force, v);
  const double scale = std::sqrt(global_dot(force, force));
  if (root())
    std::printf("sum_P2 f.(I v) = %.15e, sum_vertices (I^T f).v = %.15e "
                "(|f| = %.3e N), difference %.2e\n",
                fluid_side, vertex_side, scale, fluid_side - vertex_side);
  EXPECT_GT(std::abs(fluid_side), 1e-3 * scale);
  EXPECT_NEAR(fluid_side, vertex_side, 1e-11 * std::abs(fluid_side));
}
