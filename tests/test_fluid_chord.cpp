// ctest-ranks: 1 2
// ctest-libs: anxfsi_fluid anxfsi_motion anxfsi_meshing
//
// Coupling sub-iterations of the semi-implicit fluid keep the step's matrix
// (chord iterations on the true residual). A tube with a resistance outlet
// whose wall bulges: each step is solved on one geometry, then re-solved,
// warm-started, after the wall moved on by 1 % (what a coupling
// sub-iteration does). The re-solve with the kept matrix must give the
// solution of a fresh matrix on the new geometry to the step's tolerance,
// without assembling a matrix, and its outlet pressure must satisfy the
// resistance law of its own outflow.
#include "anxfsi/core/tags.h"
#include "anxfsi/fluid/navier_stokes.h"
#include "anxfsi/motion/mesh_motion.h"
#include "test_fluid_tube.h"
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>

using namespace anxfsi;

namespace
{
constexpr double radius = 1e-3, length = 4e-3; // m
constexpr double resistance = 2e9;             // Pa s/m^3
constexpr double flow_rate = 1e-7;             // m^3/s

/// Radial bulge a sin(pi z / L) (x, y) / R: zero on the inlet and outlet.
motion::MeshMotion::VectorField bulge(double a)
{
  return [a](const xt::xtensor<double, 2>& X)
  {
    xt::xarray<double> u = xt::zeros<double>({std::size_t(3), X.shape(1)});
    for (std::size_t j = 0; j < X.shape(1); ++j)
    {
      const double s = a * std::sin(M_PI * X(2, j) / length) / radius;
      u(0, j) = s * X(0, j);
      u(1, j) = s * X(1, j);
    }
    return u;
  };
}

/// max |a - b| over the owned and ghost entries of all ranks.
double max_difference(std::span<const double> a, std::span<const double> b)
{
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    m = std::max(m, std::abs(a[i] - b[i]));
  MPI_Allreduce(MPI_IN_PLACE, &m, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return m;
}

double max_abs(std::span<const double> a)
{
  std::vector<double> zero(a.size(), 0.0);
  return max_difference(a, zero);
}
} // namespace

TEST(FluidChord, KeptMatrixMeetsTheFreshSolveOnAMovedWall)
{
  TaggedMesh tube = fluid::fluid_tube(radius, length, 0.4e-3);
  fluid::FluidParameters fp;
  fp.set_viscosity_law("newtonian", {{"viscosity", 3.5e-3}});
  fp.bdf_order = 2;
  fp.scheme = fluid::FluidScheme::semi_implicit;
  fp.outlet.resistance = resistance;
  // Two solvers on the same mesh: one keeps its matrix over the re-solve
  // (what a coupled run does), one assembles a fresh one.
  fluid::FluidParameters fresh_parameters = fp;
  fp.reuse_jacobian = true;
  fresh_parameters.reuse_jacobian = false;
  fresh_parameters.options_prefix = "fresh_";
  fluid::NavierStokes chord(tube, fp), fresh(tube, fresh_parameters);
  for (auto* ns : {&chord, &fresh})
    ns->set_inflow_rate([](double) { return flow_rate; });

  motion::MeshMotionParameters mp;
  mp.monitor = false;
  motion::MeshMotion motion(tube, mp);
  auto move_wall = [&](double a, double dt)
  {
    motion.set_interface_displacement(bulge(a));
    motion.set_outer_boundary_displacement(bulge(a));
    motion.solve();
    motion.update_geometry();
    for (auto* ns : {&chord, &fresh})
      ns->mesh_velocity()->interpolate(*motion.compute_mesh_velocity(dt, 1));
  };

  const double dt = 1e-3;
  for (int n = 1; n <= 3; ++n)
  {
    const double t = n * dt, a = 2e-5 * n; // 2 % of R per step
    move_wall(a, dt);
    for (auto* ns : {&chord, &fresh})
      ASSERT_TRUE(ns->solve_step(t, dt).converged);

    move_wall(1.01 * a, dt); // the next sub-iterate of the wall
    const fluid::StepReport rc = chord.solve_step(t, dt, true);
    const fluid::StepReport rf = fresh.solve_step(t, dt, true);
    const double u_scale = max_abs(fresh.velocity()->x()->array());
    const double p_scale = max_abs(fresh.pressure()->x()->array());
    const double du = max_difference(chord.velocity()->x()->array(),
                                     fresh.velocity()->x()->array());
    const double dp = max_difference(chord.pressure()->x()->array(),
                                     fresh.pressure()->x()->array());
    const double p_law = resistance * chord.outlet_flow_rate();
    if (fluid::root())
      std::printf("step %d: chord %d solves, %d matrices, |F| %.2e -> %.2e; "
                  "fresh %d solves, %d matrices; max |du| / max |u| %.2e, "
                  "max |dp| / max |p| %.2e, P_out %.6e Pa (R Q_out %.6e)\n",
                  n, rc.newton_iterations, rc.jacobian_assemblies,
                  rc.residual_initial, rc.residual_final, rf.newton_iterations,
                  rf.jacobian_assemblies, du / u_scale, dp / p_scale, rc.p_out,
                  p_law);
    EXPECT_EQ(rc.jacobian_assemblies, 0); // 1 % of a wall move: no refresh
    EXPECT_GE(rc.newton_iterations, 1);
    EXPECT_EQ(rf.jacobian_assemblies, 1);
    // Both meet |F| <= 1e-8 |F_0| of the step.
    EXPECT_LT(du, 1e-6 * u_scale);
    EXPECT_LT(dp, 1e-6 * p_scale);
    EXPECT_NEAR(rc.p_out, p_law, 1e-9 * std::abs(p_law));
    for (auto* ns : {&chord, &fresh})
      ns->advance(dt);
    motion.advance();
  }
}
