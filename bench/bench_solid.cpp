// Wall-solver benchmark: Newton iterations and time per step against the
// number of unknowns, on the spherical-shell octant and on the benchmark's
// R wall (coarse, medium), and the R2 wall inflated statically to 40 mmHg
// (max displacement, sac volume change); and the cost of the repeated
// solves of one step that a coupling loop makes, with and without reuse of
// the factorised Jacobian ("coupled").
//
// Run: bench_solid [shell|alpha|r|coupled|all] [R levels...]   (default:
// all coarse medium) e.g. mpirun -n 2 bench_solid coupled coarse
#include "anxfsi/core/tagged_mesh.h"
#include "anxfsi/core/tet_mesh.h"
#include "anxfsi/solid/hyperelasticity.h"
#include "anxfsi/solid/wall_quantities.h"
#include "meshing/benchmark_family.h"
#include "meshing/spherical_shell.h"
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <petscsys.h>
#include <string>
#include <vector>

using namespace anxfsi;

namespace
{
constexpr double pressure_40mmHg = 5332.9; // Pa
int rank = 0;

double seconds_since(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
      .count();
}

/// Times and Newton iterations of a static ramp and of dynamic steps.
struct Timing
{
  double static_its = 0, static_seconds = 0, static_per_newton = 0;
  double dynamic_its = 0, dynamic_seconds = 0;
};

/// Ramp the pressure to 40 mmHg in `load_steps` increments.
void static_ramp(solid::Hyperelasticity& wall, int load_steps, Timing& t)
{
  wall.set_pressure(pressure_40mmHg);
  int its = 0;
  double seconds = 0;
  for (int k = 1; k <= load_steps; ++k)
  {
    auto start = std::chrono::steady_clock::now();
    its += wall.solve_static(double(k) / load_steps).iterations;
    seconds += seconds_since(start);
  }
  t.static_its = double(its) / load_steps;
  t.static_seconds = seconds / load_steps;
  t.static_per_newton = seconds / its;
}

/// `steps` BDF steps of `dt` after a pressure jump 40 -> 44 mmHg (so that
/// the steps are not trivial).
void dynamic_steps(solid::Hyperelasticity& wall, int steps, double dt,
                   Timing& t)
{
  wall.set_pressure(1.1 * pressure_40mmHg);
  int its = 0;
  double seconds = 0;
  for (int n = 0; n < steps; ++n)
  {
    auto start = std::chrono::steady_clock::now();
    its += wall.step(n * dt, dt).iterations;
    seconds += seconds_since(start);
  }
  t.dynamic_its = double(its) / steps;
  t.dynamic_seconds = seconds / steps;
}

void row(const std::string& name, const solid::Hyperelasticity& wall,
         const Timing& t)
{
  if (rank == 0)
    std::cout << std::setw(16) << name << std::setw(10) << wall.num_dofs()
              << std::setw(10) << std::setprecision(3) << t.static_its
              << std::setw(11) << t.static_seconds << std::setw(11)
              << t.static_per_newton << std::setw(10) << t.dynamic_its
              << std::setw(11) << t.dynamic_seconds << std::endl;
}

void header()
{
  if (rank == 0)
    std::cout << std::setw(16) << "mesh" << std::setw(10) << "dofs"
              << std::setw(10) << "its/load" << std::setw(11) << "s/load"
              << std::setw(11) << "s/Newton" << std::setw(10) << "its/dyn"
              << std::setw(11) << "s/dyn"
              << "\n";
}

solid::SolidParameters quiet(solid::SolidParameters p)
{
  p.newton_monitor = false;
  return p;
}

void shells()
{
  if (rank == 0)
    std::cout << "\nSpherical shell octant (R_i 2.2 mm, wall 0.2 mm, E 0.69 "
                 "MPa, nu 0.45): 40 mmHg in 2 load steps, then 3 BDF "
                 "steps of 8 us at 44 mmHg\n";
  header();
  for (double h : {0.2, 0.1, 0.07, 0.05})
  {
    TetMesh serial;
    if (rank == 0)
    {
      meshing::SphericalShellOptions options;
      options.mesh_size = h;
      serial = meshing::spherical_shell(options);
    }
    solid::SolidParameters p;
    p.material_constants["youngs_modulus"] = {{tags::aneurysm, 0.69e6}};
    p.clamped_facets = {};
    solid::Hyperelasticity wall(distribute(MPI_COMM_WORLD, serial, 1e-3),
                                quiet(p));
    for (int axis = 0; axis < 3; ++axis)
      wall.add_symmetry_plane(axis);
    Timing t;
    static_ramp(wall, 2, t);
    dynamic_steps(wall, 3, 8e-6, t);
    row("shell h=" + std::to_string(h).substr(0, 4), wall, t);
  }
}

/// Inner radial displacement of the h = 0.1 mm shell at 40 mmHg for several
/// stabilisation parameters alpha (tau = alpha h^2 / (2 mu)) and two
/// Poisson ratios: the sensitivity of the answer to the stabilisation.
void stabilisation()
{
  TetMesh serial;
  if (rank == 0)
  {
    meshing::SphericalShellOptions options;
    options.mesh_size = 0.1;
    serial = meshing::spherical_shell(options);
  }
  TaggedMesh mesh = distribute(MPI_COMM_WORLD, serial, 1e-3);
  if (rank == 0)
    std::cout << "\nShell h = 0.1 mm at 40 mmHg: mean inner u_r [m] against "
                 "the stabilisation parameter alpha\n"
              << std::setw(8) << "alpha" << std::setw(16) << "nu = 0.45"
              << std::setw(16) << "nu = 0.499" << std::setw(10) << "its\n";
  for (double alpha : {0.01, 0.1, 1.0, 10.0})
  {
    std::array<double, 2> u{};
    int its = 0;
    for (int k = 0; k < 2; ++k)
    {
      solid::SolidParameters p;
      p.material_constants["youngs_modulus"] = {{tags::aneurysm, 0.69e6}};
      p.clamped_facets = {};
      p.poisson_ratio = k == 0 ? 0.45 : 0.499;
      p.stabilisation_alpha = alpha;
      solid::Hyperelasticity wall(mesh, quiet(p));
      for (int axis = 0; axis < 3; ++axis)
        wall.add_symmetry_plane(axis);
      wall.set_pressure(pressure_40mmHg);
      its += wall.solve_static(0.5).iterations;
      its += wall.solve_static(1.0).iterations;
      u[k] = solid::WallQuantities(wall).mean_radial_displacement();
    }
    if (rank == 0)
      std::cout << std::setw(8) << alpha << std::setw(16)
                << std::setprecision(8) << u[0] << std::setw(16) << u[1]
                << std::setw(9) << its << std::endl;
  }
}

/// Volume [m^3] of the sac cells of the fluid mesh (mm input).
double sac_volume(const TetMesh& fluid)
{
  double volume = 0;
  for (std::int64_t c = 0; c < fluid.num_cells(); ++c)
  {
    if (fluid.cell_tags[c] != tags::sac)
      continue;
    const double* x[4];
    for (int i = 0; i < 4; ++i)
      x[i] = &fluid.x[3 * fluid.cells[4 * c + i]];
    double e[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        e[i][j] = x[i + 1][j] - x[0][j];
    volume += std::abs(e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
                       e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
                       e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0])) /
              6;
  }
  return volume * 1e-9;
}

void r_walls(const std::vector<std::string>& levels)
{
  const meshing::AneurysmGeometry geometry;
  std::vector<std::array<double, 4>> inflation;
  if (rank == 0)
    std::cout << "\nR2 wall (E artery 6.9 MPa, aneurysm 0.69 MPa, nu 0.45, "
                 "clamped annuli): 40 mmHg in 4 load steps, then 3 BDF "
                 "steps of 5 ms at 44 mmHg\n";
  header();
  for (const std::string& level : levels)
  {
    TetMesh solid_mesh;
    double V_sac = 0;
    if (rank == 0)
    {
      auto start = std::chrono::steady_clock::now();
      DomainMeshes domain = split_fluid_solid(
          meshing::mesh_aneurysm(geometry, meshing::aneurysm_sizes(level)));
      std::cout << "  (" << level << ": meshed in " << seconds_since(start)
                << " s, " << domain.solid.num_cells() << " solid cells)"
                << std::endl;
      V_sac = sac_volume(domain.fluid);
      solid_mesh = std::move(domain.solid);
    }
    MPI_Bcast(&V_sac, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
    solid::SolidParameters p; // defaults: R2 moduli, clamped annuli
    solid::Hyperelasticity wall(distribute(MPI_COMM_WORLD, solid_mesh, 1e-3),
                                quiet(p));
    solid::WallQuantities q(wall);
    Timing t;
    static_ramp(wall, 4, t);
    const double R_t = geometry.torus_radius * 1e-3;
    const double r_t = geometry.lumen_radius * 1e-3;
    auto in_sac = [R_t, r_t](const std::array<double, 3>& X)
    {
      const double rho = std::hypot(X[0], X[1]) - R_t;
      return std::hypot(rho, X[2]) > r_t * (1 + 1e-6);
    };
    inflation.push_back({q.max_displacement(), q.fsi_swept_volume(in_sac),
                         V_sac, double(wall.num_dofs())});
    dynamic_steps(wall, 3, 5e-3, t);
    row("R " + level, wall, t);
  }
  if (rank == 0)
  {
    std::cout << "\nR2 static inflation to 40 mmHg\n"
              << std::setw(10) << "level" << std::setw(10) << "dofs"
              << std::setw(16) << "max |u| [mm]" << std::setw(18)
              << "sac V0 [mm^3]" << std::setw(18) << "sac dV [mm^3]"
              << std::setw(12) << "dV/V0 [%]\n";
    for (std::size_t k = 0; k < levels.size(); ++k)
    {
      auto [umax, dV, V0, dofs] = inflation[k];
      std::cout << std::setw(10) << levels[k] << std::setw(10) << dofs
                << std::setw(16) << umax * 1e3 << std::setw(18) << V0 * 1e9
                << std::setw(18) << dV * 1e9 << std::setw(12) << 100 * dV / V0
                << "\n";
    }
    std::cout << "(sac dV: volume swept by the Γ_FSI facets of the bulge, "
                 "centroid farther than r_t from the centreline; the neck "
                 "surface's own motion is not counted)\n";
  }
}

/// A coupling loop's use of the wall: each of 3 BDF steps of 5 ms is
/// solved 8 times with a load that converges like a fixed point (pressure
/// 44 mmHg x (1 + 0.05 (-1/2)^k)), each solve starting from the last,
/// then committed. Full Newton against reuse_jacobian (modified Newton).
void coupled_solves(const std::vector<std::string>& levels)
{
  const meshing::AneurysmGeometry geometry;
  if (rank == 0)
    std::cout << "\nR2 wall, 3 steps of 5 ms after 40 mmHg, 8 solves per "
                 "step (coupling-like loads): per solve\n"
              << std::setw(10) << "level" << std::setw(8) << "dofs"
              << std::setw(8) << "reuse" << std::setw(10) << "Newton"
              << std::setw(10) << "factor." << std::setw(10) << "s/solve"
              << std::setw(10) << "s J" << std::setw(10) << "s linear"
              << std::setw(10) << "s resid." << std::setw(16) << "max |u| [m]"
              << "\n";
  for (const std::string& level : levels)
  {
    TetMesh solid_mesh;
    if (rank == 0)
      solid_mesh =
          split_fluid_solid(
              meshing::mesh_aneurysm(geometry, meshing::aneurysm_sizes(level)))
              .solid;
    const TaggedMesh mesh = distribute(MPI_COMM_WORLD, solid_mesh, 1e-3);
    for (bool reuse : {false, true})
    {
      solid::SolidParameters p;
      p.reuse_jacobian = reuse;
      solid::Hyperelasticity wall(mesh, quiet(p));
      wall.set_pressure(pressure_40mmHg);
      wall.solve_static(0.5);
      wall.solve_static(1.0);
      const int steps = 3, solves = 8;
      solid::NewtonReport sum;
      auto start = std::chrono::steady_clock::now();
      for (int n = 0; n < steps; ++n)
      {
        for (int k = 0; k < solves; ++k)
        {
          wall.set_pressure(1.1 * pressure_40mmHg *
                            (1 + 0.05 * std::pow(-0.5, k)));
          const solid::NewtonReport r = wall.solve_step(n * 5e-3, 5e-3);
          sum.iterations += r.iterations;
          sum.factorisations += r.factorisations;
          sum.time_jacobian += r.time_jacobian;
          sum.time_linear_solve += r.time_linear_solve;
          sum.time_residual += r.time_residual;
        }
        wall.advance();
      }
      const double per = 1.0 / (steps * solves);
      const double seconds = seconds_since(start) * per;
      const double u_max = solid::WallQuantities(wall).max_displacement();
      if (rank == 0)
        std::cout << std::setw(10) << level << std::setw(8) << wall.num_dofs()
                  << std::setw(8) << (reuse ? "yes" : "no") << std::setw(10)
                  << std::setprecision(3) << sum.iterations * per
                  << std::setw(10) << sum.factorisations * per << std::setw(10)
                  << seconds << std::setw(10) << sum.time_jacobian * per
                  << std::setw(10) << sum.time_linear_solve * per
                  << std::setw(10) << sum.time_residual * per << std::setw(16)
                  << std::setprecision(10) << u_max << std::endl;
    }
  }
}
} // namespace

int main(int argc, char** argv)
{
  PetscInitialize(&argc, &argv, nullptr, nullptr);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  {
    const std::string what = argc > 1 ? argv[1] : "all";
    std::vector<std::string> levels;
    for (int i = 2; i < argc && argv[i][0] != '-'; ++i)
      levels.push_back(argv[i]);
    if (levels.empty())
      levels = {"coarse", "medium"};
    if (what == "shell" || what == "all")
      shells();
    if (what == "alpha" || what == "all")
      stabilisation();
    if (what == "r" || what == "all")
      r_walls(levels);
    if (what == "coupled" || what == "all")
      coupled_solves(levels);
  }
  PetscFinalize();
  return 0;
}
