// Mesh generation cost per level: time, peak memory, cell and vertex counts,
// and for the aneurysm how the lumen faces and the sac are resolved.
// Usage: bench_meshing [level ...]   levels: coarse medium fine paper L1 L2
// L3 L4 (aneurysm R) and tiny C M F (pressure-wave tube); default: coarse
// medium fine C. Each level runs in its own child process so its peak RSS
// is its own. The fingerprint (a hash of the whole mesh) tells whether two
// runs, in two processes, made the same mesh bit for bit.
#include "anxfsi/core/tags.h"
#include "meshing/benchmark_family.h"
#include "meshing/layered_mesh.h"
#include "meshing/mesh_quality.h"
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <set>
#include <string>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

using namespace anxfsi;
using namespace anxfsi::meshing;

namespace
{
bool is_tube_level(const std::string& level)
{
  for (auto& name : tube_levels())
    if (name == level)
      return true;
  return false;
}

// Boundary layer: number of layers and how many lie within 0.1 mm of the
// wall.
std::pair<int, int> layer_counts(const MeshSizes& sizes)
{
  if (!(sizes.bl_first_layer > 0))
    return {0, 0};
  const auto h =
      geometric_layers(sizes.bl_first_layer, sizes.bl_total, sizes.bl_growth);
  int within = 0;
  for (double height : h)
    within += height <= 0.1 + 1e-12;
  return {static_cast<int>(h.size()), within};
}

// Generate one level and print its table rows (run in a child process).
int run_level(const std::string& level)
{
  const bool tube = is_tube_level(level);
  const MeshSizes sizes = tube ? tube_sizes(level) : aneurysm_sizes(level);
  const AneurysmGeometry g;
  const auto start = std::chrono::steady_clock::now();
  const TetMesh mesh = tube ? mesh_tube({}, sizes) : mesh_aneurysm(g, sizes);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  std::int64_t fluid = 0;
  std::set<std::int64_t> fluid_nodes;
  for (std::int64_t c = 0; c < mesh.num_cells(); ++c)
    if (tags::is_fluid_cell(mesh.cell_tags[c]))
    {
      ++fluid;
      fluid_nodes.insert(&mesh.cells[4 * c], &mesh.cells[4 * c] + 4);
    }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const auto [layers, within] = layer_counts(sizes);
  // P1-P1 fluid: 3 velocity and 1 pressure unknown per fluid vertex.
  std::printf("%-5s %-6s %5.3f %5.3f %5.3f %6.4f %2d %2d %2d %9lld %9lld "
              "%9lld %8.1f %7.0f %016llx\n",
              tube ? "tube" : "R", level.c_str(), sizes.core_size,
              sizes.graded() ? sizes.sac_size : sizes.core_size,
              sizes.graded() ? sizes.neck_size : sizes.core_size,
              sizes.bl_first_layer, layers, within, sizes.solid_layers,
              static_cast<long long>(fluid),
              static_cast<long long>(mesh.num_cells() - fluid),
              static_cast<long long>(4 * fluid_nodes.size()), seconds,
              usage.ru_maxrss / 1024.0,
              static_cast<unsigned long long>(mesh_fingerprint(mesh)));
  if (!tube)
  {
    const LumenFaces faces = aneurysm_lumen_faces(mesh, g);
    // Cells well inside the sac (beyond the boundary layer) and in the
    // parent artery far from it.
    const double core_sac = mean_edge_length(
        mesh,
        [&](const double* c)
        {
          return std::hypot(c[0], c[1] - g.sphere_height, c[2]) <
                     g.sphere_radius - sizes.bl_total - 0.1 &&
                 centreline_distance(g, c) > g.lumen_radius + 0.5;
        });
    const double core_artery = mean_edge_length(
        mesh,
        [&](const double* c)
        {
          return c[0] < -3.0 && c[1] > 1.0 &&
                 centreline_distance(g, c) < g.lumen_radius - sizes.bl_total;
        });
    std::printf("      %-6s facets dome %6lld (edge %5.3f), fillet %5lld "
                "(edge %5.3f, %4.1f across), torus %6lld (edge %5.3f); core "
                "edge: sac %5.3f, artery %5.3f\n",
                level.c_str(), static_cast<long long>(faces.dome.facets),
                faces.dome.mean_edge,
                static_cast<long long>(faces.fillet.facets),
                faces.fillet.mean_edge, faces.fillet_across,
                static_cast<long long>(faces.torus.facets),
                faces.torus.mean_edge, core_sac, core_artery);
  }
  std::fflush(stdout);
  return 0;
}
} // namespace

int main(int argc, char** argv)
{
  std::vector<std::string> levels(argv + 1, argv + argc);
  if (levels.empty())
    levels = {"coarse", "medium", "fine", "C"};
  std::printf("%-5s %-6s %5s %5s %5s %6s %2s %2s %2s %9s %9s %9s %8s %7s %s\n",
              "geom", "level", "core", "sac", "neck", "bl_1st", "nl", "<.1",
              "sl", "fluid", "solid", "fl_dofs", "time[s]", "peakMB",
              "fingerprint");
  std::fflush(stdout);
  int status_all = 0;
  for (auto& level : levels)
  {
    const pid_t child = fork();
    if (child == 0)
    {
      try
      {
        _exit(run_level(level));
      }
      catch (const std::exception& e)
      {
        std::fprintf(stderr, "%s: %s\n", level.c_str(), e.what());
        _exit(1);
      }
    }
    int status = 0;
    waitpid(child, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
      status_all = 1;
  }
  return status_all;
}
