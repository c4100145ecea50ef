// ctest-ranks: 1 2
// ctest-timeout: 900
// ctest-libs: anxfsi
//
// The coupled pressure wave with the P2-P1 Taylor-Hood fluid
// (fluid.velocity_degree = 2) and the case's P2 wall on the tiny tube for
// a few steps, on 1 and 2 ranks, against values stored from the first
// serial run: the fluid's P2 wall dofs get the vertex velocity interpolated
// (edge midpoints the mean of their ends), the wall gets the P2 force
// restricted to the vertices by the transpose. The tolerance (1e-7
// relative) is the coupling tolerance's order (1e-12 m against ~1e-6 m);
// the 2-rank run matched the serial one to 3e-9 (Q_in) when recorded.
#include "anxfsi/app/domain_source.h"
#include "anxfsi/app/run_case.h"
#include "anxfsi/fsi/fsi_run.h"
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>

using namespace anxfsi;

namespace
{
constexpr int steps = 3;
// After each step (dt = 0.05 ms, BDF2 fluid, IQN-ILS, tolerance 1e-12 m),
// serial, first recorded at the commit that added the coupled P2 fluid
// (2026-12-24): max |u| over the Γ_FSI vertices [m] and the inflow
// Q_in [m^3/s] (the pressure inlet's, the fluid's own response).
constexpr double stored_max_displacement[steps] = {
    1.261912872e-06, 3.106056609e-06, 5.556260383e-06};
constexpr double stored_q_in[steps] = {1.633679574e-06, 3.187979390e-06,
                                       4.743669995e-06};

std::vector<fsi::FsiStepRecord> run()
{
  int size;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const std::string cache =
      ANXFSI_BINARY_DIR "/tests/mesh-cache-np" + std::to_string(size);
  config::Case c = config::parse_case(
      ANXFSI_SOURCE_DIR "/cases/pressure_wave_C.toml",
      {"mesh.level=tiny", "time.t_end=" + std::to_string(steps * 5e-5),
       "fluid.velocity_degree=2", "output.fields=[]",
       "output.directory=\"" ANXFSI_BINARY_DIR "/tests/fsi_pw_p2_fluid_" +
           std::to_string(size) + "\"",
       "mesh.cache_dir=\"" + cache + "\""});
  Domain d = app::load_domain(MPI_COMM_WORLD, c);
  return app::run_coupled(d, c);
}
} // namespace

TEST(FsiPressureWaveP2Fluid, TaylorHoodFluidAgainstStoredValues)
{
  const auto records = run();
  ASSERT_EQ(records.size(), std::size_t(steps));
  int rank;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  for (int n = 0; n < steps; ++n)
  {
    const fsi::FsiStepRecord& r = records[n];
    if (rank == 0)
      std::printf("step %d: max|u| %.9e m, Q_in %.9e m^3/s (%d sub-it.); "
                  "stored %.9e m, %.9e m^3/s\n",
                  n + 1, r.max_displacement, r.q_in, r.sub_iterations,
                  stored_max_displacement[n], stored_q_in[n]);
    EXPECT_LT(r.residual, 1e-12);
    EXPECT_NEAR(r.max_displacement, stored_max_displacement[n],
                1e-7 * stored_max_displacement[n]);
    EXPECT_NEAR(r.q_in, stored_q_in[n], 1e-7 * stored_q_in[n]);
  }
}
