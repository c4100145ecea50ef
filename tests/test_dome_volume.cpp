// ctest-ranks: 1 2
// ctest-libs: anxfsi_solid anxfsi_meshing
// ctest-timeout: 300
// solid::DomeVolume, the lumen patch of the aneurysm wall closed by a cone
// from its loop's centroid. On the octant of a spherical shell (the patch:
// the whole inner octant; its loop: three quarter circles in the symmetry
// planes) the closed volume is exactly a^3 (pi/6 - 1/3): the octant's
// pi a^3 / 6 minus the three cones from the loop centroid c = (4a/3pi)
// (1,1,1) over the quarter discs (a^3/9 each). It converges at second
// order on three meshes; rigid motions leave it unchanged and a scaling by s
// multiplies it by s^3, to round-off; its first-order change under u = eps X
// is eps a times the octant's area; the partitioned mesh gives the serial
// value. On the R geometry (coarse level) the loop is the conforming weak
// region's curve at 1.515 mm from the centreline, and the volume is again
// invariant and cubic.
#include "anxfsi/core/mesh_measures.h"
#include "anxfsi/core/tags.h"
#include "anxfsi/solid/dome_volume.h"
#include "meshing/benchmark_family.h"
#include "meshing/spherical_shell.h"
#include <basix/finite-element.h>
#include <cmath>
#include <dolfinx/fem/FunctionSpace.h>
#include <dolfinx/fem/utils.h>
#include <gtest/gtest.h>
#include <iomanip>
#include <iostream>
#include <numbers>

using namespace anxfsi;

namespace
{
constexpr double a = 2.2e-3; // lumen radius [m]
const double exact_octant = a * a * a * (std::numbers::pi / 6 - 1.0 / 3);

int world_rank()
{
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
}

TetMesh octant_shell(double mesh_size_mm)
{
  meshing::SphericalShellOptions options;
  options.mesh_size = mesh_size_mm;
  return meshing::spherical_shell(options);
}

/// The P1 vector space the wall's vertex displacement lives in.
std::shared_ptr<dolfinx::fem::FunctionSpace> vertex_space(const TaggedMesh& m)
{
  const basix::FiniteElement e = basix::create_element(
      basix::element::family::P, basix::cell::type::tetrahedron, 1,
      basix::element::lagrange_variant::equispaced, false);
  return std::make_shared<dolfinx::fem::FunctionSpace>(
      dolfinx::fem::create_functionspace(m.mesh, e, 3));
}

using Map = std::function<std::array<double, 3>(const std::array<double, 3>&)>;

/// u = phi(X) - X at the vertices.
std::shared_ptr<dolfinx::fem::Function<double>>
displacement(std::shared_ptr<dolfinx::fem::FunctionSpace> V, const Map& phi)
{
  auto u = std::make_shared<dolfinx::fem::Function<double>>(V);
  u->interpolate(
      [&](const xt::xtensor<double, 2>& X)
      {
        xt::xarray<double> v = xt::zeros<double>({std::size_t(3), X.shape(1)});
        for (std::size_t j = 0; j < X.shape(1); ++j)
        {
          const auto y = phi({X(0, j), X(1, j), X(2, j)});
          for (int k = 0; k < 3; ++k)
            v(k, j) = y[k] - X(k, j);
        }
        return v;
      });
  return u;
}

/// A rotation by `angle` about the unit axis n, then a translation t.
Map rigid(std::array<double, 3> n, double angle, std::array<double, 3> t)
{
  return [=](const std::array<double, 3>& x)
  {
    const double c = std::cos(angle), s = std::sin(angle);
    const double nx = n[0] * x[0] + n[1] * x[1] + n[2] * x[2];
    const std::array<double, 3> cross{n[1] * x[2] - n[2] * x[1],
                                      n[2] * x[0] - n[0] * x[2],
                                      n[0] * x[1] - n[1] * x[0]};
    std::array<double, 3> y;
    for (int k = 0; k < 3; ++k)
      y[k] = c * x[k] + s * cross[k] + (1 - c) * nx * n[k] + t[k];
    return y;
  };
}
} // namespace

TEST(DomeVolume, OctantConvergesToTheExactConeClosedVolume)
{
  const std::vector<double> sizes{0.2, 0.1, 0.05};
  std::vector<double> errors;
  if (world_rank() == 0)
    std::cout << "octant of the shell, exact a^3 (pi/6 - 1/3) = "
              << std::setprecision(10) << exact_octant * 1e9 << " mm^3\n"
              << "  h [mm]  facets  loop edges  V [mm^3]        rel. error  "
                 "rate\n";
  for (double h : sizes)
  {
    TetMesh serial;
    if (world_rank() == 0)
      serial = octant_shell(h);
    const TaggedMesh m = distribute(MPI_COMM_WORLD, serial, 1e-3);
    const solid::DomeVolume dome(m, vertex_space(m));
    const double v = dome.reference_volume();
    errors.push_back(std::abs(v - exact_octant) / exact_octant);
    if (world_rank() == 0)
    {
      std::cout << "  " << std::setw(6) << h << "  " << std::setw(6)
                << dome.num_facets() << "  " << std::setw(10)
                << dome.num_loop_edges() << "  " << std::setprecision(10)
                << std::setw(14) << v * 1e9 << "  " << std::setprecision(3)
                << std::setw(10) << errors.back();
      if (errors.size() > 1)
        std::cout << "  "
                  << std::log(errors[errors.size() - 2] / errors.back()) /
                         std::log(2.0);
      std::cout << "\n";
    }
    EXPECT_GT(dome.num_loop_edges(), 0);
  }
  // Faceting of the sphere and of the loop arcs: second order.
  for (std::size_t k = 1; k < errors.size(); ++k)
    EXPECT_GT(std::log(errors[k - 1] / errors[k]) / std::log(2.0), 1.7);
  EXPECT_LT(errors.back(), 1e-3);
}

TEST(DomeVolume, RigidMotionsKeepItAndScalingCubesIt)
{
  TetMesh serial;
  if (world_rank() == 0)
    serial = octant_shell(0.1);
  const TaggedMesh m = distribute(MPI_COMM_WORLD, serial, 1e-3);
  auto V = vertex_space(m);
  const solid::DomeVolume dome(m, V);
  const double v0 = dome.reference_volume();
  const double translated =
      dome.volume(*displacement(V, rigid({1, 0, 0}, 0, {1e-3, -2e-3, 0.5e-3})));
  const double n = 1 / std::sqrt(14.0);
  const double turned = dome.volume(
      *displacement(V, rigid({n, 2 * n, 3 * n}, 0.7, {-0.3e-3, 0.2e-3, 4e-3})));
  const double s = 1.1;
  const double scaled = dome.volume(*displacement(
      V,
      [&](const std::array<double, 3>& x) {
        return std::array<double, 3>{s * x[0], s * x[1], s * x[2]};
      }));
  if (world_rank() == 0)
    std::cout << std::setprecision(3) << "V0 " << v0 * 1e9
              << " mm^3; relative change: translated " << translated / v0 - 1
              << ", rotated and translated " << turned / v0 - 1
              << ", scaled by 1.1 / 1.1^3 " << scaled / (s * s * s * v0) - 1
              << "\n";
  // The first-order change of u = eps X: eps a times the area of the
  // octant pi a^2 / 2 (the sphere: X . n = a), to the faceting error.
  const double eps = 1e-3;
  auto stretch = displacement(V,
                              [&](const std::array<double, 3>& x)
                              {
                                return std::array<double, 3>{(1 + eps) * x[0],
                                                             (1 + eps) * x[1],
                                                             (1 + eps) * x[2]};
                              });
  const double flux_exact = eps * a * std::numbers::pi * a * a / 2;
  const double flux = dome.linearised_change(*stretch);
  const double area_exact = std::numbers::pi * a * a / 2;
  if (world_rank() == 0)
    std::cout << "linearised change of u = 1e-3 X: relative error "
              << flux / flux_exact - 1
              << "; patch area: " << dome.reference_area() / area_exact - 1
              << "\n";
  EXPECT_NEAR(flux / flux_exact, 1, 3e-3);
  EXPECT_NEAR(dome.reference_area() / area_exact, 1, 3e-3);
  EXPECT_NEAR(translated / v0, 1, 1e-12);
  EXPECT_NEAR(turned / v0, 1, 1e-12);
  EXPECT_NEAR(scaled / (s * s * s * v0), 1, 1e-12);
}

TEST(DomeVolume, PartitionedEqualsSerial)
{
  // Every rank meshes the same octant: once on its own, once shared.
  const TetMesh serial = octant_shell(0.1);
  const TaggedMesh alone = distribute(MPI_COMM_SELF, serial, 1e-3);
  const TaggedMesh shared =
      distribute(MPI_COMM_WORLD, world_rank() == 0 ? serial : TetMesh{}, 1e-3);
  // A motion that moves the loop and changes the volume.
  const Map bulge = [](const std::array<double, 3>& x)
  {
    const double f = 1 + 40 * x[0] + 3e4 * x[1] * x[2];
    return std::array<double, 3>{f * x[0], f * x[1] + 0.1 * x[2], f * x[2]};
  };
  std::array<double, 2> values[2];
  std::array<std::int64_t, 2> counts[2];
  int k = 0;
  for (const TaggedMesh* m : {&alone, &shared})
  {
    auto V = vertex_space(*m);
    const solid::DomeVolume dome(*m, V);
    values[k] = {dome.reference_volume(), dome.volume(*displacement(V, bulge))};
    counts[k] = {dome.num_facets(), dome.num_loop_edges()};
    ++k;
  }
  if (world_rank() == 0)
    std::cout << std::setprecision(12) << "serial V0 " << values[0][0] * 1e9
              << " V " << values[0][1] * 1e9 << " mm^3; partitioned V0 "
              << values[1][0] * 1e9 << " V " << values[1][1] * 1e9 << " mm^3\n";
  EXPECT_EQ(counts[0], counts[1]);
  for (int i = 0; i < 2; ++i)
    EXPECT_NEAR(values[1][i] / values[0][i], 1, 1e-12);
  EXPECT_GT(std::abs(values[0][1] / values[0][0] - 1), 0.05); // it moved
}

TEST(DomeVolume, BenchmarkLoopIsTheWeakRegionCurve)
{
  // The conforming weak region (the default rule) at the coarse level.
  const meshing::AneurysmGeometry g;
  DomainMeshes both;
  if (world_rank() == 0)
    both = split_fluid_solid(
        meshing::mesh_aneurysm(g, meshing::aneurysm_sizes("coarse")));
  const TaggedMesh solid = distribute(MPI_COMM_WORLD, both.solid, 1e-3);
  const TaggedMesh fluid = distribute(MPI_COMM_WORLD, both.fluid, 1e-3);
  auto V = vertex_space(solid);
  const solid::DomeVolume dome(solid, V);
  // Every loop vertex is on the weak region's curve.
  double worst = 0;
  for (const auto& p : dome.loop_points())
  {
    const double mm[3] = {p[0] * 1e3, p[1] * 1e3, p[2] * 1e3};
    worst = std::max(worst, std::abs(meshing::centreline_distance(g, mm) -
                                     g.weak_region_distance));
  }
  MPI_Allreduce(MPI_IN_PLACE, &worst, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  const double sac = measure(fluid).volume_per_tag.at(tags::sac);
  const double s = 0.9;
  const double scaled = dome.volume(*displacement(
      V,
      [&](const std::array<double, 3>& x) {
        return std::array<double, 3>{s * x[0], s * x[1], s * x[2]};
      }));
  const double turned =
      dome.volume(*displacement(V, rigid({0, 0, 1}, 0.3, {0, 1e-3, 0})));
  if (world_rank() == 0)
    std::cout << std::setprecision(5) << "R coarse: dome patch "
              << dome.num_facets() << " facets, loop " << dome.num_loop_edges()
              << " edges; V0 dome " << dome.reference_volume() * 1e9
              << " mm^3, cell-tag sac " << sac * 1e9
              << " mm^3; loop vertices off the curve by <= " << worst
              << " mm\n";
  EXPECT_LT(worst, 1e-6);
  EXPECT_GT(dome.num_loop_edges(), 12);
  EXPECT_LT(dome.num_loop_edges(), dome.num_facets() / 4);
  // The cone closes the neck: the dome holds less than the sphere of radius
  // 2.2 mm and more than its part above the neck circle.
  const double sphere = 4.0 / 3 * std::numbers::pi * a * a * a;
  EXPECT_LT(dome.reference_volume(), sphere);
  EXPECT_GT(dome.reference_volume(), 0.5 * sphere);
  EXPECT_NEAR(scaled / (s * s * s * dome.reference_volume()), 1, 1e-12);
  EXPECT_NEAR(turned / dome.reference_volume(), 1, 1e-12);
}
