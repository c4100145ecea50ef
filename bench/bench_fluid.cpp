// Fluid solver benchmark: Womersley flow (BDF2) error against run time over
// meshes and time steps, and Krylov iterations of the default
// preconditioner under refinement. Run: build/bench/bench_fluid
// (optionally under mpirun). Prints the tables on rank 0.
#include "anxfsi/core/tagged_mesh.h"
#include "anxfsi/fluid/analytic_flows.h"
#include "anxfsi/fluid/navier_stokes.h"
#include "anxfsi/fluid/point_probe.h"
#include "meshing/benchmark_family.h"
#include <chrono>
#include <cmath>
#include <cstdio>
#include <petscsys.h>

using namespace anxfsi;
using namespace anxfsi::fluid;

namespace
{
constexpr double radius = 1e-3, length = 3e-3, rho = 1000, mu = 0.004;
constexpr double period = 0.25, amplitude = 2500;

TaggedMesh tube(double h, int rank)
{
  TetMesh m;
  if (rank == 0)
    m = meshing::mesh_tube({radius * 1e3, length * 1e3, 0.0},
                           meshing::fluid_tube_sizes(h * 1e3));
  return distribute(MPI_COMM_WORLD, m, 1e-3);
}
} // namespace

int main(int argc, char** argv)
{
  PetscInitialize(&argc, &argv, nullptr, nullptr);
  {
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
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
    p.viscosity_model = ViscosityModel::newtonian;
    p.rho = rho;
    p.mu = mu;
    p.bdf_order = 2;
    p.backflow_beta = 0;
    if (rank == 0)
      std::printf(
          "Womersley alpha = %.2f, one period, BDF2, GMRES + "
          "fieldsplit(Schur selfp, BoomerAMG)\n%8s %9s %10s %9s %8s %8s\n",
          exact.womersley_number(), "dofs", "dt [s]", "u_c err", "s/step",
          "Newton", "Krylov");
    for (double h : {radius / 2, radius / 4, radius / 8})
    {
      TaggedMesh mesh = tube(h, rank);
      for (int n : {20, 40, 80})
      {
        if (h < radius / 5 && n == 80)
          continue; // keeps the benchmark to a few minutes on 2 cores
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
        if (rank == 0)
          std::printf("%8ld %9.2e %10.3e %9.3f %8.2f %8.1f\n",
                      static_cast<long>(ns.num_dofs()), dt, err / amp,
                      seconds / n, newton / n, krylov / newton);
      }
    }
  }
  PetscFinalize();
  return 0;
}
