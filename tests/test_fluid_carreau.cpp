// ctest-ranks: 1
// ctest-timeout: 300
// ctest-libs: anxfsi_fluid anxfsi_core anxfsi_meshing
//
// Steady Carreau-Yasuda (blood parameters) flow in a straight tube with the
// fully developed inlet profile, against a 1D radial reference solved to
// high accuracy: centreline velocity and wall shear stress.
#include "anxfsi/fluid/analytic_flows.h"
#include "anxfsi/fluid/navier_stokes.h"
#include "anxfsi/fluid/point_probe.h"
#include "anxfsi/fluid/verification_errors.h"
#include "test_fluid_tube.h"
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <numbers>

using namespace anxfsi;
using namespace anxfsi::fluid;

TEST(FluidCarreau, TubeFlowMatchesRadialReference)
{
  constexpr double radius = 1e-3, length = 3e-3, flow_rate = 1e-7;
  FluidParameters p;
  p.scheme = FluidScheme::newton;        // steady solves
  p.set_viscosity_law("carreau_yasuda"); // the law file's blood values
  p.schur_preconditioner = SchurPreconditioner::selfp; // steady solves
  const CarreauYasuda law = CarreauYasuda::of(p);
  const CarreauTubeFlow reference(law, radius, flow_rate);
  // Newtonian flow at mu_inf for scale: shear thinning must show.
  const double wss_mu_inf =
      PoiseuilleFlow{radius, law.mu_inf, flow_rate}.wall_shear_stress();

  std::vector<double> e_centre, e_wss;
  for (double h : {radius / 2, radius / 4})
  {
    TaggedMesh tube = fluid_tube(radius, length, h);
    NavierStokes solver(tube, p);
    set_axial_inflow(solver, [&](double r) { return reference.velocity(r); });
    const StepReport report = solver.solve_steady();
    PointProbe centre(tube.mesh, {{0.0, 0.0, 0.5 * length}});
    const double u_c = centre.evaluate(*solver.velocity())[2];
    NavierStokes::Function wss(solver.velocity_space());
    solver.compute_wall_shear_stress(wss, WssRecovery::projection);
    e_centre.push_back(std::abs(u_c / reference.centreline_velocity() - 1));
    e_wss.push_back(relative_wss_error(wss, *tube.facet_tags,
                                       {0, 0, reference.wall_shear_stress()}));
    if (root())
      std::printf("h = %.2e: Newton %d, u_c = %.6f (ref %.6f) m/s, |WSS| ref "
                  "%.4f Pa (mu_inf Newtonian %.4f Pa), centre err %.3e, "
                  "WSS L2 err %.3e\n",
                  h, report.newton_iterations, u_c,
                  reference.centreline_velocity(),
                  reference.wall_shear_stress(), wss_mu_inf, e_centre.back(),
                  e_wss.back());
  }
  // The reference is shear thinning: blunter than Poiseuille, and its WSS
  // lies between the Newtonian values at mu_inf and mu_0.
  EXPECT_LT(reference.centreline_velocity(),
            0.98 * 2 * flow_rate / (std::numbers::pi * radius * radius));
  EXPECT_GT(reference.wall_shear_stress(), wss_mu_inf);
  EXPECT_LT(reference.wall_shear_stress(), wss_mu_inf * law.mu_0 / law.mu_inf);
  EXPECT_LT(e_centre.back(), 0.02);
  // WSS recovery is first order (Poiseuille: observed rate ~0.8).
  EXPECT_LT(e_wss[1], 0.6 * e_wss[0]);
  EXPECT_LT(e_wss.back(), 0.2);
}
