// Fluid solver benchmark: Womersley flow (BDF2, both fluid schemes) error
// against run time over meshes and time steps, steady Poiseuille flow
// (velocity and WSS errors and their rates), and the Krylov iterations of
// the default preconditioner under refinement in both. Run:
//   [mpirun -n P] build/bench/bench_fluid [womersley] [poiseuille] [N]
// (default: both tables; N the finest Poiseuille mesh, 2R/h, default 16;
// 32 takes several minutes). Prints the tables on rank 0.
#include "anxfsi/core/tagged_mesh.h"
#include "anxfsi/fluid/analytic_flows.h"
#include "anxfsi/fluid/navier_stokes.h"
#include "anxfsi/fluid/point_probe.h"
#include "anxfsi/fluid/verification_errors.h"
#include "meshing/benchmark_family.h"
#include <chrono>
#include <cmath>
#include <cstdio>
#include <dolfinx/common/log.h>
#include <petscsys.h>
#include <string>
#include <vector>

using namespace anxfsi;
using namespace anxfsi::fluid;

namespace
{
constexpr double radius = 1e-3, length = 3e-3, rho = 1000, mu = 0.004;
constexpr double period = 0.25, amplitude = 2500;

TaggedMesh tube(double h, int rank, double tube_length = length)
{
  TetMesh m;
  if (rank == 0)
    m = meshing::mesh_tube({radius * 1e3, tube_length * 1e3, 0.0},
                           meshing::fluid_tube_sizes(h * 1e3));
  return distribute(MPI_COMM_WORLD, m, 1e-3);
}

/// Steady Newtonian Poiseuille flow (the test_fluid_poiseuille set-up) on
/// meshes h = 2R/n, n = 4, 8, ..., finest: errors and observed rates.
void poiseuille_table(int finest, int rank)
{
  constexpr double tube_length = 4e-3, flow_rate = 1.5e-7; // Re ~ 48
  const PoiseuilleFlow exact{radius, mu, flow_rate};
  FluidParameters p;
  p.set_viscosity_law("newtonian", {{"viscosity", mu}});
  p.schur_preconditioner = SchurPreconditioner::selfp; // steady solves
  if (rank == 0)
    std::printf("\nsteady Poiseuille, Re ~ 48, exact WSS %.5f Pa\n%3s %8s "
                "%7s %9s %11s %5s %11s %5s %11s %8s\n",
                exact.wall_shear_stress(), "n", "dofs", "Newton", "Krylov/N",
                "|e_u|/|u|", "rate", "|e_wss|", "rate", "|e_dp|/dp", "s");
  double e_u_prev = 0, e_wss_prev = 0;
  for (int n = 4; n <= finest; n *= 2)
  {
    const auto t0 = std::chrono::steady_clock::now();
    TaggedMesh mesh = tube(2 * radius / n, rank, tube_length);
    NavierStokes ns(mesh, p);
    ns.set_inflow_rate([&](double) { return flow_rate; });
    const StepReport r = ns.solve_steady();
    NavierStokes::Function wss(ns.velocity_space());
    // The projection: test_fluid_poiseuille quotes these rates.
    ns.compute_wall_shear_stress(wss, WssRecovery::projection);
    const double e_u = relative_velocity_error(
        *ns.velocity(),
        [&](double x, double y, double) {
          return std::array<double, 3>{0, 0, exact.velocity(std::hypot(x, y))};
        });
    const double e_wss = relative_wss_error(wss, *mesh.facet_tags,
                                            {0, 0, exact.wall_shear_stress()});
    const double dp = ns.mean_inlet_pressure() - ns.mean_outlet_pressure();
    const double e_dp = std::abs(dp / exact.pressure_drop(tube_length) - 1);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
            .count();
    auto rate = [](double coarse, double fine)
    { return coarse > 0 ? std::log2(coarse / fine) : 0.0; };
    if (rank == 0)
      std::printf("%3d %8ld %7d %9.1f %11.4e %5.2f %11.4e %5.2f %11.4e "
                  "%8.1f\n",
                  n, static_cast<long>(ns.num_dofs()), r.newton_iterations,
                  double(r.krylov_iterations) / r.newton_iterations, e_u,
                  rate(e_u_prev, e_u), e_wss, rate(e_wss_prev, e_wss), e_dp,
                  seconds);
    e_u_prev = e_u;
    e_wss_prev = e_wss;
  }
}
void womersley_table(int rank);
} // namespace

int main(int argc, char** argv)
{
  PetscInitialize(&argc, &argv, nullptr, nullptr);
  loguru::g_stderr_verbosity = loguru::Verbosity_WARNING;
  {
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    bool womersley = false, poiseuille = false;
    int finest = 16;
    for (int i = 1; i < argc; ++i)
    {
      const std::string a = argv[i];
      womersley |= a == "womersley";
      poiseuille |= a == "poiseuille";
      if (a.find_first_not_of("0123456789") == std::string::npos)
        finest = std::stoi(a);
    }
    if (!womersley && !poiseuille)
      womersley = poiseuille = true;
    if (poiseuille)
      poiseuille_table(finest, rank);
    if (womersley)
      womersley_table(rank);
  }
  PetscFinalize();
  return 0;
}

namespace
{
void womersley_table(int rank)
{
  const WomersleyFlow exact(radius, rho, mu, period, amplitude);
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
  FluidParameters p;
  p.set_viscosity_law("newtonian", {{"viscosity", mu}});
  p.rho = rho;
  p.bdf_order = 2;
  p.outlet.backflow_beta = 0;
  if (rank == 0)
    std::printf(
        "\nWomersley alpha = %.2f, one period from the exact field, BDF2, "
        "GMRES + fieldsplit(Schur), centreline velocity against the "
        "analytic solution\n\n| DOFs | dt [s] | scheme | max u_c error / "
        "max u_c | s/step | time / newton's | linear solves/step | "
        "Krylov/step |\n|---|---|---|---|---|---|---|---|\n",
        exact.womersley_number());
  for (double h : {radius / 2, radius / 4, radius / 8})
  {
    TaggedMesh mesh = tube(h, rank);
    for (int n : {20, 40, 80})
    {
      if (h < radius / 5 && n == 80)
        continue; // keeps the benchmark to a few minutes on 2 cores
      double newton_seconds = 0;
      for (FluidScheme scheme :
           {FluidScheme::newton, FluidScheme::semi_implicit})
      {
        p.scheme = scheme;
        NavierStokes ns(mesh, p);
        ns.set_inlet_velocity(fill);
        NavierStokes::Function u0(ns.velocity_space());
        fill(0.0, u0);
        ns.set_velocity(u0);
        PointProbe centre(mesh.mesh, {{0, 0, 0.5 * length}});
        const double dt = period / n;
        double err = 0, amp = 0, newton = 0, krylov = 0;
        const auto t0 = std::chrono::steady_clock::now();
        for (int k = 1; k <= n; ++k)
        {
          const StepReport r = ns.step(k * dt, dt);
          newton += r.newton_iterations;
          krylov += r.krylov_iterations;
          const double u_ex = exact.velocity(0, k * dt);
          err = std::max(err,
                         std::abs(centre.evaluate(*ns.velocity())[2] - u_ex));
          amp = std::max(amp, std::abs(u_ex));
        }
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
                .count();
        if (scheme == FluidScheme::newton)
          newton_seconds = seconds;
        if (rank == 0)
          std::printf("| %ld | %.2e | %s | %.3e | %.3f | %.2f | %.2f | %.1f "
                      "|\n",
                      static_cast<long>(ns.num_dofs()), dt,
                      scheme == FluidScheme::newton ? "newton"
                                                    : "semi_implicit",
                      err / amp, seconds / n, seconds / newton_seconds,
                      newton / n, krylov / n);
      }
    }
  }
}
} // namespace
