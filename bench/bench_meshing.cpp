// Mesh generation cost per level: time, peak memory, cell and vertex counts.
// Usage: bench_meshing [level ...]   levels: coarse medium fine paper
// (aneurysm R) and tiny C M F (pressure-wave tube); default: coarse medium
// fine C. Each level runs in its own child process so its peak RSS is its own.
#include "anxfsi/core/tags.h"
#include "meshing/benchmark_family.h"
#include <chrono>
#include <cstdio>
#include <iostream>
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

// Generate one level and print its table row (run in a child process).
int run_level(const std::string& level)
{
  const bool tube = is_tube_level(level);
  const MeshSizes sizes = tube ? tube_sizes(level) : aneurysm_sizes(level);
  const auto start = std::chrono::steady_clock::now();
  const TetMesh mesh = tube ? mesh_tube({}, sizes) : mesh_aneurysm({}, sizes);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  std::int64_t fluid = 0;
  for (auto tag : mesh.cell_tags)
    fluid += tags::is_fluid_cell(tag);
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::printf("%-8s %-6s %6.3f %6.3f %6.3f %3d %10lld %10lld %10lld %9.1f "
              "%9.0f\n",
              tube ? "tube" : "R", level.c_str(), sizes.core_size,
              sizes.bl_first_layer, sizes.bl_total, sizes.solid_layers,
              static_cast<long long>(fluid),
              static_cast<long long>(mesh.num_cells() - fluid),
              static_cast<long long>(mesh.num_nodes()), seconds,
              usage.ru_maxrss / 1024.0);
  std::fflush(stdout);
  return 0;
}
} // namespace

int main(int argc, char** argv)
{
  std::vector<std::string> levels(argv + 1, argv + argc);
  if (levels.empty())
    levels = {"coarse", "medium", "fine", "C"};
  std::printf("%-8s %-6s %6s %6s %6s %3s %10s %10s %10s %9s %9s\n", "geometry",
              "level", "core", "bl_1st", "bl_tot", "sl", "fluid", "solid",
              "vertices", "time[s]", "peakMB");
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
