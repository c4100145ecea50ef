// ctest-ranks: 1 2
// ctest-timeout: 600
// ctest-libs: anxfsi_fluid anxfsi_core anxfsi_meshing
//
// The two WSS recoveries (FluidParameters::wss_recovery) against exact tube
// flows on meshes with a boundary layer whose first layer and total
// thickness scale with h (fluid_tube_with_layer): steady Poiseuille and
// Womersley at alpha = 4 and 8 (at the peak WSS), three levels each, with
// the relative L2 error on the whole wall and the nodal RMS error on the
// middle half of the tube (away from the inlet/outlet rims, where the
// boundary flux falls back to the projection). The observed rates are
// pinned; the uniform-pressure case checks the normal part is removed
// exactly, and the committed step's residual (after advance) against the
// solved one. The P2-P1 Taylor-Hood velocity (velocity_degree = 2): the
// same Poiseuille (its velocity error too) and Womersley alpha = 4 studies
// on two levels, with the DOFs to compare P1 and P2 at equal cost.
#include "anxfsi/fluid/analytic_flows.h"
#include "anxfsi/fluid/navier_stokes.h"
#include "anxfsi/fluid/verification_errors.h"
#include "test_fluid_tube.h"
#include <cmath>
#include <cstdio>
#include <dolfinx/common/Timer.h>
#include <gtest/gtest.h>
#include <numbers>

using namespace anxfsi;
using namespace anxfsi::fluid;

namespace
{
constexpr double radius = 1e-3, rho = 1000, mu = 0.004; // [m], SI
constexpr std::array<WssRecovery, 2> recoveries{WssRecovery::projection,
                                                WssRecovery::boundary_flux};

/// Errors of one recovered WSS against the uniform axial exact value tau.
struct WssError
{
  double wall = 0;     ///< relative L2 error over Γ_FSI
  double interior = 0; ///< relative nodal RMS error, length/4 < z < 3/4 length
};

WssError wss_error(const NavierStokes& solver, WssRecovery recovery, double tau,
                   double length, double h)
{
  NavierStokes::Function wss(solver.vertex_velocity_space());
  solver.compute_wall_shear_stress(wss, recovery);
  WssError e;
  e.wall = relative_wss_error(wss, *solver.domain().facet_tags, {0, 0, tau});
  auto V = solver.vertex_velocity_space();
  const std::vector<double> x = V->tabulate_dof_coordinates(false);
  std::span<const double> w = wss.x()->array();
  double local[2] = {0, 0}, sum[2];
  for (std::int32_t i = 0; i < V->dofmap()->index_map->size_local(); ++i)
  {
    const double* xi = &x[3 * i];
    // Tolerances: dof coordinates are evaluated in some cell of each rank,
    // so a node on a cut plane must not depend on the partition.
    const double tol = 1e-3 * h;
    const bool on_wall = std::hypot(xi[0], xi[1]) > radius - tol;
    if (!on_wall || xi[2] < 0.25 * length - tol || xi[2] > 0.75 * length + tol)
      continue;
    local[0] += std::pow(w[3 * i], 2) + std::pow(w[3 * i + 1], 2) +
                std::pow(w[3 * i + 2] - tau, 2);
    local[1] += 1;
  }
  MPI_Allreduce(local, sum, 2, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  e.interior = std::sqrt(sum[0] / sum[1]) / std::abs(tau);
  return e;
}

/// One mesh level: h, its first layer, the DOFs and each recovery's error.
struct Level
{
  double h = 0;
  std::int64_t dofs = 0;
  std::array<WssError, 2> error;
};

double rate(double e_coarse, double e_fine, double h_coarse, double h_fine)
{
  return std::log(e_coarse / e_fine) / std::log(h_coarse / h_fine);
}

/// Print the table of a study; the rates of the finest pair, per recovery
/// and norm: {projection wall, projection interior, flux wall, flux interior}.
std::array<double, 4> report(const char* flow, const std::vector<Level>& l)
{
  if (root())
  {
    std::printf("%s: WSS error per recovery (rate: against the previous "
                "level)\n%9s %9s %8s | %-30s | %-30s\n",
                flow, "h [m]", "first [m]", "dofs",
                "projection: wall, interior", "boundary_flux: wall, interior");
    for (std::size_t k = 0; k < l.size(); ++k)
    {
      std::printf("%9.3e %9.3e %8ld |", l[k].h, layer_first * l[k].h,
                  static_cast<long>(l[k].dofs));
      for (int r = 0; r < 2; ++r)
      {
        const WssError& e = l[k].error[r];
        auto rt = [&](double WssError::*m) {
          return k ? rate(l[k - 1].error[r].*m, e.*m, l[k - 1].h, l[k].h) : 0.0;
        };
        std::printf(" %.3e %5.2f %.3e %5.2f |", e.wall, rt(&WssError::wall),
                    e.interior, rt(&WssError::interior));
      }
      std::printf("\n");
    }
  }
  const Level &c = l[l.size() - 2], &f = l.back();
  auto fine_rate = [&](int r, double WssError::*m)
  { return rate(c.error[r].*m, f.error[r].*m, c.h, f.h); };
  return {fine_rate(0, &WssError::wall), fine_rate(0, &WssError::interior),
          fine_rate(1, &WssError::wall), fine_rate(1, &WssError::interior)};
}

FluidParameters newtonian(FluidScheme scheme)
{
  FluidParameters p;
  p.scheme = scheme;
  p.set_viscosity_law("newtonian", {{"viscosity", mu}});
  p.rho = rho;
  return p;
}
} // namespace

TEST(FluidWssRecovery, SteadyPoiseuille)
{
  constexpr double length = 2e-3, flow_rate = 1.5e-7; // Re ~ 48
  const PoiseuilleFlow exact{radius, mu, flow_rate};
  std::vector<Level> levels;
  std::array<double, 2> seconds_per_call{0, 0};
  for (int n : {2, 4, 8})
  {
    const double h = radius / n;
    TaggedMesh tube = fluid_tube_with_layer(radius, length, h);
    FluidParameters p = newtonian(FluidScheme::newton); // steady
    p.schur_preconditioner = SchurPreconditioner::selfp;
    NavierStokes solver(tube, p);
    solver.set_inflow_rate([=](double) { return flow_rate; });
    // Newton from the exact field's interpolant: fewer iterations, the
    // same (unique) discrete solution.
    NavierStokes::Function u0(solver.velocity_space());
    u0.interpolate(
        [&](auto&& x) -> xt::xarray<PetscScalar>
        {
          xt::xarray<PetscScalar> v = xt::zeros_like(x);
          for (std::size_t i = 0; i < x.shape(1); ++i)
            v(2, i) = exact.velocity(std::hypot(x(0, i), x(1, i)));
          return v;
        });
    solver.set_velocity(u0);
    const StepReport steady = solver.solve_steady();
    ASSERT_TRUE(steady.converged);
    if (root())
      std::printf("h = %.3e: Newton %d, Krylov %d, %.1f s\n", h,
                  steady.newton_iterations, steady.krylov_iterations,
                  steady.time_total);
    Level l{h, solver.num_dofs(), {}};
    for (int r = 0; r < 2; ++r)
      l.error[r] = wss_error(solver, recoveries[r], exact.wall_shear_stress(),
                             length, h);
    levels.push_back(l);
    if (n == 8) // the cost of one call on the finest tube
    {
      NavierStokes::Function wss(solver.velocity_space());
      for (int r = 0; r < 2; ++r)
      {
        MPI_Barrier(MPI_COMM_WORLD);
        dolfinx::common::Timer timer;
        for (int k = 0; k < 10; ++k)
          solver.compute_wall_shear_stress(wss, recoveries[r]);
        seconds_per_call[r] = timer.elapsed()[0] / 10;
      }
    }
  }
  const std::array<double, 4> rates = report("steady Poiseuille", levels);
  if (root())
    std::printf("time per call at %ld dofs: projection %.2e s, boundary_flux "
                "%.2e s\n",
                static_cast<long>(levels.back().dofs), seconds_per_call[0],
                seconds_per_call[1]);
  // Observed (2026-12-22): finest-pair rates 1.34 (wall) and 1.17
  // (interior) for the boundary flux, errors 0.84 % (flux) and 1.10 %
  // (projection) on the finest wall. The projection's error is the first
  // cell's gradient, O(first layer), plus the faceted wall; the two partly
  // cancel on coarse meshes, so its rate (0.37, 0.74) is not pinned; the
  // flux is worse than it on the coarsest tube (4.1 % against 2.4 %).
  EXPECT_GT(rates[2], 1.2);
  EXPECT_GT(rates[3], 1.05);
  EXPECT_LT(levels.back().error[1].wall, 0.0095);
  EXPECT_LT(levels.back().error[0].wall, 0.0125);
}

namespace
{
/// Womersley flow at Womersley number alpha (R = 1 mm, blood-like mu):
/// from the exact field T/8 before the peak WSS to the peak, BDF2
/// semi-implicit with dt = T/(64 (h_0/h)) (dt ~ h), the stabilisation's
/// time scale T/64 at every level; the level at the peak.
std::vector<Level> womersley_study(double alpha, double length,
                                   int velocity_degree = 1,
                                   const std::vector<int>& levels_n = {2, 4, 8})
{
  const double omega = alpha * alpha * mu / (rho * radius * radius);
  const double period = 2 * std::numbers::pi / omega;
  // Centreline velocity ~ A/(omega rho) = 0.1 m/s at high alpha.
  const WomersleyFlow exact(radius, rho, mu, period, 0.1 * omega * rho);
  double t_peak = 0;
  for (int k = 0; k < 3600; ++k)
    if (exact.wall_shear_stress(k * period / 3600) >
        exact.wall_shear_stress(t_peak))
      t_peak = k * period / 3600;
  auto fill = [&](double t, NavierStokes::Function& g)
  {
    g.interpolate(
        [&](auto&& x) -> xt::xarray<PetscScalar>
        {
          xt::xarray<PetscScalar> v = xt::zeros_like(x);
          for (std::size_t i = 0; i < x.shape(1); ++i)
            v(2, i) = exact.velocity(std::hypot(x(0, i), x(1, i)), t);
          return v;
        });
  };
  std::vector<Level> levels;
  for (int n : levels_n)
  {
    const double h = radius / n;
    TaggedMesh tube = fluid_tube_with_layer(radius, length, h);
    FluidParameters p = newtonian(FluidScheme::semi_implicit);
    p.velocity_degree = velocity_degree;
    p.outlet.backflow_beta = 0; // the exact flow reverses at the outlet
    p.newton_rtol = 1e-10;
    // tau_M's time scale fixed: the discrete space problem is then the same
    // at every dt, and the errors are spatial (dt / 4 changes them by
    // < 0.1 %). With tau_M from dt, the finest level's dt / 4 raises the
    // boundary flux's error from 2.2 % to 2.8 % (small-dt PSPG pressure
    // noise, which the nodal force sees on the faceted wall).
    p.stabilisation_dt = period / 64;
    NavierStokes solver(tube, p);
    solver.set_inlet_velocity(fill);
    const int steps = 8 * n / 2;
    const double dt = period / 8 / steps, t0 = t_peak - period / 8;
    NavierStokes::Function u0(solver.velocity_space());
    fill(t0, u0);
    solver.set_velocity(u0);
    for (int k = 1; k < steps; ++k)
      solver.step(t0 + k * dt, dt);
    solver.solve_step(t_peak, dt);
    // The residual of the solved step, then of the same step committed.
    NavierStokes::Function solved(solver.vertex_velocity_space()),
        committed(solver.vertex_velocity_space());
    solver.compute_wall_shear_stress(solved, WssRecovery::boundary_flux);
    solver.advance(dt);
    solver.compute_wall_shear_stress(committed, WssRecovery::boundary_flux);
    double d[2] = {0, 0};
    const std::size_t owned =
        solver.vertex_velocity_space()->dofmap()->index_map->size_local() * 3;
    for (std::size_t i = 0; i < owned; ++i)
    {
      d[0] += std::pow(solved.x()->array()[i] - committed.x()->array()[i], 2);
      d[1] += std::pow(solved.x()->array()[i], 2);
    }
    MPI_Allreduce(MPI_IN_PLACE, d, 2, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    EXPECT_LT(std::sqrt(d[0] / d[1]), 1e-12) << "after advance()";

    Level l{h, solver.num_dofs(), {}};
    for (int r = 0; r < 2; ++r)
      l.error[r] = wss_error(solver, recoveries[r],
                             exact.wall_shear_stress(t_peak), length, h);
    levels.push_back(l);
  }
  if (root())
    std::printf("Womersley alpha = %.2f, P%d, T = %.4f s, peak WSS %.4f Pa at "
                "t = %.4f s\n",
                alpha, velocity_degree, period, exact.wall_shear_stress(t_peak),
                t_peak);
  return levels;
}
} // namespace

TEST(FluidWssRecovery, WomersleyAlpha4)
{
  const std::vector<Level> levels = womersley_study(4.0, 2e-3);
  const std::array<double, 4> rates = report("Womersley alpha 4", levels);
  const std::array<WssError, 2>& e = levels.back().error;
  // Observed (2026-12-22): finest-pair rates projection 1.02, flux 1.27
  // (wall) and 0.93 (interior); finest errors 3.35 % and 1.37 % (wall).
  EXPECT_GT(rates[0], 0.95);
  EXPECT_GT(rates[2], 1.15);
  EXPECT_GT(rates[3], 0.83);
  EXPECT_LT(e[1].wall, 0.015);
  // The boundary flux at h is better than the projection at h by this
  // factor (and about as good as it at h/2).
  EXPECT_LT(e[1].wall, 0.46 * e[0].wall);
  EXPECT_LT(e[1].interior, 0.46 * e[0].interior);
}

TEST(FluidWssRecovery, WomersleyAlpha4P2)
{
  const std::vector<Level> levels = womersley_study(4.0, 2e-3, 2, {2, 4});
  const std::array<double, 4> rates = report("Womersley alpha 4, P2", levels);
  const std::array<WssError, 2>& e = levels.back().error;
  if (root())
    std::printf("P2 rates: projection %.2f %.2f, flux %.2f %.2f\n", rates[0],
                rates[1], rates[2], rates[3]);
  // Observed (2026-12-24), R/2 -> R/4 (9814 -> 40189 DOFs): wall errors
  // projection 9.90 -> 4.09 % (rate 1.28), flux 8.66 -> 3.28 % (1.40),
  // flux interior 3.34 -> 0.99 % (1.75). At equal h the flux is P1's
  // (3.30 % at R/4), the projection better (P1 6.81 %); at equal DOFs P1
  // at R/8 (33512) is better: flux 1.37 %, projection 3.35 %. The faceted
  // (affine) wall limits P2: no-slip at the chords' midpoints.
  EXPECT_GT(rates[0], 1.1);
  EXPECT_GT(rates[2], 1.2);
  EXPECT_GT(rates[3], 1.5);
  EXPECT_LT(e[1].wall, 0.036);
  EXPECT_LT(e[0].wall, 0.045);
  EXPECT_LT(e[1].interior, 0.011);
}

TEST(FluidWssRecovery, SteadyPoiseuilleP2)
{
  // Semi-implicit (the P2 scheme) BDF1 steps with dt >> R^2 rho / mu from
  // the exact field: the steady discrete solution. The parabola is in the
  // P2 space; what is left is the faceted wall (the wall edges' midpoints
  // lie inside the circle and carry no-slip).
  constexpr double length = 2e-3, flow_rate = 1.5e-7;
  const PoiseuilleFlow exact{radius, mu, flow_rate};
  std::vector<Level> levels;
  for (int n : {2, 4})
  {
    const double h = radius / n;
    TaggedMesh tube = fluid_tube_with_layer(radius, length, h);
    FluidParameters p = newtonian(FluidScheme::semi_implicit);
    p.velocity_degree = 2;
    p.bdf_order = 1;
    p.newton_rtol = 1e-10;
    NavierStokes solver(tube, p);
    solver.set_inflow_rate([=](double) { return flow_rate; });
    auto parabola = [&](auto&& x) -> xt::xarray<PetscScalar>
    {
      xt::xarray<PetscScalar> v = xt::zeros_like(x);
      for (std::size_t i = 0; i < x.shape(1); ++i)
        v(2, i) = exact.velocity(std::hypot(x(0, i), x(1, i)));
      return v;
    };
    NavierStokes::Function u0(solver.velocity_space());
    u0.interpolate(parabola);
    solver.set_velocity(u0);
    for (int k = 1; k <= 4; ++k)
      ASSERT_TRUE(solver.step(k * 1.0, 1.0).converged);
    // Nodal velocity error over the P2 dofs, relative to the peak velocity.
    std::span<const double> u = solver.velocity()->x()->array();
    std::span<const double> e = u0.x()->array();
    double worst = 0;
    const std::size_t owned =
        solver.velocity_space()->dofmap()->index_map->size_local() * 3;
    for (std::size_t i = 0; i < owned; ++i)
      worst = std::max(worst, std::abs(u[i] - e[i]));
    MPI_Allreduce(MPI_IN_PLACE, &worst, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    worst /= exact.velocity(0);
    Level l{h, solver.num_dofs(), {}};
    for (int r = 0; r < 2; ++r)
      l.error[r] = wss_error(solver, recoveries[r], exact.wall_shear_stress(),
                             length, h);
    levels.push_back(l);
    if (root())
      std::printf("P2 Poiseuille h = %.3e: max nodal velocity error %.3e of "
                  "the peak\n",
                  h, worst);
    // Observed (2026-12-24): 6.5 % (R/2), 1.8 % (R/4), at the wall.
    EXPECT_LT(worst, n == 2 ? 0.07 : 0.02);
  }
  const std::array<double, 4> rates = report("steady Poiseuille, P2", levels);
  // Observed (2026-12-24), R/2 -> R/4 (9814 -> 40189 DOFs): wall errors
  // projection 12.4 -> 4.57 % (rate 1.44), flux 10.7 -> 3.62 % (1.57),
  // flux interior 5.16 -> 1.43 % (1.85): P1 at R/8 (33512 DOFs) has
  // 1.10 % and 0.84 %. The parabola is in the P2 space, the circle is not.
  EXPECT_GT(rates[2], 1.4);
  EXPECT_LT(levels.back().error[1].wall, 0.04);
  EXPECT_LT(levels.back().error[0].wall, 0.05);
}

TEST(FluidWssRecovery, WomersleyAlpha8)
{
  const std::vector<Level> levels = womersley_study(8.0, 2e-3);
  const std::array<double, 4> rates = report("Womersley alpha 8", levels);
  const std::array<WssError, 2>& e = levels.back().error;
  // Observed (2026-12-22): finest-pair rates projection 1.10, flux 1.30
  // (wall) and 0.93 (interior); finest errors 6.62 % and 2.13 % (wall).
  EXPECT_GT(rates[0], 1.0);
  EXPECT_GT(rates[2], 1.2);
  EXPECT_GT(rates[3], 0.83);
  EXPECT_LT(e[1].wall, 0.024);
  // The boundary flux at h is better than the projection at h by this
  // factor (and about as good as it at h/2).
  EXPECT_LT(e[1].wall, 0.37 * e[0].wall);
  EXPECT_LT(e[1].interior, 0.37 * e[0].interior);
}

TEST(FluidWssRecovery, UniformPressureHasNoShear)
{
  // At rest under a uniform pressure P the nodal wall force is exactly
  // P times the area-weighted normal: the boundary flux removes all of it.
  constexpr double length = 3e-3, pressure = 1333.2;
  TaggedMesh tube = fluid_tube_with_layer(radius, length, radius / 2);
  FluidParameters p = newtonian(FluidScheme::newton);
  p.bdf_order = 1;
  p.pressure_inlet = true;
  p.outlet.p0 = pressure;
  p.linear_solver = LinearSolver::direct;
  NavierStokes solver(tube, p);
  solver.set_inlet_pressure([](double) { return pressure; });
  ASSERT_TRUE(solver.step(1e-3, 1e-3).converged);
  NavierStokes::Function wss(solver.velocity_space());
  solver.compute_wall_shear_stress(wss, WssRecovery::boundary_flux);
  double m = 0;
  for (double v : wss.x()->array())
    m = std::max(m, std::abs(v));
  MPI_Allreduce(MPI_IN_PLACE, &m, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  if (root())
    std::printf("uniform pressure %.1f Pa: max |WSS| = %.2e Pa\n", pressure, m);
  EXPECT_LT(m, 1e-9 * pressure);
}

TEST(FluidWssRecovery, BoundaryFluxNeedsASolvedStep)
{
  TaggedMesh tube = fluid_tube(radius, 2e-3, radius / 2);
  NavierStokes solver(tube, newtonian(FluidScheme::semi_implicit));
  NavierStokes::Function wss(solver.velocity_space());
  EXPECT_THROW(
      solver.compute_wall_shear_stress(wss, WssRecovery::boundary_flux),
      std::runtime_error);
  EXPECT_NO_THROW(
      solver.compute_wall_shear_stress(wss, WssRecovery::projection));
}
