// The spherical-shell inflation test of test_solid_shell extended to the
// 0.05 mm mesh (~60k unknowns; minutes with MUMPS), for the rates.
// ctest-labels: long
// ctest-timeout: 1200
// ctest-libs: anxfsi_solid anxfsi_meshing
#include "test_solid_shell_reference.h"

using namespace anxfsi;
using namespace anxfsi::test_solid;

TEST(SolidShellFine, InflationRatesDownTo50Micrometres)
{
  const std::vector<double> errors = convergence_table(0.45, {0.1, 0.07, 0.05});
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_LT(errors[1], errors[0]);
  EXPECT_LT(errors[2], errors[1]);
  EXPECT_LT(errors[2], 1e-3);
}

TEST(SolidShellFine, NearlyIncompressibleOnFinerMeshes)
{
  const std::vector<double> compressible = convergence_table(0.45, {0.07});
  const std::vector<double> nearly = convergence_table(0.499, {0.07});
  EXPECT_LT(nearly[0], 1.5 * compressible[0]);
  EXPECT_LT(nearly[0], 2.5e-3);
}
