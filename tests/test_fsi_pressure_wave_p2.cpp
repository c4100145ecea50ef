// ctest-ranks: 1 2
// ctest-timeout: 900
// ctest-libs: anxfsi
//
// The coupled pressure wave with the quadratic wall (solid.displacement_degree
// = 2) on the tiny tube for a few steps, on 1 and 2 ranks, against values
// stored from the first serial run of the P2 wall: the P1 fluid meets the
// P2 wall at its vertices (displacement to the fluid, nodal forces to the
// P2 load through InterfaceLoadTransfer). The 2-rank run matched the
// serial one to all 10 printed digits; the tolerance (1e-7 relative, ~1e-13
// m) is the coupling tolerance's order.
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
// max |u| over the Γ_FSI vertices [m] after each step (dt = 0.05 ms,
// IQN-ILS, tolerance 1e-12 m), serial, default fluid scheme
// (semi_implicit). Recorded again when the P2 wall's stress terms went
// from quadrature degree 4 to 2 (b84dbdf, 2026-12-17): the values moved by 8e-6
// relative (from 1.194720870e-06, 3.014324862e-06, 5.420689429e-06).
constexpr double stored_max_displacement[steps] = {
    1.194730422e-06, 3.014353612e-06, 5.420732793e-06};

std::vector<fsi::FsiStepRecord> run()
{
  int size;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const std::string cache =
      ANXFSI_BINARY_DIR "/tests/mesh-cache-np" + std::to_string(size);
  config::Case c = config::parse_case(
      ANXFSI_SOURCE_DIR "/cases/pressure_wave_C.toml",
      // BDF1 fluid: the stored values were recorded with it.
      {"mesh.level=tiny", "time.t_end=" + std::to_string(steps * 5e-5),
       "fluid.bdf_order=1", "solid.displacement_degree=2", "output.fields=[]",
       "output.directory=\"" ANXFSI_BINARY_DIR "/tests/fsi_pw_p2_" +
           std::to_string(size) + "\"",
       "mesh.cache_dir=\"" + cache + "\""});
  Domain d = app::load_domain(MPI_COMM_WORLD, c);
  return app::run_coupled(d, c);
}
} // namespace

TEST(FsiPressureWaveP2, QuadraticWallAgainstStoredValues)
{
  const auto records = run();
  ASSERT_EQ(records.size(), std::size_t(steps));
  int rank;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  for (int n = 0; n < steps; ++n)
  {
    const fsi::FsiStepRecord& r = records[n];
    if (rank == 0)
      std::printf("step %d: max|u| %.9e m (%d sub-it.), stored %.9e m\n", n + 1,
                  r.max_displacement, r.sub_iterations,
                  stored_max_displacement[n]);
    EXPECT_LT(r.residual, 1e-12);
    EXPECT_NEAR(r.max_displacement, stored_max_displacement[n],
                1e-7 * stored_max_displacement[n]);
  }
}
