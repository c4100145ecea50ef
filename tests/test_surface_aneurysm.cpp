// ctest-libs: anxfsi_meshing
// The aneurysm found without a ball (meshing/surface_aneurysm.h): on the
// synthetic Y with a spherical bulge against the exact sphere cap, refused
// on the plain Y (its junction is no dilation), and on the basilar tip
// against the case's ball and the README's inscribed sphere.
#include "anxfsi/core/tags.h"
#include "anxfsi/core/tet_geometry.h"
#include "meshing/domes.h"
#include "meshing/surface_family.h"
#include "meshing/surface_io.h"
#include "open_y.h"
#include <cmath>
#include <filesystem>
#include <functional>
#include <gtest/gtest.h>
#include <iostream>

using namespace anxfsi;
using namespace anxfsi::meshing;
namespace fs = std::filesystem;

namespace
{
fs::path scratch()
{
  fs::path dir = fs::temp_directory_path() / "anxfsi-test-aneurysm";
  fs::create_directories(dir);
  return dir;
}

/// Areas of the found patch, of a reference set of triangles and of both.
struct Overlap
{
  double found = 0, reference = 0, both = 0;
  double jaccard() const { return both / (found + reference - both); }
};

Overlap overlap(const LumenSurface& lumen,
                const std::function<bool(const Point&)>& reference)
{
  Overlap o;
  for (std::size_t t = 0; t < lumen.triangles.size() / 3; ++t)
  {
    const Point a = geometry::node(lumen.x, lumen.triangles[3 * t]),
                b = geometry::node(lumen.x, lumen.triangles[3 * t + 1]),
                c = geometry::node(lumen.x, lumen.triangles[3 * t + 2]);
    const Point g{(a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3,
                  (a[2] + b[2] + c[2]) / 3};
    const double area = geometry::triangle_area(a, b, c);
    const bool found = lumen.patch[t] == 1, ref = reference(g);
    o.found += found ? area : 0;
    o.reference += ref ? area : 0;
    o.both += found && ref ? area : 0;
  }
  std::cout << "found " << o.found << ", reference " << o.reference << ", both "
            << o.both << ": both / found " << o.both / o.found
            << ", both / reference " << o.both / o.reference
            << ", intersection / union " << o.jaccard() << "\n";
  return o;
}

std::int64_t count_cells(const TetMesh& m, std::int32_t tag)
{
  return std::count(m.cell_tags.begin(), m.cell_tags.end(), tag);
}

/// The message of the refusal meshing `spec` ends in ("" if it meshes).
std::string meshing_error(const VesselSurfaceSpec& spec)
{
  try
  {
    VesselSurfaceReport report;
    mesh_vessel_surface(spec, report);
  }
  catch (const std::runtime_error& e)
  {
    return e.what();
  }
  return "";
}

} // namespace

TEST(SurfaceAneurysm, BulgeOnTheYAgainstTheSphereCap)
{
  // A sphere of radius 2 whose centre is 2.3 from the trunk's axis (r 1):
  // a side-wall aneurysm between the inlet and the junction.
  const test::Bulge bulge{{2.3, -3.5, 0}, 2.0};
  double cap_area = 0;
  const test::OpenY y = test::open_y(0.2, bulge, &cap_area);
  write_stl(y.wall, scratch() / "bulge.stl", "wall");
  VesselSurfaceSpec spec;
  spec.file = scratch() / "bulge.stl";
  spec.aneurysm_auto = true;
  VesselSurfaceReport report;
  const TetMesh m = mesh_vessel_surface(spec, report);
  print_report(std::cout, report, "mm");
  ASSERT_TRUE(report.aneurysm);
  const Point c{bulge.centre[0], bulge.centre[1], bulge.centre[2]};
  // On the cap: on the sphere to the faceting's sagitta.
  const Overlap o =
      overlap(report.lumen,
              [&](const Point& g)
              {
                return std::abs(geometry::norm(geometry::sub(g, c)) -
                                bulge.radius) < 0.02 * bulge.radius;
              });
  std::cout << "exact cap area (OCC) " << cap_area << ", faceted "
            << o.reference << "\n";
  EXPECT_NEAR(o.reference / cap_area, 1, 0.03);
  EXPECT_GT(o.jaccard(), 0.9);
  EXPECT_NEAR(o.found / cap_area, 1, 0.1);
  // The equivalent ball is the bulge's sphere.
  const AneurysmRegion& r = *report.aneurysm;
  EXPECT_LT(geometry::norm(geometry::sub(r.ball_centre, c)),
            0.1 * bulge.radius);
  EXPECT_NEAR(r.ball_radius / bulge.radius, 1, 0.05);
  // The junction (a ball of r 1 at the origin) stays out.
  EXPECT_LT(r.outside_largest, spec.aneurysm_ratio * r.vessel_radius);
  ASSERT_EQ(r.necks.size(), 1u);
  EXPECT_GT(count_cells(m, tags::sac), 0);
}

TEST(SurfaceAneurysm, RefusedWithoutADilation)
{
  const test::OpenY y = test::open_y(0.3);
  write_stl(y.wall, scratch() / "plain_y.stl", "wall");
  VesselSurfaceSpec spec;
  spec.file = scratch() / "plain_y.stl";
  spec.aneurysm_auto = true;
  const std::string error = meshing_error(spec);
  std::cout << error << "\n";
  EXPECT_NE(error.find("no aneurysm found (no dilation)"), std::string::npos)
      << error;
}

TEST(SurfaceAneurysm, BasilarTipAgainstTheCaseBall)
{
  VesselSurfaceSpec spec;
  spec.file =
      fs::path(ANXFSI_SOURCE_DIR) / "tests/data/basilar_tip/wall_open.stl.gz";
  spec.aneurysm_auto = true;
  VesselSurfaceReport report;
  const TetMesh m = mesh_vessel_surface(spec, report);
  print_report(std::cout, report, "mm");
  ASSERT_TRUE(report.aneurysm);
  // cases/basilar_tip.toml's ball.
  const Point centre{53.9, 43.2, 35.7};
  const Overlap o =
      overlap(report.lumen, [&](const Point& g)
              { return geometry::norm(geometry::sub(g, centre)) < 3.6; });
  // The ball holds only the dome's top: its wall is inside the region,
  // which goes on down to the neck (docs/results/surface).
  EXPECT_GT(o.both / o.reference, 0.95);
  EXPECT_GT(o.found, 2 * o.reference);
  EXPECT_LT(o.found, 4 * o.reference);
  // README: the largest inscribed sphere, r 3.1 at (53.9, 43.2, 35.7).
  const AneurysmRegion& r = *report.aneurysm;
  const double off = geometry::norm(geometry::sub(r.ball_centre, centre));
  std::cout << "equivalent ball " << off << " mm from the README's, radius "
            << r.ball_radius << " (README 3.1)\n";
  EXPECT_LT(off, 1.0);
  EXPECT_NEAR(r.ball_radius / 3.1, 1, 0.1);
  EXPECT_GT(count_cells(m, tags::sac), 0);
}

TEST(SurfaceAneurysm, WallThicknessByRegion)
{
  // The Y with a wall of 0.1 x the local radius on the artery and a
  // constant 0.05 on the aneurysm (here the case's ball over the
  // junction): the extruded thickness, measured as each outer node's
  // distance from the lumen, against the asked one.
  const test::OpenY y = test::open_y(0.25);
  write_stl(y.wall, scratch() / "y_wall.stl", "wall");
  VesselSurfaceSpec spec;
  spec.file = scratch() / "y_wall.stl";
  spec.aneurysm = Ball{{0, 0, 0}, 1.2};
  spec.wall_thickness = 0.1;
  spec.wall_thickness_aneurysm = 0.05;
  spec.wall_thickness_radius_fraction = 0.1;
  VesselSurfaceReport report;
  const TetMesh m = mesh_vessel_surface(spec, report);
  print_report(std::cout, report, "mm");
  std::vector<std::array<Point, 3>> lumen;
  std::vector<std::int64_t> outer;
  for (std::int64_t f = 0; f < m.num_facets(); ++f)
  {
    const std::int64_t* v = &m.facets[3 * f];
    if (m.facet_tags[f] == tags::fsi)
      lumen.push_back({geometry::node(m.x, v[0]), geometry::node(m.x, v[1]),
                       geometry::node(m.x, v[2])});
    else if (m.facet_tags[f] == tags::exterior)
      outer.insert(outer.end(), v, v + 3);
  }
  std::sort(outer.begin(), outer.end());
  outer.erase(std::unique(outer.begin(), outer.end()), outer.end());
  // Where the answer is plain: the middle of the trunk (r 1), of branch 2
  // (r 0.7, at 135 degrees) and the junction's top, inside the ball.
  const double s = std::sqrt(0.5);
  struct Probe
  {
    const char* where;
    std::function<bool(const Point&)> in;
    double asked;
    double worst = 0;
    int count = 0;
  };
  std::vector<Probe> probes{
      {"trunk", [](const Point& p) { return p[1] > -5 && p[1] < -2; }, 0.1},
      {"branch 2",
       [s](const Point& p)
       {
         const double along = -s * p[0] + s * p[1];
         return along > 3 && along < 6.5;
       },
       0.07},
      {"aneurysm (junction top)",
       [](const Point& p) { return p[2] > 0.9 && geometry::norm(p) < 1.15; },
       0.05}};
  for (auto v : outer)
  {
    const Point p = geometry::node(m.x, v);
    for (Probe& probe : probes)
    {
      if (!probe.in(p))
        continue;
      double d = 1e300;
      for (const auto& t : lumen)
        if (geometry::norm(geometry::sub(p, t[0])) < 1.0)
          d = std::min(d,
                       meshing::point_triangle_distance(p, t[0], t[1], t[2]));
      probe.worst = std::max(probe.worst, std::abs(d / probe.asked - 1));
      ++probe.count;
    }
  }
  for (const Probe& probe : probes)
  {
    std::cout << probe.where << ": " << probe.count
              << " outer nodes, thickness asked " << probe.asked
              << ", largest relative difference " << probe.worst << "\n";
    EXPECT_GT(probe.count, 10) << probe.where;
    EXPECT_LT(probe.worst, 0.05) << probe.where;
  }
  EXPECT_GT(count_cells(m, tags::aneurysm), 0);
}

TEST(SurfaceAneurysm, WallFoldingAtASharpNeckRefused)
{
  // The bulge meets the trunk along a sharp crease (no fillet): the outer
  // surface extruded there comes within 0.3 t of the lumen, for any t.
  const test::OpenY y = test::open_y(0.25, test::Bulge{{2.3, -3.5, 0}, 2.0});
  write_stl(y.wall, scratch() / "bulge_wall.stl", "wall");
  VesselSurfaceSpec spec;
  spec.file = scratch() / "bulge_wall.stl";
  spec.aneurysm_auto = true;
  spec.wall_thickness = 0.1;
  spec.wall_thickness_aneurysm = 0.05;
  const std::string error = meshing_error(spec);
  std::cout << error << "\n";
  EXPECT_NE(error.find("cannot be extruded"), std::string::npos) << error;
}
