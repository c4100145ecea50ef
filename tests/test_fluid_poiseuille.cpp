// ctest-ranks: 1 2
// ctest-timeout: 300
// ctest-libs: anxfsi_fluid anxfsi_core anxfsi_meshing
//
// Steady Newtonian Poiseuille flow in a straight tube (parabolic inlet,
// zero-pressure outlet): velocity and WSS convergence on three meshes, the
// pressure drop, and the resistance outlet law P = P0 + R Q_out.
#include "anxfsi/core/tags.h"
#include "anxfsi/fluid/analytic_flows.h"
#include "anxfsi/fluid/navier_stokes.h"
#include "anxfsi/fluid/verification_errors.h"
#include "test_fluid_tube.h"
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>

using namespace anxfsi;
using namespace anxfsi::fluid;

namespace
{
constexpr double radius = 1e-3, length = 4e-3;   // [m]
constexpr double mu = 0.004, flow_rate = 1.5e-7; // [Pa s], [m^3/s] (Re ~ 48)

FluidParameters newtonian()
{
  FluidParameters p;
  p.scheme = FluidScheme::newton; // steady solves
  p.set_viscosity_law("newtonian", {{"viscosity", mu}});
  p.linear_solver = LinearSolver::fieldsplit_amg;
  // Steady solves: selfp takes fewer iterations than the time-stepping
  // default (fluid_parameters.h), which has no reaction term to lean on.
  p.schur_preconditioner = SchurPreconditioner::selfp;
  return p;
}

} // namespace

TEST(FluidPoiseuille, ConvergenceOfVelocityAndWallShearStress)
{
  const PoiseuilleFlow exact{radius, mu, flow_rate};
  const std::array<double, 3> wss_exact{0, 0, exact.wall_shear_stress()};
  std::vector<double> h, e_u, e_wss, e_dp;
  for (int n : {4, 8, 16})
  {
    TaggedMesh tube = fluid_tube(radius, length, 2 * radius / n);
    NavierStokes solver(tube, newtonian());
    solver.set_inflow_rate([](double) { return flow_rate; });
    const StepReport report = solver.solve_steady();
    ASSERT_TRUE(report.converged);

    auto wss =
        std::make_shared<NavierStokes::Function>(solver.velocity_space());
    solver.compute_wall_shear_stress(*wss, WssRecovery::projection);
    h.push_back(2 * radius / n);
    e_u.push_back(relative_velocity_error(
        *solver.velocity(),
        [&](double x, double y, double) {
          return std::array<double, 3>{0, 0, exact.velocity(std::hypot(x, y))};
        }));
    e_wss.push_back(relative_wss_error(*wss, *tube.facet_tags, wss_exact));
    const double dp =
        solver.mean_inlet_pressure() - solver.mean_outlet_pressure();
    e_dp.push_back(std::abs(dp / exact.pressure_drop(length) - 1));
    if (root())
      std::printf("n = %2d dofs = %7ld newton = %d krylov = %3d "
                  "Q_out/Q = %.6f dp/dp_exact = %.5f\n",
                  n, static_cast<long>(solver.num_dofs()),
                  report.newton_iterations, report.krylov_iterations,
                  report.q_out / flow_rate, dp / exact.pressure_drop(length));
  }
  if (root())
  {
    std::printf("%10s %12s %6s %12s %6s %12s\n", "h [m]", "|e_u|/|u|", "rate",
                "|e_wss|", "rate", "|e_dp|/dp");
    for (std::size_t k = 0; k < h.size(); ++k)
    {
      auto rate = [&](auto& e)
      {
        return k == 0 ? 0.0
                      : std::log(e[k - 1] / e[k]) / std::log(h[k - 1] / h[k]);
      };
      std::printf("%10.3e %12.4e %6.2f %12.4e %6.2f %12.4e\n", h[k], e_u[k],
                  rate(e_u), e_wss[k], rate(e_wss), e_dp[k]);
    }
  }
  const double rate_u = std::log(e_u[1] / e_u[2]) / std::log(2.0);
  const double rate_wss_coarse = std::log(e_wss[0] / e_wss[1]) / std::log(2.0);
  const double rate_wss = std::log(e_wss[1] / e_wss[2]) / std::log(2.0);
  EXPECT_GT(rate_u, 1.8);
  // The recovered WSS is first order (cellwise-constant gradients) and
  // approaches its rate from below: 0.77, 0.88 on these pairs and 0.93 on
  // the next one (n = 16 -> 32, 169k dofs, run by hand with
  // `bench_fluid poiseuille 32`; velocity rate 1.93 there). So the finest
  // fast pair must exceed 0.85 and the rate must rise.
  EXPECT_GT(rate_wss, 0.85);
  EXPECT_GT(rate_wss, rate_wss_coarse);
  EXPECT_LT(e_u[2], 0.01);
  EXPECT_LT(e_wss[2], 0.1);
  // The pressure drop converges too (slower: P1 drops the viscous part of
  // the momentum residual in the stabilisation).
  EXPECT_LT(e_dp[1], e_dp[0]);
  EXPECT_LT(e_dp[2], e_dp[1]);
}

TEST(FluidPoiseuille, ResistanceOutletHoldsAtTheEndOfTheSolve)
{
  TaggedMesh tube = fluid_tube(radius, length, radius / 3);
  FluidParameters p = newtonian();
  p.outlet.p0 = -3683.0;         // benchmark P0 [Pa]
  p.outlet.resistance = 2.246e9; // benchmark R_d [Pa s/m^3]
  NavierStokes solver(tube, p);
  solver.set_inflow_rate([](double) { return flow_rate; });
  const StepReport report = solver.solve_steady();
  const double law = p.outlet.p0 + p.outlet.resistance * report.q_out;
  const double mismatch = std::abs(report.p_out - law) / std::abs(law);
  const double conservation =
      std::abs(report.q_out - report.q_in) / report.q_in;
  // The traction is weak: the outlet's mean pressure approaches P.
  const double dp_exact =
      PoiseuilleFlow{radius, mu, flow_rate}.pressure_drop(length);
  const double p_mean_out = solver.mean_outlet_pressure();
  if (root())
    std::printf("P = %.8f Pa, P0 + R Q_out = %.8f Pa, rel. mismatch %.2e; "
                "|Q_out - Q_in|/Q_in = %.2e; mean outlet p - P = %.4f Pa "
                "(tube dp %.3f Pa); newton %d\n",
                report.p_out, law, mismatch, conservation,
                p_mean_out - report.p_out, dp_exact, report.newton_iterations);
  EXPECT_LT(mismatch, 1e-6);
  EXPECT_LT(conservation, 1e-3);
  // Against the prescribed inflow (equal to Q_out up to mass conservation).
  EXPECT_NEAR(report.p_out, p.outlet.p0 + p.outlet.resistance * flow_rate,
              2e-3 * std::abs(law));
  EXPECT_LT(std::abs(p_mean_out - report.p_out), 1e-3 * std::abs(law));
}
