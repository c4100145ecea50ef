// Thick spherical shell (octant with symmetry planes) under quasi-static
// internal pressure up to 40 mmHg: the inner radial displacement against a
// finite-strain 1D radial reference of the same Simo-Taylor/neo-Hookean law,
// on three meshes with observed rates, and the same at nu = 0.499 to show
// the stabilised P1-P1 pair does not lock; then P2-P1 against P1-P1 on the
// same meshes, and P2-P1 at nu = 0.499.
// ctest-libs: anxfsi_solid anxfsi_meshing
// ctest-timeout: 300
// The finest level (0.05 mm) is in test_solid_shell_fine (label long):
// MUMPS on ~60k unknowns takes minutes.
#include "test_solid_shell_reference.h"

using namespace anxfsi;
using namespace anxfsi::test_solid;

TEST(SolidShell, InflationConvergesToRadialReference)
{
  const std::vector<double> errors = convergence_table(0.45, {0.2, 0.1, 0.07});
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_LT(errors[1], errors[0]);
  EXPECT_LT(errors[2], errors[1]);
  EXPECT_LT(errors[2], 5e-3);
}

TEST(SolidShell, NearlyIncompressibleDoesNotLock)
{
  // Locking would show as errors that grow with kappa / mu (here 10.6 at
  // nu = 0.45, 500 at 0.499); the stabilised P1-P1 pair keeps them at the
  // compressible level on the same meshes.
  const std::vector<double> sizes{0.2, 0.1};
  const std::vector<double> compressible = convergence_table(0.45, sizes);
  const std::vector<double> nearly = convergence_table(0.499, sizes);
  for (std::size_t k = 0; k < sizes.size(); ++k)
    EXPECT_LT(nearly[k], 1.5 * compressible[k]) << "mesh size " << sizes[k];
  EXPECT_LT(nearly[1], nearly[0]);
  EXPECT_LT(nearly[1], 5e-3);
}

TEST(SolidShell, QuadraticWallConvergesFasterThanLinear)
{
  // The same meshes with P2-P1 Taylor-Hood. Both pairs sit on the same
  // affine tetrahedra, whose faceted inner sphere is an O(h^2) error of
  // its own: the observed rate is 2 for both (measured 2.05 and 2.01 from
  // 0.2 to 0.1 mm), and P2's gain is its constant, 3.6-3.7x smaller here
  // (P1's constant-strain cells are stiffer). A ratio above 0.35 would
  // mean the quadratic wall lost most of that.
  const std::vector<double> sizes{0.2, 0.1};
  const std::vector<double> linear = convergence_table(0.45, sizes, 1);
  const std::vector<double> quadratic = convergence_table(0.45, sizes, 2);
  for (std::size_t k = 0; k < sizes.size(); ++k)
    EXPECT_LT(quadratic[k], 0.35 * linear[k]) << "mesh size " << sizes[k];
  EXPECT_LT(quadratic[1], quadratic[0]);
}

TEST(SolidShell, QuadraticNearlyIncompressibleDoesNotLock)
{
  // Taylor-Hood is inf-sup stable: no pressure stabilisation, no locking.
  const std::vector<double> sizes{0.2, 0.1};
  const std::vector<double> compressible = convergence_table(0.45, sizes, 2);
  const std::vector<double> nearly = convergence_table(0.499, sizes, 2);
  for (std::size_t k = 0; k < sizes.size(); ++k)
    EXPECT_LT(nearly[k], 1.5 * compressible[k]) << "mesh size " << sizes[k];
  EXPECT_LT(nearly[1], nearly[0]);
}
