// ctest-ranks: 1 2
// ctest-libs: anxfsi_fluid anxfsi_meshing
//
// A step's first iterate extrapolated from the two previous levels
// (FluidParameters::extrapolate_first_iterate) with the tolerance still
// relative to |F| at the previous level: the same solution to that
// tolerance in fewer Krylov iterations. Semi-implicit BDF2 on a rigid tube
// under a pulsatile inflow, with and without the extrapolation, side by
// side.
#include "anxfsi/fluid/navier_stokes.h"
#include "test_fluid_tube.h"
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>

using namespace anxfsi;

namespace
{
constexpr double radius = 1e-3, length = 4e-3; // m
constexpr double flow_rate = 1e-7;             // m^3/s
constexpr double period = 0.2;                 // s

/// max |a - b| over the owned and ghost entries of all ranks.
double max_difference(std::span<const double> a, std::span<const double> b)
{
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    m = std::max(m, std::abs(a[i] - b[i]));
  MPI_Allreduce(MPI_IN_PLACE, &m, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return m;
}
} // namespace

TEST(FluidExtrapolatedStart, SameSolutionInFewerKrylovIterations)
{
  TaggedMesh tube = fluid::fluid_tube(radius, length, 0.4e-3);
  fluid::FluidParameters fp;
  fp.viscosity_model = fluid::ViscosityModel::newtonian;
  fp.mu = 3.5e-3;
  fp.outlet.resistance = 2e9;
  fluid::FluidParameters plain = fp;
  plain.extrapolate_first_iterate = false;
  plain.options_prefix = "plain_";
  fluid::NavierStokes extrapolated(tube, fp), reference(tube, plain);
  for (auto* ns : {&extrapolated, &reference})
    ns->set_inflow_rate(
        [](double t)
        { return flow_rate * (1 + 0.5 * std::sin(2 * M_PI * t / period)); });

  const double dt = 2e-3;
  int krylov_extrapolated = 0, krylov_reference = 0;
  double worst = 0;
  for (int n = 1; n <= 12; ++n)
  {
    const fluid::StepReport re = extrapolated.step(n * dt, dt);
    const fluid::StepReport rr = reference.step(n * dt, dt);
    std::span<const double> u = reference.velocity()->x()->array();
    const double u_scale =
        max_difference(u, std::vector<double>(u.size(), 0.0));
    const double du = max_difference(extrapolated.velocity()->x()->array(),
                                     reference.velocity()->x()->array());
    worst = std::max(worst, du / u_scale);
    // Counted once the start from rest has passed (steps 2-4 extrapolate
    // through its impulsive first step).
    if (n > 5)
    {
      krylov_extrapolated += re.krylov_iterations;
      krylov_reference += rr.krylov_iterations;
    }
    if (fluid::root())
      std::printf("step %d: Krylov %d (extrapolated) / %d, |F_0| %.2e / "
                  "%.2e, max |du| / max |u| %.2e\n",
                  n, re.krylov_iterations, rr.krylov_iterations,
                  re.residual_initial, rr.residual_initial, du / u_scale);
  }
  // Both meet |F| <= 1e-8 |F(x_n)|: the velocities agree to ~1e-8.
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(krylov_extrapolated, 0.95 * krylov_reference);
}
