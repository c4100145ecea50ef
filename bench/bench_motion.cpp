// Cost of the ALE mesh motion on the R fluid mesh: distance set-up,
// assembly, AMG set-up, solve time and Krylov iterations for a bulge-like
// interface displacement (the sac wall pushed radially out by 0.2 mm), and
// the resulting element quality.
// Usage: [mpirun -n P] bench_motion [level ...] [PETSc options]
// levels: coarse medium fine paper (default: coarse medium)
#include "anxfsi/core/tags.h"
#include "anxfsi/motion/mesh_motion.h"
#include "meshing/benchmark_family.h"
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <dolfinx/common/IndexMap.h>
#include <dolfinx/common/log.h>
#include <dolfinx/mesh/Mesh.h>
#include <petscsys.h>
#include <string>
#include <vector>

using namespace anxfsi;

namespace
{
/// Radial inflation of the sac wall about the sphere centre, `amplitude`
/// [m] on the dome, ramped smoothly to zero over 0.6 mm from the torus
/// lumen so the neck and the parent vessel stay put.
motion::MeshMotion::VectorField bulge(double amplitude)
{
  return [amplitude](const xt::xtensor<double, 2>& X)
  {
    const meshing::AneurysmGeometry g;
    xt::xarray<double> u = xt::zeros<double>({std::size_t(3), X.shape(1)});
    for (std::size_t j = 0; j < X.shape(1); ++j)
    {
      const double p[3] = {X(0, j) * 1e3, X(1, j) * 1e3, X(2, j) * 1e3};
      const double s = std::clamp(
          (meshing::centreline_distance(g, p) - g.lumen_radius) / 0.6, 0.0,
          1.0);
      const double ramp = s * s * (3 - 2 * s);
      const double r[3] = {p[0], p[1] - g.sphere_height, p[2]};
      const double norm = std::hypot(r[0], r[1], r[2]);
      for (int k = 0; k < 3; ++k)
        u(k, j) = norm > 0 ? amplitude * ramp * r[k] / norm : 0.0;
    }
    return u;
  };
}

void run(const std::string& level, int rank)
{
  TetMesh fluid;
  if (rank == 0)
    fluid = split_fluid_solid(
                meshing::mesh_aneurysm({}, meshing::aneurysm_sizes(level)))
                .fluid;
  TaggedMesh m = distribute(MPI_COMM_WORLD, fluid, 1e-3);
  motion::MeshMotionParameters p;
  p.monitor = false;
  motion::MeshMotion mm(m, p);
  mm.set_interface_displacement(bulge(0.2e-3));
  const motion::MotionSolveReport first = mm.solve();
  mm.update_geometry();
  mm.advance();
  // A next "time step" (5 % more inflation), warm-started.
  mm.set_interface_displacement(bulge(0.21e-3));
  const motion::MotionSolveReport second = mm.solve();
  mm.update_geometry();
  const auto& t = mm.setup_times();
  if (rank == 0)
    std::printf(
        "%-7s %9lld %9lld %8.3f %8.3f %8.3f %8.3f %4d %8.3f %4d "
        "%7.4f %7.4f %7.4f\n",
        level.c_str(),
        static_cast<long long>(m.mesh->topology().index_map(3)->size_global()),
        static_cast<long long>(mm.num_dofs()), t.distance, t.assembly,
        t.preconditioner, first.seconds, first.iterations, second.seconds,
        second.iterations, first.quality.min_volume_ratio,
        first.quality.max_volume_ratio, first.quality.min_shape);
}
} // namespace

int main(int argc, char** argv)
{
  PetscInitialize(&argc, &argv, nullptr, nullptr);
  loguru::g_stderr_verbosity = loguru::Verbosity_WARNING;
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  std::vector<std::string> levels;
  // Levels first; PETSc options (e.g. -mesh_motion_pc_type gamg) after.
  for (int i = 1; i < argc && argv[i][0] != '-'; ++i)
    levels.emplace_back(argv[i]);
  if (levels.empty())
    levels = {"coarse", "medium"};
  if (rank == 0)
  {
    std::printf("ALE mesh motion on R, %d rank(s); bulge: sac wall +0.2 mm "
                "radially; times in s; solve 2 = +0.21 mm warm-started\n",
                size);
    std::printf("%-7s %9s %9s %8s %8s %8s %8s %4s %8s %4s %7s %7s %7s\n",
                "level", "cells", "dofs", "dist", "assem", "amg", "solve1",
                "its", "solve2", "its", "minV/V0", "maxV/V0", "minshp");
  }
  for (const auto& level : levels)
    run(level, rank);
  PetscFinalize();
  return 0;
}
