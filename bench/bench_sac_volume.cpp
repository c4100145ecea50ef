// Static inflation of an FSI case's wall by a uniform lumen pressure, with
// the sac volume by both definitions: the fluid cells tagged sac on the
// fluid mesh moved by the ALE mesh motion of the wall's Γ_FSI
// displacement (the coupled run's sac_volume_change) and the dome of
// solid::DomeVolume (dome_volume_change); beside them the max |u| over
// Γ_FSI (the coupled run's max_displacement), the dome's mean normal
// displacement and its first-order volume change. One line per load step
// (docs/results/sac_volume).
// Usage: [mpirun -n P] bench_sac_volume CASE.toml [section.key=value ...]
//        [--pressure PA] [--load-steps N]
// e.g.   bench_sac_volume cases/R3.toml mesh.level=coarse
// The case must have fluid and solid (an FSI case); its [solid] section
// and moduli are used, quasi-statically. Default: 5332.9 Pa (40 mmHg, the
// systolic outlet pressure), 4 load steps.
#include "anxfsi/app/domain_source.h"
#include "anxfsi/app/solver_settings.h"
#include "anxfsi/config/case_config.h"
#include "anxfsi/core/mesh_measures.h"
#include "anxfsi/core/tags.h"
#include "anxfsi/coupling/interface_map.h"
#include "anxfsi/motion/mesh_motion.h"
#include "anxfsi/solid/dome_volume.h"
#include "anxfsi/solid/hyperelasticity.h"
#include <chrono>
#include <cmath>
#include <cstdio>
#include <dolfinx/common/IndexMap.h>
#include <dolfinx/common/log.h>
#include <petscsys.h>
#include <string>
#include <vector>

using namespace anxfsi;

namespace
{
/// Sum over the owned sac cells of |V| on the mesh as it is.
double sac_volume(const TaggedMesh& fluid,
                  const std::vector<std::int32_t>& sac_cells)
{
  const std::vector<double> v = signed_cell_volumes(*fluid.mesh);
  double local = 0, global = 0;
  for (std::int32_t c : sac_cells)
    local += std::abs(v[c]);
  MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_SUM, fluid.mesh->comm());
  return global;
}

int run(int argc, char** argv, int rank)
{
  std::string file;
  std::vector<std::string> overrides;
  double pressure = 5332.9;
  int load_steps = 4;
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    if (arg == "--pressure" && i + 1 < argc)
      pressure = std::stod(argv[++i]);
    else if (arg == "--load-steps" && i + 1 < argc)
      load_steps = std::stoi(argv[++i]);
    else if (file.empty())
      file = arg;
    else
      overrides.push_back(arg);
  }
  if (file.empty() || load_steps < 1)
  {
    if (rank == 0)
      std::fprintf(stderr, "usage: bench_sac_volume CASE.toml "
                           "[section.key=value ...] [--pressure PA] "
                           "[--load-steps N>=1]\n");
    return 2;
  }
  const config::Case c = config::parse_case(file, overrides);
  if (!c.physics.fluid || !c.physics.solid)
  {
    if (rank == 0)
      std::fprintf(stderr,
                   "bench_sac_volume: %s is not an FSI case (it needs "
                   "the fluid and the solid mesh)\n",
                   file.c_str());
    return 2;
  }
  const Domain domain = app::load_domain(MPI_COMM_WORLD, c);
  const TaggedMesh& fluid = *domain.fluid;
  const TaggedMesh& solid_mesh = *domain.solid;

  solid::SolidParameters parameters = app::solid_parameters(c);
  parameters.quasi_static = true;
  parameters.newton_monitor = false;
  solid::Hyperelasticity wall(solid_mesh, parameters);
  wall.set_pressure(pressure);
  const solid::DomeVolume dome(solid_mesh, wall.vertex_space());

  motion::MeshMotionParameters motion_parameters =
      app::mesh_motion_parameters(c);
  motion_parameters.monitor = false;
  motion::MeshMotion motion(fluid, motion_parameters);
  const coupling::InterfaceMap map(*motion.space(), *wall.vertex_space(),
                                   domain.num_interface_nodes);
  dolfinx::fem::Function<double> interface_u(motion.space());

  std::vector<std::int32_t> sac_cells;
  const std::int32_t owned = fluid.mesh->topology().index_map(3)->size_local();
  for (std::size_t i = 0; i < fluid.cell_tags->indices().size(); ++i)
    if (fluid.cell_tags->values()[i] == tags::sac &&
        fluid.cell_tags->indices()[i] < owned)
      sac_cells.push_back(fluid.cell_tags->indices()[i]);
  const double sac0 = sac_volume(fluid, sac_cells);
  const double dome0 = dome.reference_volume();

  if (rank == 0)
  {
    std::printf(
        "%s: level %s, wall P%d, E_aneurysm %g Pa, pressure %g Pa\n",
        c.name.c_str(), c.mesh.level.c_str(), parameters.displacement_degree,
        parameters.material_constants["youngs_modulus"].at(tags::aneurysm),
        pressure);
    std::printf("V0: cell-tag sac %.5f mm^3, dome %.5f mm^3 (dome patch "
                "%lld facets, %.4f mm^2, loop %lld edges)\n",
                sac0 * 1e9, dome0 * 1e9, (long long)dome.num_facets(),
                dome.reference_area() * 1e6, (long long)dome.num_loop_edges());
    std::printf("%5s %9s %10s %10s %10s %10s %10s %8s %6s %7s\n", "load",
                "p [Pa]", "dV_sac %", "dV_dome %", "dV_lin %", "max|u| mm",
                "<u_n> mm", "<u_n>/max", "Newton", "time s");
  }
  for (int n = 1; n <= load_steps; ++n)
  {
    const auto start = std::chrono::steady_clock::now();
    const double factor = double(n) / load_steps;
    const int newton = wall.solve_static(factor).iterations;
    const auto& u = *wall.vertex_displacement();

    // Γ_FSI -> fluid mesh motion, as the coupled run moves it.
    std::vector<double> x(3 * map.owned_solid_dofs().size());
    map.solid_to_interface(u.x()->array(), x, 3);
    double local_max = 0, max_u = 0;
    for (std::size_t i = 0; i < x.size(); i += 3)
      local_max = std::max(local_max, std::hypot(x[i], x[i + 1], x[i + 2]));
    MPI_Allreduce(&local_max, &max_u, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    std::span<double> d = interface_u.x()->mutable_array();
    std::fill(d.begin(), d.end(), 0.0);
    map.interface_to_fluid(x, d, 3);
    motion.set_interface_displacement(interface_u);
    motion.solve();
    motion.update_geometry();

    const double sac = sac_volume(fluid, sac_cells);
    const double v = dome.volume(u);
    const double linear = dome.linearised_change(u);
    const double un = linear / dome.reference_area();
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
            .count();
    if (rank == 0)
      std::printf("%5.3f %9.1f %10.4f %10.4f %10.4f %10.5f %10.5f %8.4f %6d "
                  "%7.1f\n",
                  factor, factor * pressure, 100 * (sac / sac0 - 1),
                  100 * (v / dome0 - 1), 100 * linear / dome0, max_u * 1e3,
                  un * 1e3, un / max_u, newton, seconds);
  }
  return 0;
}
} // namespace

int main(int argc, char** argv)
{
  PetscInitialize(&argc, &argv, nullptr, nullptr);
  loguru::g_stderr_verbosity = loguru::Verbosity_WARNING;
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  int code = 0;
  try
  {
    code = run(argc, argv, rank);
  }
  catch (const std::exception& e)
  {
    if (rank == 0)
      std::fprintf(stderr, "bench_sac_volume: %s\n", e.what());
    code = 1;
  }
  PetscFinalize();
  return code;
}
