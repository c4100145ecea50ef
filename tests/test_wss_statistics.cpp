// TAWSS, OSI and RRT of WallShearStressStatistics against hand values: a
// WSS history per node of known time integrals, accumulated over a window
// that cuts the first and last steps (rectangle rule on each step's overlap).
// ctest-ranks: 1 2
// ctest-libs: anxfsi_fluid anxfsi_core
#include "anxfsi/fluid/wall_shear_stress_statistics.h"
#include "fluid_newtonian_newton.h"
#include <cmath>
#include <dolfinx/fem/utils.h>
#include <dolfinx/mesh/generation.h>
#include <gtest/gtest.h>

namespace
{
using dolfinx::fem::Function;
using dolfinx::fem::FunctionSpace;

/// The WSS at a node of coordinate x in step k: along x for x0 < 1/2 (a
/// steady direction, whose size alternates 3, 1, 3, ...), reversing
/// (+3, -3, ...) elsewhere.
std::array<double, 3> wss(const double* x, int k)
{
  if (x[0] < 0.5)
    return {k % 2 ? 3.0 : 1.0, 0, 0};
  return {0, k % 2 ? 3.0 : -3.0, 0};
}

TEST(WallShearStressStatistics, TawssOsiRrtOfAKnownHistory)
{
  auto mesh = std::make_shared<dolfinx::mesh::Mesh>(dolfinx::mesh::create_box(
      MPI_COMM_WORLD, {{{0, 0, 0}, {1, 1, 1}}}, {3, 2, 2},
      dolfinx::mesh::CellType::tetrahedron, dolfinx::mesh::GhostMode::none));
  auto V = std::make_shared<FunctionSpace>(dolfinx::fem::create_functionspace(
      functionspace_form_fluid_newtonian_newton_M_wall, "v_0", mesh));
  auto Q = std::make_shared<FunctionSpace>(dolfinx::fem::create_functionspace(
      functionspace_form_fluid_newtonian_newton_m_p, "v_0", mesh));

  // Window [0.5, 4.5] dt over steps (k - 1, k] dt, k = 1..5: weights 1/2,
  // 1, 1, 1, 1/2 of dt. Steady node: int |tau| = (3/2 + 1 + 3 + 1 + 3/2) dt
  // = 8 dt = int tau; reversing node: int |tau| = 12 dt, int tau = (3/2 -
  // 3 + 3 - 3 + 3/2) dt = 0.
  const double dt = 0.01;
  anxfsi::fluid::WallShearStressStatistics stats(V, Q, 0.5 * dt, 4.5 * dt);
  Function<double> tau(V);
  const std::vector<double> x = V->tabulate_dof_coordinates(false);
  for (int k = 1; k <= 6; ++k)
  {
    std::span<double> t = tau.x()->mutable_array();
    for (std::size_t i = 0; i < t.size() / 3; ++i)
    {
      const auto w = wss(&x[3 * i], k);
      for (int c = 0; c < 3; ++c)
        t[3 * i + c] = w[c];
    }
    stats.accumulate(tau, k * dt, dt); // step 6 lies outside the window
  }
  EXPECT_NEAR(stats.accumulated_time(), 4 * dt, 1e-15);

  auto tawss = stats.tawss(), osi = stats.osi(), rrt = stats.rrt();
  EXPECT_EQ(rrt->name, "RRT");
  const std::vector<double> xq = Q->tabulate_dof_coordinates(false);
  std::span<const double> a = tawss->x()->array(), o = osi->x()->array(),
                          r = rrt->x()->array();
  for (std::size_t q = 0; q < a.size(); ++q)
  {
    const bool steady = xq[3 * q] < 0.5;
    // Steady: TAWSS 8 dt / 4 dt = 2 Pa, OSI 0, RRT = 1 / ((1 - 0) 2) = 1/2.
    // Reversing: TAWSS 3 Pa, OSI 1/2, RRT unbounded: written as 0.
    EXPECT_NEAR(a[q], steady ? 2.0 : 3.0, 1e-12) << "node " << q;
    EXPECT_NEAR(o[q], steady ? 0.0 : 0.5, 1e-12) << "node " << q;
    EXPECT_NEAR(r[q], steady ? 0.5 : 0.0, 1e-12) << "node " << q;
    if (steady)
    {
      EXPECT_NEAR(r[q], 1 / ((1 - 2 * o[q]) * a[q]), 1e-12);
    }
  }
}
} // namespace
