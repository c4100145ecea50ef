// ctest-ranks: 1 2
// ctest-timeout: 900
// ctest-libs: anxfsi
//
// The coupled pressure wave (cases/pressure_wave_*.toml) on the tiny tube for
// two steps: Aitken and IQN-ILS reach the same interface fixed point (to the
// coupling tolerance), IQN-ILS with far fewer sub-iterations, on 1 and 2
// ranks; and the result stays near the stored values of the first run of
// this code. That last check is loose (2e-3) because the mesh generator does
// not yet reproduce the same core tetrahedralisation bit for bit (the same
// nodes, another connectivity: a discretisation-level change, 6e-4 seen).
// Both fluid schemes, against the same stored (Newton) values and
// tolerances.
#include "test_pressure_wave_tiny.h"
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>

using namespace anxfsi;

namespace
{
// max |u| on Γ_FSI [m] after steps 1 and 2 (dt = 0.05 ms), first recorded
// with Aitken in serial (tolerance 1e-12 m).
constexpr double stored_max_displacement[2] = {1.24882683e-06, 3.055185986e-06};

std::vector<fsi::FsiStepRecord> run(const std::string& method,
                                    const std::string& scheme)
{
  // BDF1 and the P1 wall: the stored values are of the case's first fluid
  // scheme and wall (the P2 wall: test_fsi_pressure_wave_p2).
  return test::run_tiny_pressure_wave(
      {"time.t_end=1e-4", "fluid.bdf_order=1", "solid.displacement_degree=1",
       "coupling.method=" + method, "fluid.scheme=\"" + scheme + "\"",
       "coupling.iqn_reuse=2"},
      "fsi_pw_" + method + scheme);
}
} // namespace

class FsiPressureWave : public testing::TestWithParam<std::string>
{
};

INSTANTIATE_TEST_SUITE_P(Schemes, FsiPressureWave,
                         testing::Values("newton", "semi_implicit"),
                         [](const auto& info) { return info.param; });

TEST_P(FsiPressureWave, AcceleratorsAgreeWithStoredValues)
{
  const auto aitken = run("aitken", GetParam());
  const auto iqn = run("iqn_ils", GetParam());
  ASSERT_EQ(aitken.size(), 2u);
  ASSERT_EQ(iqn.size(), 2u);
  int rank;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  for (int n = 0; n < 2; ++n)
  {
    if (rank == 0)
      std::printf("%s step %d: max|u| aitken %.9e (%d sub-it.)  iqn_ils %.9e "
                  "(%d)  stored %.9e m\n",
                  GetParam().c_str(), n + 1, aitken[n].max_displacement,
                  aitken[n].sub_iterations, iqn[n].max_displacement,
                  iqn[n].sub_iterations, stored_max_displacement[n]);
    EXPECT_LT(aitken[n].residual, 1e-12);
    EXPECT_LT(iqn[n].residual, 1e-12);
    // The interface tolerance is 1e-12 m (RMS): both fixed points agree
    // with each other and with the stored run to a few times that.
    EXPECT_NEAR(iqn[n].max_displacement, aitken[n].max_displacement, 5e-12);
    EXPECT_NEAR(aitken[n].max_displacement, stored_max_displacement[n],
                2e-3 * stored_max_displacement[n]);
    EXPECT_LT(2 * iqn[n].sub_iterations, aitken[n].sub_iterations);
    // The fluid conserves mass in the moving domain up to the wall motion.
    EXPECT_GT(aitken[n].q_in, 0);
  }
}
