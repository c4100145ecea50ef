// ctest-ranks: 1 2
// ctest-timeout: 300
// ctest-libs: anxfsi_fluid anxfsi_core anxfsi_meshing
//
// The fluid solver gives the same QoIs on any number of ranks: a few BDF2
// steps of Carreau-Yasuda flow through a tube with the resistance outlet,
// solved on all ranks and on rank 0 alone with the default (iterative,
// partition-dependent) linear solver. The QoIs must agree to the solver
// tolerance. Both schemes with P1, and the semi-implicit P2-P1 Taylor-Hood.
#include "anxfsi/fluid/navier_stokes.h"
#include "meshing/benchmark_family.h"
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>

using namespace anxfsi;
using namespace anxfsi::fluid;

namespace
{
constexpr double radius = 1e-3, length = 4e-3; // [m]
constexpr int steps = 4;
constexpr double dt = 5e-3; // [s]
constexpr int num_qois = 4;
const char* qoi_names[num_qois] = {"Q_out", "P_out", "mean inlet p",
                                   "max |WSS|"};

/// Per step: Q_out [m^3/s], P_out [Pa], mean inlet pressure [Pa] and the
/// largest nodal WSS magnitude [Pa].
/// A scheme and a velocity degree.
struct Discretisation
{
  FluidScheme scheme;
  int velocity_degree;
};

std::vector<std::array<double, num_qois>>
run(MPI_Comm comm, const TetMesh& on_root, Discretisation d)
{
  FluidParameters p; // Carreau-Yasuda blood
  p.bdf_order = 2;
  p.scheme = d.scheme;
  p.velocity_degree = d.velocity_degree;
  p.outlet.p0 = -3683.0;
  p.outlet.resistance = 2.246e9;
  // Tight enough that the partition-dependent Krylov error is far below the
  // tolerance. Both fluid schemes.
  p.newton_rtol = 1e-11;
  p.krylov_rtol = 1e-10;
  NavierStokes solver(distribute(comm, on_root, 1e-3), p);
  // Rising flow, Re ~ 60 at the end: convection and shear thinning matter.
  solver.set_inflow_rate([](double t) { return 2e-7 * (1 + 100 * t); });
  NavierStokes::Function wss(solver.vertex_velocity_space());
  std::vector<std::array<double, num_qois>> qois;
  for (int n = 1; n <= steps; ++n)
  {
    const StepReport r = solver.step(n * dt, dt);
    EXPECT_TRUE(r.converged);
    solver.compute_wall_shear_stress(wss);
    std::span<const double> w = wss.x()->array();
    double wss_max = 0;
    for (std::size_t i = 0; i + 2 < w.size(); i += 3)
      wss_max = std::max(wss_max, std::hypot(w[i], w[i + 1], w[i + 2]));
    MPI_Allreduce(MPI_IN_PLACE, &wss_max, 1, MPI_DOUBLE, MPI_MAX, comm);
    qois.push_back({r.q_out, r.p_out, solver.mean_inlet_pressure(), wss_max});
  }
  return qois;
}
} // namespace

class FluidParallel : public testing::TestWithParam<Discretisation>
{
};

INSTANTIATE_TEST_SUITE_P(
    Schemes, FluidParallel,
    testing::Values(Discretisation{FluidScheme::newton, 1},
                    Discretisation{FluidScheme::semi_implicit, 1},
                    Discretisation{FluidScheme::semi_implicit, 2}),
    [](const auto& info)
    {
      return std::string(info.param.scheme == FluidScheme::newton
                             ? "newton"
                             : "semi_implicit") +
             (info.param.velocity_degree == 2 ? "_p2" : "");
    });

TEST_P(FluidParallel, SameQuantitiesOnAllRanksAndOnOne)
{
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  TetMesh tube;
  if (rank == 0)
    tube = meshing::mesh_tube({radius * 1e3, length * 1e3, 0.0},
                              meshing::fluid_tube_sizes(0.5 * radius * 1e3));
  const auto parallel = run(MPI_COMM_WORLD, tube, GetParam());
  std::vector<std::array<double, num_qois>> alone(steps);
  if (rank == 0)
    alone = run(MPI_COMM_SELF, tube, GetParam());
  MPI_Bcast(alone.data(), steps * num_qois, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  for (int k = 0; k < num_qois; ++k)
  {
    double worst = 0;
    for (int n = 0; n < steps; ++n)
      worst = std::max(worst, std::abs(parallel[n][k] - alone[n][k]) /
                                  std::abs(alone[n][k]));
    if (rank == 0)
      std::printf("%-13s last step: %d ranks %.12e, 1 rank %.12e; worst rel. "
                  "difference %.2e\n",
                  qoi_names[k], size, parallel[steps - 1][k],
                  alone[steps - 1][k], worst);
    EXPECT_LT(worst, 1e-8) << qoi_names[k];
  }
}
