// ctest-ranks: 1 2
// ctest-libs: anxfsi_fluid anxfsi_meshing
//
// The semi-implicit step's mass balance (FluidParameters::mass_balance_rtol).
// A rigid tube with a resistance outlet, solved with a loose Krylov
// tolerance (1e-4, standing in for the default's 1e-8 on a mesh 2.5x
// larger, where the defect it leaves grows): without the continued solves
// the flow out of the outlet misses the inflow by more than 1e-6 of it;
// with them every step is within 1e-6. The defect the solver measures (the
// sum of the residual's pressure rows) must be the imbalance of the
// boundary fluxes Q_in - Q_out, computed independently.
#include "anxfsi/fluid/navier_stokes.h"
#include "test_fluid_tube.h"
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>

using namespace anxfsi;

namespace
{
constexpr double radius = 1e-3, length = 4e-3; // m
constexpr double resistance = 2e9;             // Pa s/m^3
constexpr double flow_rate = 1e-7;             // m^3/s at full ramp
constexpr double dt = 1e-3;                    // s
constexpr int steps = 4;

struct Balance
{
  double worst_imbalance = 0; // max over steps of |Q_in - Q_out| / Q_in
  double worst_mismatch = 0;  // max |measured defect - that imbalance|
  int continued_solves = 0;
};

Balance run(const TaggedMesh& tube, double mass_balance_rtol,
            const std::string& prefix)
{
  fluid::FluidParameters fp;
  fp.set_viscosity_law("newtonian", {{"viscosity", 3.5e-3}});
  fp.scheme = fluid::FluidScheme::semi_implicit;
  fp.outlet.resistance = resistance;
  fp.krylov_rtol = fp.newton_rtol = 1e-4; // the step's Krylov tolerance
  fp.mass_balance_rtol = mass_balance_rtol;
  fp.options_prefix = prefix;
  fluid::NavierStokes ns(tube, fp);
  // A ramped inflow: every step carries new inertia.
  ns.set_inflow_rate([](double t) { return flow_rate * t / (steps * dt); });
  Balance b;
  for (int n = 1; n <= steps; ++n)
  {
    const fluid::StepReport r = ns.step(n * dt, dt);
    const double imbalance = std::abs(r.q_in - r.q_out) / r.q_in;
    b.worst_imbalance = std::max(b.worst_imbalance, imbalance);
    b.worst_mismatch = std::max(
        b.worst_mismatch,
        std::abs(r.mass_defect * std::max(std::abs(r.q_in), std::abs(r.q_out)) /
                     r.q_in -
                 imbalance));
    b.continued_solves += r.mass_balance_solves;
    if (fluid::root())
      std::printf("mass_balance_rtol %.0e, step %d: (Q_in - Q_out) / Q_in "
                  "%.2e, measured defect %.2e, %d linear solves (%d "
                  "continued), %d Krylov iterations\n",
                  mass_balance_rtol, n, (r.q_in - r.q_out) / r.q_in,
                  r.mass_defect, r.newton_iterations, r.mass_balance_solves,
                  r.krylov_iterations);
  }
  return b;
}
} // namespace

TEST(FluidMassBalance, ContinuedSolvesMeetTheTolerance)
{
  const TaggedMesh tube = fluid::fluid_tube(radius, length, 0.4e-3);
  const Balance off = run(tube, 0.0, "off_");
  const Balance on = run(tube, 1e-6, "on_");
  // The loose solve alone leaves a defect the check has to remove.
  EXPECT_GT(off.worst_imbalance, 1e-5);
  EXPECT_EQ(off.continued_solves, 0);
  EXPECT_GE(on.continued_solves, 1);
  EXPECT_LE(on.worst_imbalance, 1e-6);
  // The pressure rows' sum is the flux imbalance (rigid wall: Q_wall = 0):
  // measured 1.3e-11 of Q_in apart (the sum is of b - A dx, whose pressure
  // rows cancel from entries ~1e4 times larger), 1e-5 of the tolerance.
  EXPECT_LT(on.worst_mismatch, 1e-10);
}
