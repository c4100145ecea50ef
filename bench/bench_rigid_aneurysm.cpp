// Rigid R2 cost per level: the coarse/medium/... benchmark fluid mesh with
// Carreau-Yasuda blood, the ICA inflow and the resistance outlet, stepped
// with dt = 5 ms. Prints DOFs, ranks, Newton and Krylov iterations per step,
// time per step by phase and peak memory.
// Usage: [mpirun -n P] bench_rigid_aneurysm [steps] [level ...]
//        [--cahouet-chabard] [--direct] [PETSc options]
//        (default: 10 steps, levels coarse medium, the default solver:
//        fieldsplit with the selfp Schur preconditioner; --cahouet-chabard
//        the Cahouet-Chabard one, --direct MUMPS). The machine may be shared:
//        CPU seconds (max over ranks) are printed next to wall seconds.
#include "anxfsi/fluid/inflow_waveform.h"
#include "anxfsi/fluid/navier_stokes.h"
#include "meshing/benchmark_family.h"
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <dolfinx/common/log.h>
#include <petscsys.h>
#include <string>
#include <sys/resource.h>
#include <vector>

using namespace anxfsi;
using namespace anxfsi::fluid;

namespace
{
/// CPU time of this process [s] (wall time is unreliable on a shared
/// machine).
double cpu_seconds()
{
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}
} // namespace

int main(int argc, char** argv)
{
  PetscInitialize(&argc, &argv, nullptr, nullptr);
  loguru::g_stderr_verbosity = loguru::Verbosity_WARNING;
  {
    int rank = 0, size = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    int steps = 10;
    std::vector<std::string> levels;
    FluidParameters p;
    p.bdf_order = 2;
    p.scheme = FluidScheme::newton;
    p.outlet.p0 = -3683.0;
    p.outlet.resistance = 2.246e9;
    std::string solver_name = "GMRES + fieldsplit(Schur selfp, BoomerAMG)";
    for (int i = 1; i < argc; ++i)
    {
      const std::string a = argv[i];
      if (a.find_first_not_of("0123456789") == std::string::npos)
        steps = std::stoi(a);
      else if (a == "--cahouet-chabard")
      {
        p.schur_preconditioner = SchurPreconditioner::cahouet_chabard;
        solver_name = "GMRES + fieldsplit(Schur Cahouet-Chabard, BoomerAMG)";
      }
      else if (a == "--direct")
      {
        p.linear_solver = LinearSolver::direct;
        solver_name = "MUMPS";
      }
      else if (const auto known = meshing::aneurysm_levels();
               std::find(known.begin(), known.end(), a) != known.end())
        levels.push_back(a); // anything else: PETSc options
    }
    if (levels.empty())
      levels = {"coarse", "medium"};
    if (rank == 0)
      std::printf("rigid R2, Carreau-Yasuda, BDF2, dt = 5 ms, %d steps from "
                  "rest, %s\n"
                  "%-7s %5s %9s %9s %9s %8s %9s %9s %9s %9s %8s\n",
                  steps, solver_name.c_str(), "level", "ranks", "cells", "dofs",
                  "Newton/st", "Krylov/N", "asm s/st", "slv s/st", "tot s/st",
                  "cpu s/st", "peak MB");
    for (const std::string& level : levels)
    {
      TetMesh whole;
      if (rank == 0)
        whole = meshing::mesh_aneurysm({}, meshing::aneurysm_sizes(level));
      DomainMeshes parts = split_fluid_solid(whole);
      TaggedMesh fluid = distribute(MPI_COMM_WORLD, parts.fluid, 1e-3);
      std::int64_t cells = parts.fluid.num_cells();
      MPI_Bcast(&cells, 1, MPI_INT64_T, 0, MPI_COMM_WORLD);

      NavierStokes solver(fluid, p);
      const InflowWaveform inflow = InflowWaveform::benchmark();
      solver.set_inflow_rate([&](double t) { return inflow(t); });
      double newton = 0, krylov = 0, assemble = 0, solve = 0, total = 0;
      const double cpu_start = cpu_seconds();
      for (int n = 1; n <= steps; ++n)
      {
        const StepReport r = solver.step(n * 5e-3, 5e-3);
        newton += r.newton_iterations;
        krylov += r.krylov_iterations;
        assemble += r.time_assemble;
        solve += r.time_solve;
        total += r.time_total;
      }
      double cpu = cpu_seconds() - cpu_start;
      MPI_Allreduce(MPI_IN_PLACE, &cpu, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
      rusage usage;
      getrusage(RUSAGE_SELF, &usage);
      double peak = usage.ru_maxrss / 1024.0, peak_max = 0;
      MPI_Reduce(&peak, &peak_max, 1, MPI_DOUBLE, MPI_MAX, 0, MPI_COMM_WORLD);
      if (rank == 0)
        std::printf("%-7s %5d %9ld %9ld %9.2f %8.1f %9.3f %9.3f %9.3f "
                    "%9.3f %8.0f\n",
                    level.c_str(), size, static_cast<long>(cells),
                    static_cast<long>(solver.num_dofs()), newton / steps,
                    krylov / newton, assemble / steps, solve / steps,
                    total / steps, cpu / steps, peak_max);
    }
  }
  PetscFinalize();
  return 0;
}
