// ctest-ranks: 1
// ctest-timeout: 600
// ctest-libs: anxfsi_fluid anxfsi_core anxfsi_meshing
//
// The rigid coarse R geometry with Carreau-Yasuda blood and the benchmark
// outlet: mass is conserved (|Q_in - Q_out| / Q_in < 1 % at every step after
// the inflow ramp) and the resistance law holds at the end of every step.
#include "anxfsi/fluid/inflow_waveform.h"
#include "anxfsi/fluid/navier_stokes.h"
#include "meshing/benchmark_family.h"
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>

using namespace anxfsi;
using namespace anxfsi::fluid;

TEST(FluidAneurysm, MassConservationAndResistanceLaw)
{
  int rank;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  TetMesh whole;
  if (rank == 0)
    whole = meshing::mesh_aneurysm({}, meshing::aneurysm_sizes("coarse"));
  DomainMeshes parts = split_fluid_solid(whole);
  TaggedMesh fluid = distribute(MPI_COMM_WORLD, parts.fluid, 1e-3);

  FluidParameters p; // Carreau-Yasuda blood, benchmark outlet
  p.bdf_order = 2;
  p.scheme = FluidScheme::newton;
  p.outlet.p0 = -3683.0;
  p.outlet.resistance = 2.246e9;
  NavierStokes solver(fluid, p);
  // A short ramp, so that a few steps reach the periodic regime.
  InflowWaveform::Fourier f;
  f.ramp = 0.02;
  const InflowWaveform inflow = InflowWaveform::benchmark(f);
  solver.set_inflow_rate([&](double t) { return inflow(t); });

  const double dt = 5e-3;
  double worst = 0;
  for (int n = 1; n <= 8; ++n)
  {
    const double t = n * dt;
    const StepReport r = solver.step(t, dt);
    ASSERT_TRUE(r.converged) << "step " << n;
    const double law = p.outlet.p0 + p.outlet.resistance * r.q_out;
    EXPECT_NEAR(r.p_out, law, 1e-9 * std::abs(law));
    EXPECT_NEAR(r.q_in, inflow(t), 1e-9 * inflow(t));
    const double imbalance = std::abs(r.q_in - r.q_out) / r.q_in;
    if (t > f.ramp)
      worst = std::max(worst, imbalance);
    if (rank == 0)
      std::printf("t = %.3f s  Q_in %.6e  Q_out %.6e m^3/s  |dQ|/Q %.2e  "
                  "P_out %.2f Pa  Newton %d\n",
                  t, r.q_in, r.q_out, imbalance, r.p_out, r.newton_iterations);
  }
  EXPECT_LT(worst, 0.01);
}
