// ctest-ranks: 1 2
// ctest-timeout: 300
// ctest-libs: anxfsi_fluid anxfsi_core anxfsi_meshing anxfsi_checkpoint
//
// The three-element Windkessel (RCR) outlet, P = P_c + R_p Q with
// C dP_c/dt = Q - (P_c - P_d)/R_d, on a rigid tube fed a constant inflow
// from rest:
// - discrete: each step's P is the 0D recursion (BDF1, then BDF2, the
//   flow's own coefficients) driven by that step's Q_out, to round-off:
//   the law is met implicitly, with no lag of a step;
// - continuous: P(t) converges to the ODE's solution
//   R_p Q + P_d + R_d Q (1 - exp(-t/tau)) at second order in dt;
// - a restart from a checkpoint continues P bit for bit (P_c is state).
#include "anxfsi/checkpoint/checkpoint.h"
#include "anxfsi/fluid/navier_stokes.h"
#include "test_fluid_tube.h"
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <gtest/gtest.h>
#include <vector>

using namespace anxfsi;
using namespace anxfsi::fluid;

namespace
{
constexpr double radius = 1e-3, length = 4e-3; // [m]
constexpr double flow_rate = 1.5e-7;           // [m^3/s]
// Downstream bed: tau = R_d C = 0.05 s; P_d nonzero so that a lost
// offset shows.
constexpr double r_p = 2e8, r_d = 2e9, capacitance = 2.5e-11, p_d = 500.0;
constexpr double tau = r_d * capacitance, t_end = 2 * tau;

FluidParameters windkessel()
{
  FluidParameters p;
  p.set_viscosity_law("newtonian", {{"viscosity", 0.004}});
  p.outlet.resistance = r_p;
  p.outlet.p0 = p_d;
  p.outlet.capacitance = capacitance;
  p.outlet.distal_resistance = r_d;
  p.outlet.initial_pressure = p_d; // discharged
  return p;
}

struct Level
{
  double t, q_out, p_out, p_c;
};

/// Steps from rest to `t_end` (`steps` steps); `checkpoint_at` > 0 writes a
/// checkpoint there and continues from it in a new solver.
std::vector<Level> run(const TaggedMesh& tube, int steps, int checkpoint_at = 0)
{
  const double dt = t_end / steps;
  std::vector<Level> levels;
  auto solver = std::make_unique<NavierStokes>(tube, windkessel());
  solver->set_inflow_rate([](double) { return flow_rate; });
  for (int n = 1; n <= steps; ++n)
  {
    const double t = n * dt;
    const StepReport r = solver->step(t, dt);
    levels.push_back(
        {t, r.q_out, r.p_out, solver->outlet_capacitor_pressure()});
    if (n == checkpoint_at)
    {
      const auto file =
          std::filesystem::temp_directory_path() / "anxfsi_windkessel.h5";
      {
        checkpoint::Writer w(MPI_COMM_WORLD, file, "windkessel");
        solver->write_checkpoint(w, "fluid/");
        w.commit();
      }
      solver = std::make_unique<NavierStokes>(tube, windkessel());
      solver->set_inflow_rate([](double) { return flow_rate; });
      checkpoint::Reader r(MPI_COMM_WORLD, file);
      solver->read_checkpoint(r, "fluid/");
    }
  }
  return levels;
}

double exact_pressure(double t, double q)
{
  return r_p * q + p_d + r_d * q * (1 - std::exp(-t / tau));
}
} // namespace

TEST(FluidWindkessel, MeetsTheDiscreteLawAndConvergesToTheOde)
{
  const TaggedMesh tube = fluid_tube(radius, length, radius / 3);
  const double scale = r_d * flow_rate; // the capacitor's charge [Pa]
  std::vector<double> errors;
  for (int steps : {10, 20, 40, 80})
  {
    const double dt = t_end / steps;
    const std::vector<Level> levels = run(tube, steps);
    // The 0D recursion, driven by the solver's own Q_out.
    double pc_n = p_d, pc_nm1 = p_d, discrete = 0, error = 0, mass = 0;
    for (std::size_t n = 0; n < levels.size(); ++n)
    {
      const Level& l = levels[n];
      // BDF1 for the first step, BDF2 (constant dt) after.
      const double b0 = n == 0 ? 1 / dt : 1.5 / dt;
      const double history =
          n == 0 ? -pc_n / dt : (-2 * pc_n + 0.5 * pc_nm1) / dt;
      const double pc = (l.q_out + p_d / r_d - capacitance * history) /
                        (capacitance * b0 + 1 / r_d);
      discrete =
          std::max(discrete, std::abs(l.p_out - (pc + r_p * l.q_out)) / scale);
      discrete = std::max(discrete, std::abs(l.p_c - pc) / scale);
      pc_nm1 = pc_n;
      pc_n = pc;
      error = std::max(
          error, std::abs(l.p_out - exact_pressure(l.t, flow_rate)) / scale);
      mass = std::max(mass, std::abs(l.q_out - flow_rate) / flow_rate);
    }
    errors.push_back(error);
    if (root())
      std::printf("dt = %.4f s (dt/tau = %.2f): P(t_end) = %.4f Pa "
                  "(ODE %.4f); max |P - 0D recursion|/(R_d Q) = %.1e, "
                  "max |P - ODE|/(R_d Q) = %.3e, max |Q_out - Q_in|/Q_in = "
                  "%.1e\n",
                  dt, dt / tau, levels.back().p_out,
                  exact_pressure(t_end, flow_rate), discrete, error, mass);
    EXPECT_LT(discrete, 1e-10);
  }
  // BDF2 after one BDF1 step: second order, approached from below at
  // these dt/tau (0.2 to 0.025).
  std::vector<double> rates;
  for (std::size_t i = 1; i < errors.size(); ++i)
    rates.push_back(std::log2(errors[i - 1] / errors[i]));
  if (root())
    std::printf("observed order: %.2f, %.2f, %.2f\n", rates[0], rates[1],
                rates[2]);
  EXPECT_GT(rates.back(), 1.8);
  EXPECT_GT(rates.back(), rates.front());
  EXPECT_LT(errors.back(), 1e-3);
}

TEST(FluidWindkessel, RestartContinuesTheCapacitorPressure)
{
  const TaggedMesh tube = fluid_tube(radius, length, radius / 3);
  const std::vector<Level> straight = run(tube, 8);
  const std::vector<Level> restarted = run(tube, 8, 4);
  double difference = 0;
  for (std::size_t n = 0; n < straight.size(); ++n)
    difference =
        std::max(difference, std::abs(straight[n].p_out - restarted[n].p_out));
  if (root())
    std::printf("max |P(straight) - P(restarted)| = %.3e Pa\n", difference);
  // Each step starts its preconditioner afresh, so a restart repeats the
  // straight run's solves.
  EXPECT_LT(difference, 1e-9 * r_d * flow_rate);
}
