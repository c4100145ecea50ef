// ctest-ranks: 1
// ctest-timeout: 300
// ctest-libs: anxfsi_fluid anxfsi_core anxfsi_meshing
//
// Steady power-law and Casson flow in a straight tube (the laws of
// forms/laws/fluid/, chosen by name) with the fully developed inlet
// profile, against the exact profiles (tests/non_newtonian_tube.h): the
// relative L2 velocity error and its rate over three meshes, and the
// error of a Newtonian profile with the same flow rate for scale (the law
// must show: the solution is much closer to its own law's profile).
#include "anxfsi/fluid/analytic_flows.h"
#include "anxfsi/fluid/navier_stokes.h"
#include "anxfsi/fluid/verification_errors.h"
#include "non_newtonian_tube.h"
#include "test_fluid_tube.h"
#include <cmath>
#include <cstdio>
#include <functional>
#include <gtest/gtest.h>

using namespace anxfsi;
using namespace anxfsi::fluid;

namespace
{
constexpr double radius = 1e-3, length = 2e-3, flow_rate = 1e-7; // SI

/// Solves the steady flow of `p`'s law with the inlet profile u(r) on
/// three meshes; prints and returns the relative L2 errors against u and
/// against Poiseuille.
std::vector<double> tube_errors(const FluidParameters& p,
                                const std::function<double(double)>& u,
                                const char* name)
{
  const PoiseuilleFlow newtonian{radius, 1.0, flow_rate}; // profile only
  std::vector<double> h{radius / 2, radius / 3, radius / 4}, e, e_newtonian;
  for (double size : h)
  {
    TaggedMesh tube = fluid_tube(radius, length, size);
    NavierStokes solver(tube, p);
    set_axial_inflow(solver, u);
    const StepReport report = solver.solve_steady();
    EXPECT_TRUE(report.converged);
    auto along_z = [](const std::function<double(double)>& f)
    {
      return [f](double x, double y, double) {
        return std::array<double, 3>{0, 0, f(std::hypot(x, y))};
      };
    };
    e.push_back(relative_velocity_error(*solver.velocity(), along_z(u)));
    e_newtonian.push_back(relative_velocity_error(
        *solver.velocity(),
        along_z([&](double r) { return newtonian.velocity(r); })));
    if (root())
      std::printf("%s h = %.3e dofs = %ld Newton %d: |e_u|/|u| = %.4e "
                  "(against Poiseuille %.4e)\n",
                  name, size, static_cast<long>(solver.num_dofs()),
                  report.newton_iterations, e.back(), e_newtonian.back());
  }
  if (root())
    for (std::size_t k = 1; k < h.size(); ++k)
      std::printf("%s rate h = %.3e -> %.3e: %.2f\n", name, h[k - 1], h[k],
                  std::log(e[k - 1] / e[k]) / std::log(h[k - 1] / h[k]));
  // The blood laws below differ from Poiseuille's profile by 4.5 % (power
  // law) and 2.2 % (Casson) in L2, about the discretisation error at
  // h = R/4: the solution must be closer to its own law's profile, and
  // converge at second order (P1 velocity; measured 1.66, 1.83 and 1.67,
  // 1.83 on these meshes) to below 6 % (4.5 %, 4.3 %).
  EXPECT_LT(e.back(), e_newtonian.back()) << name;
  EXPECT_GT(std::log(e[1] / e[2]) / std::log(h[1] / h[2]), 1.5) << name;
  EXPECT_LT(e.back(), 0.06) << name;
  return e;
}

FluidParameters steady(const std::string& law,
                       std::map<std::string, double> constants)
{
  FluidParameters p;
  p.scheme = FluidScheme::newton;                      // steady solves
  p.schur_preconditioner = SchurPreconditioner::selfp; // steady solves
  p.set_viscosity_law(law, std::move(constants));
  return p;
}
} // namespace

TEST(FluidLaws, PowerLawTubeFlowMatchesTheExactProfile)
{
  // Blood (Johnston et al. 2004): K = 0.017 Pa s^n, n = 0.708.
  const PowerLawTubeFlow exact{0.017, 0.708, radius, flow_rate};
  const std::vector<double> e = tube_errors(
      steady("power_law", {{"K", exact.K}, {"n", exact.n}}),
      [&](double r) { return exact.velocity(r); }, "power law");
  EXPECT_EQ(e.size(), 3u);
}

TEST(FluidLaws, CassonTubeFlowMatchesTheExactProfile)
{
  // Twice blood's yield stress (a plug of 1.6 % of the radius).
  const double tau_y = 0.01, mu_c = 0.0035; // Pa, Pa s
  const CassonTubeFlow exact(tau_y, mu_c, radius, flow_rate);
  if (root())
    std::printf("Casson: tau_w = %.4f Pa, plug radius %.3e m\n",
                exact.wall_shear_stress(), exact.plug_radius());
  const std::vector<double> e = tube_errors(
      steady("casson", {{"tau_y", tau_y}, {"mu_c", mu_c}}),
      [&](double r) { return exact.velocity(r); }, "Casson");
  EXPECT_EQ(e.size(), 3u);
}
