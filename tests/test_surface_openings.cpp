// ctest-libs: anxfsi_meshing
// The vessel-surface pipeline (meshing/surface_*.h) on a synthetic open Y
// bifurcation written as STL and as VTP: openings, radii, names and tags
// found, volume and areas against OpenCASCADE's; the fluid boundary layer
// on a straight tube (its shells at their heights); bad surfaces refused
// with their cause; the basilar tip's openings against its README.
#include "anxfsi/core/tags.h"
#include "meshing/domes.h"
#include "meshing/gmsh_model.h"
#include "meshing/mesh_quality.h"
#include "meshing/surface_family.h"
#include "meshing/surface_io.h"
#include "open_y.h"
#include <cmath>
#include <filesystem>
#include <fstream>
#include <gmsh.h>
#include <gtest/gtest.h>
#include <iomanip>
#include <iostream>
#include <map>
#include <set>

using namespace anxfsi;
using namespace anxfsi::meshing;
using anxfsi::test::open_y;
using anxfsi::test::OpenY;
namespace fs = std::filesystem;

namespace
{

void write_vtp(const LumenSurface& s, const fs::path& file)
{
  std::ofstream out(file);
  out.precision(17);
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" "
         "version=\"1.0\" byte_order=\"LittleEndian\">\n<PolyData>\n"
      << "<Piece NumberOfPoints=\"" << s.x.size() / 3 << "\" NumberOfPolys=\""
      << s.triangles.size() / 3 << "\">\n<Points><DataArray type=\"Float64\" "
      << "NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (double v : s.x)
    out << v << " ";
  out << "\n</DataArray></Points>\n<Polys>\n<DataArray type=\"Int64\" "
         "Name=\"connectivity\" format=\"ascii\">\n";
  for (auto v : s.triangles)
    out << v << " ";
  out << "\n</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" "
         "format=\"ascii\">\n";
  for (std::size_t t = 1; t <= s.triangles.size() / 3; ++t)
    out << 3 * t << " ";
  out << "\n</DataArray>\n</Polys>\n</Piece>\n</PolyData>\n</VTKFile>\n";
}

fs::path scratch()
{
  fs::path dir = fs::temp_directory_path() / "anxfsi-test-surface";
  fs::create_directories(dir);
  return dir;
}

std::string error_of(const VesselSurfaceSpec& spec, bool full = false)
{
  try
  {
    VesselSurfaceReport report;
    if (full)
      mesh_vessel_surface(spec, report);
    else
      prepare_vessel_surface(spec, report);
  }
  catch (const std::runtime_error& e)
  {
    return e.what();
  }
  return "";
}

double facet_area(const TetMesh& m, std::int32_t tag)
{
  double area = 0;
  for (std::int64_t f = 0; f < m.num_facets(); ++f)
  {
    if (m.facet_tags[f] != tag)
      continue;
    std::array<std::array<double, 3>, 3> p;
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        p[j][k] = m.x[3 * m.facets[3 * f + j] + k];
    const double u[3] = {p[1][0] - p[0][0], p[1][1] - p[0][1],
                         p[1][2] - p[0][2]};
    const double v[3] = {p[2][0] - p[0][0], p[2][1] - p[0][1],
                         p[2][2] - p[0][2]};
    area +=
        0.5 * std::hypot(u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                         u[0] * v[1] - u[1] * v[0]);
  }
  return area;
}

double cell_volume(const TetMesh& m)
{
  double volume = 0;
  for (std::int64_t c = 0; c < m.num_cells(); ++c)
  {
    const std::int64_t* v = &m.cells[4 * c];
    double e[3][3];
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        e[j][k] = m.x[3 * v[j + 1] + k] - m.x[3 * v[0] + k];
    volume += std::abs(e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
                       e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
                       e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0])) /
              6;
  }
  return volume;
}
} // namespace

TEST(SurfaceOpenings, OpenYAsStlAndVtp)
{
  std::cout << std::setprecision(6);
  const OpenY y = open_y(0.2);
  const fs::path stl = scratch() / "open_y.stl", vtp = scratch() / "open_y.vtp";
  write_stl(y.wall, stl, "wall");
  write_vtp(y.wall, vtp);
  for (const fs::path& file : {stl, vtp})
  {
    VesselSurfaceSpec spec;
    spec.file = file;
    VesselSurfaceReport report;
    prepare_vessel_surface(spec, report);
    print_report(std::cout, report, "mm");
    ASSERT_EQ(report.openings.size(), 3u);
    const auto& o = report.openings;
    const double a = M_PI / 4;
    // name, exact centre, radius, outward normal
    const std::array<std::tuple<std::string, Point, double, Point>, 3> want{{
        {"inlet", {0, -6, 0}, 1.0, {0, -1, 0}},
        {"outlet_1",
         {6 * std::sin(a), 6 * std::cos(a), 0},
         0.8,
         {std::sin(a), std::cos(a), 0}},
        {"outlet_2",
         {-8 * std::sin(a), 8 * std::cos(a), 0},
         0.7,
         {-std::sin(a), std::cos(a), 0}},
    }};
    for (std::size_t i = 0; i < 3; ++i)
    {
      const auto& [name, centre, radius, normal] = want[i];
      EXPECT_EQ(o[i].name, name);
      for (int k = 0; k < 3; ++k)
      {
        EXPECT_NEAR(o[i].centre[k], centre[k], 1e-3 * radius) << name;
        EXPECT_NEAR(o[i].normal[k], normal[k], 1e-6) << name;
      }
      // The rim is a polygon inscribed in the circle: its equivalent radius
      // is a little smaller (0.99 for 20 sides).
      EXPECT_NEAR(o[i].radius / radius, 1, 0.012) << name;
      EXPECT_LT(o[i].off_plane, 1e-6); // the STL has 9 digits
    }
    EXPECT_NEAR(report.input_volume / y.volume, 1, 0.02);
    EXPECT_NEAR(report.input_wall_area / y.wall_area, 1, 0.02);
    std::cout << file.extension() << ": volume " << report.input_volume
              << " (OCC " << y.volume << "), wall area "
              << report.input_wall_area << " (OCC " << y.wall_area << ")\n";
  }
}

TEST(SurfaceOpenings, OpenYMeshTags)
{
  const OpenY y = open_y(0.25);
  const fs::path stl = scratch() / "open_y_mesh.stl";
  write_stl(y.wall, stl, "wall");
  VesselSurfaceSpec spec;
  spec.file = stl;
  spec.level = "fine";
  spec.wall_thickness = 0.15;
  spec.aneurysm = Ball{{0, 0, 0}, 1.2};
  VesselSurfaceReport report;
  const TetMesh m = mesh_vessel_surface(spec, report);
  print_report(std::cout, report, "mm");
  std::map<std::int32_t, std::int64_t> cells, facets;
  for (auto t : m.cell_tags)
    ++cells[t];
  for (auto t : m.facet_tags)
    ++facets[t];
  for (std::int32_t t : {tags::fluid, tags::sac, tags::artery, tags::aneurysm})
    EXPECT_GT(cells[t], 0) << tags::name_of(tags::cell_names, t);
  for (std::int32_t t :
       {std::int32_t(tags::inlet), tags::outlet_tag(1), tags::outlet_tag(2),
        std::int32_t(tags::fsi), std::int32_t(tags::exterior),
        std::int32_t(tags::clamp_inlet), std::int32_t(tags::clamp_outlet)})
    EXPECT_GT(facets[t], 0) << tags::facet_name(t);
  const double a_in = facet_area(m, tags::inlet),
               a_1 = facet_area(m, tags::outlet_tag(1)),
               a_2 = facet_area(m, tags::outlet_tag(2));
  std::cout << "inlet / outlet_1 / outlet_2 areas " << a_in << " " << a_1 << " "
            << a_2 << " (exact " << M_PI << " " << M_PI * 0.64 << " "
            << M_PI * 0.49 << ")\n";
  EXPECT_NEAR(a_in / M_PI, 1, 0.03);
  EXPECT_NEAR(a_1 / (M_PI * 0.64), 1, 0.03);
  EXPECT_NEAR(a_2 / (M_PI * 0.49), 1, 0.03);
  TetMesh fluid = m;
  fluid.cells.clear();
  for (std::int64_t c = 0; c < m.num_cells(); ++c)
    if (tags::is_fluid_cell(m.cell_tags[c]))
      fluid.cells.insert(fluid.cells.end(), &m.cells[4 * c],
                         &m.cells[4 * c] + 4);
  // The flow extensions add a prism of the opening's area and one radius.
  double exact = y.volume;
  for (const Opening& o : report.openings)
    exact += o.area * o.radius;
  const double v = cell_volume(fluid);
  std::cout << "fluid volume " << v << " (OCC with the extensions " << exact
            << ")\n";
  // Faceting a circle of radius r with edges of 0.2 r loses 0.7 % of its
  // area.
  EXPECT_NEAR(v / exact, 1, 0.02);
}

// An open straight tube of radius R along z, n facets round and m along.
LumenSurface open_tube(double radius, double length, int n, int m)
{
  LumenSurface s;
  for (int k = 0; k <= m; ++k)
    for (int i = 0; i < n; ++i)
    {
      const double a = 2 * M_PI * i / n;
      s.x.insert(s.x.end(),
                 {radius * std::cos(a), radius * std::sin(a), length * k / m});
    }
  for (int k = 0; k < m; ++k)
    for (int i = 0; i < n; ++i)
    {
      const std::int64_t a = k * n + i, b = k * n + (i + 1) % n, c = b + n,
                         d = a + n;
      s.triangles.insert(s.triangles.end(), {a, b, c, a, c, d});
    }
  return s;
}

// A tube of radius R turned by `turn` radians at a mitre (two straight legs
// of length L cut by the plane halfway between their axes): the crease on
// the outside of the turn is a valley seen from the lumen, where inward
// columns converge.
LumenSurface mitred_tube(double radius, double length, double turn, int n,
                         int m)
{
  const Point a{0, 0, 1}, b{std::sin(turn), 0, std::cos(turn)}; // the axes
  Point normal{a[0] + b[0], a[1] + b[1], a[2] + b[2]}; // of the mitre plane
  const double l = std::hypot(normal[0], normal[1], normal[2]);
  for (double& c : normal)
    c /= l;
  LumenSurface s;
  // Rings: leg A from z = -L to the mitre, then leg B from it to L along b.
  std::vector<Point> mitre(n);
  for (int i = 0; i < n; ++i)
  {
    const double phi = 2 * M_PI * i / n;
    const Point p{radius * std::cos(phi), radius * std::sin(phi), 0};
    mitre[i] = {p[0], p[1], -(p[0] * normal[0]) / normal[2]};
  }
  for (int k = 0; k <= 2 * m; ++k)
    for (int i = 0; i < n; ++i)
    {
      const Point& q = mitre[i];
      if (k <= m) // leg A, along a from z = -L to the mitre
        s.x.insert(s.x.end(),
                   {q[0], q[1], -length + double(k) / m * (q[2] + length)});
      else // leg B, from the mitre along b to the plane b.x = L
      {
        const double t =
            double(k - m) / m * (length - (q[0] * b[0] + q[2] * b[2]));
        s.x.insert(s.x.end(),
                   {q[0] + t * b[0], q[1] + t * b[1], q[2] + t * b[2]});
      }
    }
  for (int k = 0; k < 2 * m; ++k)
    for (int i = 0; i < n; ++i)
    {
      const std::int64_t p = k * n + i, q = k * n + (i + 1) % n, r = q + n,
                         u = p + n;
      s.triangles.insert(s.triangles.end(), {p, q, r, p, r, u});
    }
  return s;
}

TEST(SurfaceOpenings, CanonicalOrderNumbersEachRimInSequence)
{
  // gmsh's boundary-layer extrusion joins a rim's copied nodes in their
  // numbering order: a rim out of sequence folds its inner copy.
  LumenSurface tube = open_tube(1.5, 6, 24, 8), shuffled = tube;
  const std::size_t n = tube.x.size() / 3;
  std::vector<std::int64_t> perm(n);
  for (std::size_t i = 0; i < n; ++i)
    perm[i] = static_cast<std::int64_t>((7 * i + 3) % n); // 7 and n coprime
  for (std::size_t i = 0; i < n; ++i)
    std::copy_n(&tube.x[3 * i], 3, &shuffled.x[3 * perm[i]]);
  for (auto& v : shuffled.triangles)
    v = perm[v];
  canonical_order(tube);
  canonical_order(shuffled);
  EXPECT_EQ(tube.x, shuffled.x);
  EXPECT_EQ(tube.triangles, shuffled.triangles);
  // The two rims are nodes 0..23 and 24..47, each a chain of open edges.
  std::set<std::pair<std::int64_t, std::int64_t>> edges;
  for (std::size_t t = 0; t < tube.triangles.size() / 3; ++t)
    for (int k = 0; k < 3; ++k)
      edges.insert(
          {tube.triangles[3 * t + k], tube.triangles[3 * t + (k + 1) % 3]});
  for (std::int64_t first : {0, 24})
    for (std::int64_t i = 0; i < 24; ++i)
    {
      const std::int64_t a = first + i, b = first + (i + 1) % 24;
      EXPECT_TRUE(edges.count({a, b}) && !edges.count({b, a}))
          << "rim edge " << a << " -> " << b;
    }
}

TEST(SurfaceOpenings, BoundaryLayerOnATube)
{
  // 96 facets round: the chords leave the wall within 0.05 % of R of the
  // circle, far below the first layer (2.4 % of R at coarse). Third case:
  // a 0.2 wall, 0.1 on an aneurysm ball round the tube's middle (the
  // wall's thickness then varies, so both extrusions take their own
  // vectors; before, gmsh's scalar view of the wall thinned the fluid
  // layer there too).
  const double R = 1.5;
  const fs::path stl = scratch() / "open_tube.stl";
  write_stl(open_tube(R, 12, 96, 40), stl, "wall");
  for (const char* level : {"coarse", "medium", "coarse with a wall"})
  {
    const bool with_wall = std::string(level).size() > 6;
    VesselSurfaceSpec spec;
    spec.file = stl;
    spec.level = with_wall ? "coarse" : level;
    ASSERT_TRUE(spec.boundary_layer); // the default
    if (with_wall)
    {
      spec.wall_thickness = 0.2;
      spec.wall_thickness_aneurysm = 0.1;
      spec.aneurysm = Ball{{0, 0, 6}, 2.5}; // the lumen for |z - 6| < 2
    }
    VesselSurfaceReport report;
    const TetMesh m = mesh_vessel_surface(spec, report);
    print_report(std::cout, report, "mm");
    const std::vector<double>& h = report.boundary_layer;
    const double f = surface_size_factor(spec.level);
    ASSERT_FALSE(h.empty());
    // In the smallest opening's (area-equivalent) radius.
    const double r =
        std::min(report.openings[0].radius, report.openings[1].radius);
    EXPECT_NEAR(h.front(), 0.06 * f * r, 1e-12);
    EXPECT_NEAR(h.back(), 0.15 * r, 1e-12);
    // Every fluid node within the layer lies on one of its shells
    // (distance from the axis R - h_k; the extensions keep the tube
    // straight), and each shell holds as many nodes as the wall.
    std::vector<char> fluid_node(m.x.size() / 3, 0), outer_node = fluid_node;
    for (std::int64_t c = 0; c < m.num_cells(); ++c)
      if (tags::is_fluid_cell(m.cell_tags[c]))
        for (int k = 0; k < 4; ++k)
          fluid_node[m.cells[4 * c + k]] = 1;
    for (std::int64_t t = 0; t < m.num_facets(); ++t)
      if (m.facet_tags[t] == tags::exterior)
        for (int k = 0; k < 3; ++k)
          outer_node[m.facets[3 * t + k]] = 1;
    std::vector<std::int64_t> on_shell(h.size() + 1, 0);
    std::int64_t stray = 0;
    double wall_mid = 0, wall_ends = 0; // outer radius - R, extremes
    double wall_mid_min = 1, wall_ends_min = 1;
    const double tol = 1e-3 * R;
    for (std::size_t v = 0; v < m.x.size() / 3; ++v)
    {
      const double d = R - std::hypot(m.x[3 * v], m.x[3 * v + 1]);
      const double z = m.x[3 * v + 2];
      if (outer_node[v] && std::abs(z - 6) < 1)
      {
        wall_mid = std::max(wall_mid, -d);
        wall_mid_min = std::min(wall_mid_min, -d);
      }
      if (outer_node[v] && (z < 2 || z > 10))
      {
        wall_ends = std::max(wall_ends, -d);
        wall_ends_min = std::min(wall_ends_min, -d);
      }
      if (!fluid_node[v] || d > h.back() + 0.5 * (h.back() - h[h.size() - 2]))
        continue; // the wall or the core
      if (std::abs(d) < tol)
      {
        ++on_shell[0];
        continue;
      }
      std::size_t k = 0;
      while (k < h.size() && std::abs(d - h[k]) >= tol)
        ++k;
      if (k < h.size())
        ++on_shell[k + 1];
      else
        ++stray;
    }
    std::cout << level << ": nodes on the wall and the " << h.size()
              << " shells:";
    for (auto c : on_shell)
      std::cout << " " << c;
    std::cout << ", elsewhere in the layer " << stray << "\n";
    EXPECT_EQ(stray, 0);
    for (std::size_t k = 1; k < on_shell.size(); ++k)
      EXPECT_EQ(on_shell[k], on_shell[0]) << "shell " << k;
    if (with_wall)
    {
      std::cout << "wall thickness on the ball " << wall_mid_min << " ... "
                << wall_mid << ", at the ends " << wall_ends_min << " ... "
                << wall_ends << "\n";
      EXPECT_NEAR(wall_mid_min, 0.1, tol);
      EXPECT_NEAR(wall_mid, 0.1, tol);
      EXPECT_NEAR(wall_ends_min, 0.2, tol);
      EXPECT_NEAR(wall_ends, 0.2, tol);
      continue;
    }
    // Edges of 0.4 R round a circle lose 2.6 % of its area.
    const double a_in = facet_area(m, tags::inlet);
    EXPECT_NEAR(a_in / (M_PI * R * R), 1, 0.03);
    EXPECT_NEAR(cell_volume(m) / (M_PI * R * R * (12 + 2 * R)), 1, 0.03);
  }
}

TEST(SurfaceOpenings, BoundaryLayerThinnedAtASharpValley)
{
  // A turn of 120 degrees at a mitre: the outside crease is a valley of
  // 60 degrees seen from the lumen, whose columns (edges of 0.2 R at fine)
  // cross within the layer's 0.15 R; the layer is thinned there, not
  // refused, and the cells are valid. (Before the thinning TetGen crashed
  // on such a core.)
  const double R = 1.5, L = 6, turn = 2 * M_PI / 3;
  const fs::path stl = scratch() / "mitred_tube.stl";
  write_stl(mitred_tube(R, L, turn, 96, 40), stl, "wall");
  VesselSurfaceSpec spec;
  spec.file = stl;
  spec.level = "fine";
  VesselSurfaceReport report;
  const TetMesh m = mesh_vessel_surface(spec, report);
  print_report(std::cout, report, "mm");
  EXPECT_GT(report.boundary_layer_thinned, 0);
  EXPECT_LT(report.boundary_layer_thinnest, 1);
  EXPECT_GE(report.boundary_layer_thinnest, 0.1);
  // Where: on the valley, the mitre's outer line (x < 0, y = 0; the
  // mitre plane's normal is a + b).
  const Point& at = report.boundary_layer_thinnest_at;
  const double off_mitre =
      (at[0] * std::sin(turn) + at[2] * (1 + std::cos(turn))) /
      std::hypot(std::sin(turn), 1 + std::cos(turn));
  std::cout << "thinnest at " << at[0] << " " << at[1] << " " << at[2] << ", "
            << off_mitre << " from the mitre plane\n";
  EXPECT_LT(std::abs(off_mitre), 2 * 0.2 * R);
  EXPECT_LT(at[0], -0.9 * R);
  const MeshStatistics stats = mesh_statistics(m);
  const ShapeQuality& q = stats.quality.at(tags::fluid);
  std::cout << "fluid cells " << q.cells << ", smallest volume " << q.min_volume
            << ", dihedral angles " << q.min_dihedral_deg << " - "
            << q.max_dihedral_deg << " deg\n";
  EXPECT_GT(q.min_volume, 0);
}

TEST(SurfaceOpenings, BadSurfacesNameTheCause)
{
  VesselSurfaceSpec spec;
  // Closed: a sphere.
  {
    GmshSession session;
    gmsh::model::add("ball");
    gmsh::model::occ::addSphere(0, 0, 0, 1);
    gmsh::model::occ::synchronize();
    gmsh::option::setNumber("Mesh.MeshSizeMax", 0.4);
    gmsh::model::mesh::generate(2);
    write_stl(lumen_surface_from_model({1}), scratch() / "closed.stl");
  }
  spec.file = scratch() / "closed.stl";
  EXPECT_NE(error_of(spec).find("no openings"), std::string::npos)
      << error_of(spec);
  // Non-manifold: three faces on one edge.
  {
    std::ofstream out(scratch() / "fin.stl");
    out << "solid fin\n";
    for (auto z : {"0 0 1", "0 1 0", "1 0 0"})
      out << "facet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 1 1 1\n"
          << "vertex " << z << "\nendloop\nendfacet\n";
    out << "endsolid fin\n";
  }
  spec.file = scratch() / "fin.stl";
  EXPECT_NE(error_of(spec).find("non-manifold"), std::string::npos)
      << error_of(spec);
  spec.file = scratch() / "missing.stl";
  EXPECT_NE(error_of(spec).find("no such surface file"), std::string::npos);
  spec.file = scratch() / "surface.obj";
  EXPECT_NE(error_of(spec).find("unknown surface format"), std::string::npos);
  // A wall thicker than the gap at the crotch.
  {
    const OpenY y = open_y(0.3);
    write_stl(y.wall, scratch() / "open_y_thick.stl", "wall");
    VesselSurfaceSpec thick;
    thick.file = scratch() / "open_y_thick.stl";
    thick.wall_thickness = 1.5;
    EXPECT_NE(error_of(thick, true).find("cannot be extruded"),
              std::string::npos)
        << error_of(thick, true);
  }
  // An opening that is not planar: one inlet rim node 0.3 radii off.
  {
    OpenY y = open_y(0.3);
    for (std::size_t v = 0; v < y.wall.x.size() / 3; ++v)
      if (std::abs(y.wall.x[3 * v + 1] + 6) < 1e-9 && y.wall.x[3 * v] > 0.99)
        y.wall.x[3 * v + 1] += 0.3;
    write_stl(y.wall, scratch() / "open_y_skew.stl", "wall");
    VesselSurfaceSpec skew;
    skew.file = scratch() / "open_y_skew.stl";
    EXPECT_NE(error_of(skew, true)
                  .find("opening inlet at (0.00, -5.99, "
                        "0.00) is not planar"),
              std::string::npos)
        << error_of(skew, true);
  }
  // An aneurysm ball away from the vessel.
  const OpenY y = open_y(0.4);
  write_stl(y.wall, scratch() / "open_y_coarse.stl", "wall");
  spec.file = scratch() / "open_y_coarse.stl";
  spec.aneurysm = Ball{{20, 0, 0}, 1};
  spec.boundary_layer = false;
  EXPECT_NE(error_of(spec, true).find("contains no wall"), std::string::npos)
      << error_of(spec, true);
}

TEST(SurfaceOpenings, BasilarTipMatchesItsReadme)
{
  // README: caps at (57.37, 53.19, 4.47) r 1.72 (inlet), (39.80, 37.05,
  // 47.27) r 1.50 and (55.74, 40.70, 49.21) r 1.52; outlets by radius.
  const fs::path dir = fs::path(ANXFSI_SOURCE_DIR) / "tests/data/basilar_tip";
  const std::array<std::pair<Point, double>, 3> want{{
      {{57.37, 53.19, 4.47}, 1.72},
      {{55.74, 40.70, 49.21}, 1.52},
      {{39.80, 37.05, 47.27}, 1.50},
  }};
  for (const char* name :
       {"wall_open.stl.gz", "surface_tagged_closed_multisolid.stl.gz"})
  {
    VesselSurfaceSpec spec;
    spec.file = dir / name;
    VesselSurfaceReport report;
    prepare_vessel_surface(spec, report);
    std::cout << name << ":\n";
    print_report(std::cout, report, "mm");
    ASSERT_EQ(report.openings.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i)
    {
      const Opening& o = report.openings[i];
      const double d = std::hypot(o.centre[0] - want[i].first[0],
                                  o.centre[1] - want[i].first[1],
                                  o.centre[2] - want[i].first[2]);
      std::cout << o.name << ": centre off by " << d << " mm, radius "
                << o.radius << " (README " << want[i].second << ", "
                << 100 * (o.radius / want[i].second - 1) << " %)\n";
      EXPECT_LT(d, 0.2) << o.name;
      EXPECT_NEAR(o.radius / want[i].second, 1, 0.05) << o.name;
    }
    EXPECT_NEAR(report.input_volume / 770, 1, 0.02);
  }
}
