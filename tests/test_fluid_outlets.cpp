// ctest-ranks: 1 2
// ctest-timeout: 300
// ctest-libs: anxfsi_fluid anxfsi_core anxfsi_meshing
//
// Two outlets, each its own resistance, met implicitly (issue #34, item 4),
// on a Y bifurcation the test meshes itself (y_bifurcation.h) and reads
// back from its .msh with named physical groups. Steady Newtonian flow at
// Re ~ 4 (Stokes-like): the flow split against the 0D prediction from the
// resistances plus each branch's Poiseuille resistance, mass conservation
// to 1e-6, and each outlet's law P_k = R_k Q_k met by the traction (the
// mean pressure of its section); then the semi-implicit scheme run to the
// same steady state.
#include "anxfsi/core/tags.h"
#include "anxfsi/fluid/navier_stokes.h"
#include "meshing/gmsh_model.h"
#include "y_bifurcation.h"
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>

using namespace anxfsi;
using namespace anxfsi::fluid;

namespace
{
/// printf on rank 0.
template <typename... A>
void print(const char* format, A... args)
{
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0)
    std::printf(format, args...);
}

constexpr double mu = 0.0035, rho = 1000, flow_rate = 2e-8; // SI; Re ~ 4
constexpr double r1 = 5e8, r2 = 1e9;                        // [Pa s/m^3]

const test::YBifurcation geometry;

/// The Y mesh [m], written and read back as a .msh on rank 0.
TaggedMesh y_mesh()
{
  const std::filesystem::path file = std::filesystem::path(ANXFSI_BINARY_DIR) /
                                     "tests" / "outlets" / "y_bifurcation.msh";
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  TetMesh fluid;
  if (rank == 0)
  {
    geometry.write(file);
    fluid = split_fluid_solid(meshing::read_gmsh(file)).fluid;
  }
  return distribute(MPI_COMM_WORLD, fluid, 1e-3);
}

FluidParameters two_resistances(FluidScheme scheme)
{
  FluidParameters p;
  p.scheme = scheme;
  p.set_viscosity_law("newtonian", {{"viscosity", mu}});
  p.rho = rho;
  p.outlet.p0 = 0;
  p.outlet.resistance = r1;
  OutletLaw second = p.outlet;
  second.resistance = r2;
  p.further_outlets = {second};
  p.newton_rtol = 1e-11;
  p.krylov_rtol = 1e-12;
  if (scheme == FluidScheme::newton)
    p.schur_preconditioner = SchurPreconditioner::selfp; // steady
  return p;
}

struct Outcome
{
  double q_in, q[2], p[2], p_mean[2];
};

Outcome outcome_of(const NavierStokes& ns)
{
  Outcome o{ns.inlet_flow_rate(), {}, {}, {}};
  for (int k = 0; k < 2; ++k)
  {
    o.q[k] = ns.outlet_flow_rate(k);
    o.p[k] = ns.outlet_pressure(k);
    o.p_mean[k] = ns.mean_outlet_pressure(k);
  }
  return o;
}

/// Mass balance and the laws, printed and checked.
void check_laws(const Outcome& o, const char* what)
{
  const double imbalance = std::abs(o.q_in - o.q[0] - o.q[1]) / o.q_in;
  print("%s: Q_in %.8e, Q_1 %.8e, Q_2 %.8e m^3/s, |Q_in - sum Q_k| / "
        "Q_in = %.2e\n",
        what, o.q_in, o.q[0], o.q[1], imbalance);
  EXPECT_LT(imbalance, 1e-6);
  const double r[2] = {r1, r2};
  for (int k = 0; k < 2; ++k)
  {
    const double law = r[k] * o.q[k];
    print("  outlet_%d: P %.8f Pa, R Q %.8f Pa (|P - R Q| / P %.1e), "
          "mean section pressure %.6f Pa\n",
          k + 1, o.p[k], law, std::abs(o.p[k] - law) / law, o.p_mean[k]);
    EXPECT_LT(std::abs(o.p[k] - law), 1e-10 * law);
    // The traction -P_k n on outlet k alone: its section's mean pressure
    // (the do-nothing condition, p = P_k up to mu du_n/dn, which fully
    // developed flow does not have; measured 1.1 % and 0.5 %). A mix-up of
    // the outlets' P would be off by |P_1 - P_2| / P ~ 8 % here.
    EXPECT_LT(std::abs(o.p_mean[k] - o.p[k]), 0.03 * o.p[k]);
  }
}
} // namespace

TEST(FluidOutlets, SteadyFlowSplitOfTwoResistances)
{
  const TaggedMesh y = y_mesh();
  NavierStokes ns(y, two_resistances(FluidScheme::newton));
  ASSERT_EQ(ns.num_outlets(), 2);
  ns.set_inflow_rate([](double) { return flow_rate; });
  const StepReport report = ns.solve_steady();
  ASSERT_TRUE(report.converged);
  const Outcome o = outcome_of(ns);
  check_laws(o, "steady, Newton");

  // 0D: both branches leave the junction pressure P_j, and P_j - 0 =
  // (R_k + R_pois,k) Q_k; so Q_1 / Q = (R_2 + Rp_2) / (sum of both).
  const double rp1 = geometry.poiseuille_resistance(0, mu),
               rp2 = geometry.poiseuille_resistance(1, mu);
  const double share = (r2 + rp2) / (r1 + rp1 + r2 + rp2);
  const double measured = o.q[0] / o.q_in;
  print("Poiseuille resistances of the branches %.4e, %.4e Pa s/m^3; "
        "outlet_1's share: predicted %.5f, measured %.5f (%.2f %%); "
        "without the branches %.5f; %d Newton, %d Krylov iterations, "
        "%lld dofs\n",
        rp1, rp2, share, measured, 100 * (measured - share) / share,
        r2 / (r1 + r2), report.newton_iterations, report.krylov_iterations,
        static_cast<long long>(ns.num_dofs()));
  // The 0D model leaves out the junction and the ends of the branches
  // inside the ball and the trunk (lengths uncertain by ~ one radius,
  // 15 % of R_pois, i.e. ~ 1.5 % of the share) and the coarse mesh's
  // P1 error in R_pois (~ 10 %, 1 % of the share); measured: 0.1 %.
  EXPECT_NEAR(measured, share, 0.01 * share);
  // The branches' own resistance is seen: without it the share would be
  // 2/3, 2.5 % above the prediction.
  const double outlets_only = r2 / (r1 + r2);
  EXPECT_LT(std::abs(measured - share), 0.25 * std::abs(outlets_only - share));
}

TEST(FluidOutlets, SemiImplicitStepsMeetTheLawsInTheirOneSolve)
{
  const TaggedMesh y = y_mesh();
  NavierStokes steady(y, two_resistances(FluidScheme::newton));
  steady.set_inflow_rate([](double) { return flow_rate; });
  steady.solve_steady();
  const Outcome target = outcome_of(steady);

  // Viscous time r^2 / nu ~ 0.2 s: after 0.6 s the start is forgotten.
  NavierStokes ns(y, two_resistances(FluidScheme::semi_implicit));
  ns.set_inflow_rate([](double) { return flow_rate; });
  const double dt = 0.02;
  StepReport report;
  for (int n = 1; n <= 30; ++n)
  {
    report = ns.step(n * dt, dt);
    EXPECT_EQ(report.newton_iterations, 1) << "one linear solve per step";
  }
  const Outcome o = outcome_of(ns);
  check_laws(o, "semi-implicit, t = 0.6 s");
  for (int k = 0; k < 2; ++k)
  {
    print("  outlet_%d: Q %.8e (steady %.8e), relative %.1e\n", k + 1, o.q[k],
          target.q[k], std::abs(o.q[k] / target.q[k] - 1));
    EXPECT_NEAR(o.q[k], target.q[k], 1e-3 * target.q[k]);
  }
  ASSERT_EQ(report.q_outlets.size(), 2u);
  EXPECT_EQ(report.p_outlets[1], o.p[1]);
}
