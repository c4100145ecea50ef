// ctest-ranks: 1 2
// ctest-libs: anxfsi_fluid anxfsi_motion anxfsi_meshing
//
// ALE consistency: fluid at rest in a moving mesh stays at rest. The tube
// is twisted about its axis by an angle that grows in time: every
// boundary node slides tangentially (the wall, inlet and outlet discs map
// into themselves up to the polygonal chords), the interior follows the
// 1/d^2 harmonic extension (not a rigid rotation), so the mesh velocity w
// is non-zero and non-uniform. With no-slip walls, zero inflow and an
// outlet pressure p0, u = 0, p = p0 solves the ALE equations on every
// configuration exactly: any spurious source from the mesh motion (a
// convective w term acting without u, a mis-signed or lagged geometric
// term) would set the fluid in motion. Both fluid schemes (the
// semi-implicit one convects with the extrapolated u* - w), and the P2
// velocity (its forms see the same P1 mesh velocity).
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
constexpr double p0 = 100.0;                   // outlet pressure [Pa]

double max_abs(std::span<const double> v, double offset = 0)
{
  double m = 0;
  for (double x : v)
    m = std::max(m, std::abs(x - offset));
  MPI_Allreduce(MPI_IN_PLACE, &m, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return m;
}

/// Rotation by `angle` about the tube axis (z), as a displacement.
motion::MeshMotion::VectorField twist(double angle)
{
  return [angle](const xt::xtensor<double, 2>& X)
  {
    xt::xarray<double> u = xt::zeros<double>({std::size_t(3), X.shape(1)});
    const double c = std::cos(angle), s = std::sin(angle);
    for (std::size_t j = 0; j < X.shape(1); ++j)
    {
      u(0, j) = (c - 1) * X(0, j) - s * X(1, j);
      u(1, j) = s * X(0, j) + (c - 1) * X(1, j);
    }
    return u;
  };
}
} // namespace

/// A fluid scheme and velocity degree (P2: semi-implicit only).
struct Discretisation
{
  fluid::FluidScheme scheme;
  int velocity_degree;
};

class AleFluid : public testing::TestWithParam<Discretisation>
{
};

INSTANTIATE_TEST_SUITE_P(
    Schemes, AleFluid,
    testing::Values(Discretisation{fluid::FluidScheme::newton, 1},
                    Discretisation{fluid::FluidScheme::semi_implicit, 1},
                    Discretisation{fluid::FluidScheme::semi_implicit, 2}),
    [](const auto& info)
    {
      return std::string(info.param.scheme == fluid::FluidScheme::newton
                             ? "newton"
                             : "semi_implicit") +
             (info.param.velocity_degree == 2 ? "_p2" : "");
    });

TEST_P(AleFluid, RestStaysAtRestInAMovingMesh)
{
  TaggedMesh tube = fluid::fluid_tube(radius, length, 0.4e-3);
  fluid::FluidParameters fp;
  fp.set_viscosity_law("newtonian", {{"viscosity", 3.5e-3}});
  fp.bdf_order = 2;
  fp.scheme = GetParam().scheme;
  fp.velocity_degree = GetParam().velocity_degree;
  fp.outlet.p0 = p0;
  fp.linear_solver = fluid::LinearSolver::direct; // u to round-off
  fluid::NavierStokes ns(tube, fp);
  ns.set_inflow_rate([](double) { return 0.0; });

  motion::MeshMotionParameters mp;
  mp.monitor = false;
  motion::MeshMotion motion(tube, mp);

  const double dt = 1e-3;
  double max_w = 0;
  for (int n = 1; n <= 4; ++n)
  {
    const double t = n * dt;
    const double angle = 0.05 * n * n; // accelerating: w changes per step
    motion.set_interface_displacement(twist(angle));
    motion.set_outer_boundary_displacement(twist(angle));
    motion.solve();
    motion.update_geometry();
    ns.mesh_velocity()->interpolate(*motion.compute_mesh_velocity(dt, 2));
    max_w = std::max(max_w, max_abs(ns.mesh_velocity()->x()->array()));
    const fluid::StepReport r = ns.step(t, dt);
    motion.advance();
    ASSERT_TRUE(r.converged);
    const double u = max_abs(ns.velocity()->x()->array());
    const double p = max_abs(ns.pressure()->x()->array(), p0);
    if (fluid::root())
      std::printf("step %d: max |w| %.3e m/s, max |u| %.3e m/s, max |p - p0| "
                  "%.3e Pa, Newton %d\n",
                  n, max_w, u, p, r.newton_iterations);
    EXPECT_LT(u, 1e-10);
    EXPECT_LT(p, 1e-10 * p0);
  }
  // The mesh really moved: w ~ R angle / dt.
  EXPECT_GT(max_w, 0.1 * radius * 0.05 / dt);
}
