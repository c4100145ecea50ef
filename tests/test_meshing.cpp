// ctest-ranks: 1
// ctest-libs: anxfsi_meshing
// Meshing library: the benchmark geometries against their analytic
// measures, tags, boundary closure and element shape; bit-identical
// regeneration; .msh round trip; STL dome substitution.
#include "anxfsi/core/tags.h"
#include "meshing/benchmark_family.h"
#include "meshing/domes.h"
#include "meshing/gmsh_model.h"
#include "meshing/mesh_quality.h"
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <gtest/gtest.h>
#include <iomanip>
#include <iostream>
#include <map>
#include <set>

using namespace anxfsi;
using namespace anxfsi::meshing;

namespace
{
// ---- Analytic measures of the unfilleted aneurysm lumen ----------------

// Gauss-Legendre nodes and weights on [a, b].
std::vector<std::array<double, 2>> gauss(int n, double a, double b)
{
  std::vector<std::array<double, 2>> rule;
  for (int i = 1; i <= n; ++i)
  {
    double x = std::cos(M_PI * (i - 0.25) / (n + 0.5)), dp = 0;
    for (int it = 0; it < 100; ++it)
    {
      double p0 = 1, p1 = x;
      for (int k = 2; k <= n; ++k)
      {
        const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1);
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-15)
        break;
    }
    const double w = 2 / ((1 - x * x) * dp * dp);
    rule.push_back({0.5 * (a + b) + 0.5 * (b - a) * x, 0.5 * (b - a) * w});
  }
  return rule;
}

// Volume of the half torus (tube radius rt) united with the sphere (radius
// rs): the half torus exactly, plus the sphere's part outside it. Along a
// line of fixed (x, z) the torus is the y-interval [a, b] (y > 0) and the
// sphere the chord [c - s, c + s]: integrate chord minus overlap over the
// sphere's shadow disc. The integrand has kinks where the chord ends cross
// the torus; many Gauss points keep the error near 1e-6.
double union_volume(const AneurysmGeometry& g, double rt, double rs)
{
  const double R = g.torus_radius, H = g.sphere_height;
  double outside = 0;
  for (auto [rho, wr] : gauss(600, 0, rs))
    for (auto [phi, wp] : gauss(200, 0, 2 * M_PI))
    {
      const double x = rho * std::cos(phi), z = rho * std::sin(phi);
      const double s = std::sqrt(rs * rs - rho * rho);
      double chord = 2 * s;
      if (std::abs(z) < rt)
      {
        const double w = std::sqrt(rt * rt - z * z);
        const double hi2 = (R + w) * (R + w) - x * x;
        if (hi2 > 0)
        {
          const double lo2 = (R - w) * (R - w) - x * x;
          const double a = std::sqrt(std::max(lo2, 0.0)), b = std::sqrt(hi2);
          chord -= std::max(0.0, std::min(b, H + s) - std::max(a, H - s));
        }
      }
      outside += wr * wp * rho * chord;
    }
  return M_PI * M_PI * rt * rt * R + outside;
}

double centre_distance(const AneurysmGeometry& g, double x, double y, double z)
{
  return std::hypot(std::hypot(x, y) - g.torus_radius, z);
}

// Area of the union's surface: the half torus outside the sphere plus the
// sphere outside the torus, by midpoint sums on their parametrisations.
double union_area(const AneurysmGeometry& g, double rt, double rs)
{
  const double R = g.torus_radius, H = g.sphere_height;
  const int n = 3000;
  double area = 0;
  for (int i = 0; i < n; ++i) // torus: u along the centreline (y > 0)
  {
    const double u = M_PI * (i + 0.5) / n;
    for (int j = 0; j < n; ++j)
    {
      const double v = 2 * M_PI * (j + 0.5) / n;
      const double rad = R + rt * std::cos(v);
      const double x = rad * std::cos(u), y = rad * std::sin(u),
                   z = rt * std::sin(v);
      if (x * x + (y - H) * (y - H) + z * z > rs * rs)
        area += rt * rad * (M_PI / n) * (2 * M_PI / n);
    }
  }
  for (int i = 0; i < n; ++i) // sphere: polar angle from +y
  {
    const double t = M_PI * (i + 0.5) / n;
    for (int j = 0; j < n; ++j)
    {
      const double p = 2 * M_PI * (j + 0.5) / n;
      const double x = rs * std::sin(t) * std::cos(p), y = H + rs * std::cos(t),
                   z = rs * std::sin(t) * std::sin(p);
      if (y < 0 || centre_distance(g, x, y, z) > rt)
        area += rs * rs * std::sin(t) * (M_PI / n) * (2 * M_PI / n);
    }
  }
  return area;
}

// ---- Mesh checks ----------------------------------------------------------

using Face = std::array<std::int64_t, 3>;
Face sorted(const std::int64_t* n)
{
  Face f{n[0], n[1], n[2]};
  std::sort(f.begin(), f.end());
  return f;
}

// The boundary faces of the cells selected by `keep`.
std::set<Face> boundary_of(const TetMesh& m, bool (*keep)(std::int32_t))
{
  std::map<Face, int> count;
  for (std::int64_t c = 0; c < m.num_cells(); ++c)
  {
    if (!keep(m.cell_tags[c]))
      continue;
    for (int skip = 0; skip < 4; ++skip)
    {
      std::int64_t n[3];
      for (int j = 0, k = 0; j < 4; ++j)
        if (j != skip)
          n[k++] = m.cells[4 * c + j];
      ++count[sorted(n)];
    }
  }
  std::set<Face> faces;
  for (auto& [f, k] : count)
    if (k == 1)
      faces.insert(f);
  return faces;
}

bool fluid_cell(std::int32_t t) { return tags::is_fluid_cell(t); }
bool solid_cell(std::int32_t t) { return !tags::is_fluid_cell(t); }

// The tagged facets bound exactly the fluid and the solid sub-meshes: each
// boundary face of a sub-mesh carries one tag of that sub-mesh, each tagged
// facet is such a boundary face.
void expect_closed_boundaries(const TetMesh& m)
{
  const std::set<Face> fluid = boundary_of(m, fluid_cell);
  const std::set<Face> solid = boundary_of(m, solid_cell);
  std::set<Face> fluid_tagged, solid_tagged;
  for (std::int64_t f = 0; f < m.num_facets(); ++f)
  {
    const Face face = sorted(&m.facets[3 * f]);
    const auto tag = m.facet_tags[f];
    if (tags::is_fluid_facet(tag))
    {
      EXPECT_TRUE(fluid_tagged.insert(face).second) << "facet tagged twice";
    }
    // A fluid-only mesh's fsi facets bound no solid.
    if (tags::is_solid_facet(tag) && (!solid.empty() || tag != tags::fsi))
    {
      EXPECT_TRUE(solid_tagged.insert(face).second) << "facet tagged twice";
    }
  }
  EXPECT_EQ(fluid_tagged, fluid);
  EXPECT_EQ(solid_tagged, solid);
}

// Nodes of facets with tag `tag` all on the plane x[axis] = value exactly;
// the facets' area equals the area enclosed by their boundary polygon.
void expect_flat_section(const TetMesh& m, std::int32_t tag, int axis,
                         double value, double& area, double& polygon_area)
{
  area = 0;
  std::map<std::pair<std::int64_t, std::int64_t>, int> edges;
  const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
  double max_offset = 0;
  for (std::int64_t f = 0; f < m.num_facets(); ++f)
  {
    if (m.facet_tags[f] != tag)
      continue;
    const auto* n = &m.facets[3 * f];
    for (int k = 0; k < 3; ++k)
    {
      max_offset = std::max(max_offset, std::abs(m.x[3 * n[k] + axis] - value));
      auto a = n[k], b = n[(k + 1) % 3];
      ++edges[{std::min(a, b), std::max(a, b)}];
    }
    auto p = [&](int k, int c) { return m.x[3 * n[k] + c]; };
    area += 0.5 * std::abs((p(1, a1) - p(0, a1)) * (p(2, a2) - p(0, a2)) -
                           (p(2, a1) - p(0, a1)) * (p(1, a2) - p(0, a2)));
  }
  EXPECT_EQ(max_offset, 0.0) << "section " << tag << " not snapped";
  // The area enclosed by the section's boundary edges (shoelace formula,
  // each edge oriented by its triangle, so an annulus's inner loop counts
  // negative): equal to the facets' area iff they tile the section.
  polygon_area = 0;
  for (std::int64_t f = 0; f < m.num_facets(); ++f)
  {
    if (m.facet_tags[f] != tag)
      continue;
    const auto* n = &m.facets[3 * f];
    auto p = [&](std::int64_t v, int c) { return m.x[3 * v + c]; };
    const double orient =
        (p(n[1], a1) - p(n[0], a1)) * (p(n[2], a2) - p(n[0], a2)) -
        (p(n[2], a1) - p(n[0], a1)) * (p(n[1], a2) - p(n[0], a2));
    for (int k = 0; k < 3; ++k)
    {
      auto a = n[k], b = n[(k + 1) % 3];
      if (edges[{std::min(a, b), std::max(a, b)}] != 1)
        continue;
      const double cross = p(a, a1) * p(b, a2) - p(b, a1) * p(a, a2);
      polygon_area += 0.5 * (orient > 0 ? cross : -cross);
    }
  }
}

void expect_valid_cells(const MeshStatistics& s, double min_dihedral_deg)
{
  for (auto& [tag, q] : s.quality)
  {
    EXPECT_GT(q.min_volume, 0) << tags::name_of(tags::cell_names, tag);
    EXPECT_GT(q.min_dihedral_deg, min_dihedral_deg)
        << tags::name_of(tags::cell_names, tag);
  }
}

double tag_volume(const MeshStatistics& s, std::int32_t tag)
{
  return s.volume.count(tag) ? s.volume.at(tag) : 0.0;
}

void print_row(const std::string& what, double mesh, double exact)
{
  std::cout << "  " << std::left << std::setw(30) << what << std::right
            << std::setw(14) << std::setprecision(7) << mesh << std::setw(14)
            << exact << std::setw(12) << std::setprecision(3)
            << 100 * (mesh - exact) / exact << " %\n";
}
} // namespace

TEST(Meshing, GeometricLayersMeetFirstLayerAndTotal)
{
  const auto h = geometric_layers(0.010, 0.3, 1.2);
  ASSERT_GE(h.size(), 2u);
  EXPECT_NEAR(h.front(), 0.010, 1e-12);
  EXPECT_NEAR(h.back(), 0.3, 1e-12);
  const double g = (h[1] - h[0]) / h[0];
  std::cout << "  paper boundary layer: " << h.size() << " layers, growth " << g
            << "\n";
  EXPECT_NEAR(g, 1.2, 0.03);
  EXPECT_THROW(aneurysm_sizes("huge"), std::runtime_error);
  EXPECT_THROW(tube_sizes("X"), std::runtime_error);
}

TEST(Meshing, AneurysmCoarseMatchesAnalyticShape)
{
  const AneurysmGeometry g;
  const MeshSizes sizes = aneurysm_sizes("coarse");
  const TetMesh m = mesh_aneurysm(g, sizes);
  const MeshStatistics s = mesh_statistics(m);
  std::cout << "R, level coarse:\n";
  print_statistics(std::cout, s);

  // Every tag present.
  for (auto t : {tags::fluid, tags::sac, tags::artery, tags::aneurysm})
    EXPECT_GT(s.cells.count(t) ? s.cells.at(t) : 0, 0)
        << tags::name_of(tags::cell_names, t);
  for (auto& [name, t] : tags::facet_names)
    EXPECT_GT(s.facets.count(t) ? s.facets.at(t) : 0, 0) << name;
  expect_closed_boundaries(m);
  // The split prisms of the thin boundary layer are flat by design; the
  // bound guards against slivers and inversions.
  expect_valid_cells(s, 2.0);
  for (auto& [tag, q] : s.quality)
    EXPECT_GT(q.min_mean_ratio, 0.1) << tags::name_of(tags::cell_names, tag);

  // Analytic measures of the sharp-necked shape, the CAD measures of the
  // filleted one: the fillet fills the concave neck, adding volume and
  // removing wall area.
  const double rt = g.lumen_radius, rs = g.sphere_radius, e = g.wall;
  const double v_sharp = union_volume(g, rt, rs);
  const double a_sharp = union_area(g, rt, rs);
  const double v_outer = union_volume(g, rt + e, rs + e);
  AneurysmGeometry sharp = g;
  sharp.neck_fillet = 0;
  const CadMeasures cad_sharp = aneurysm_cad_measures(sharp);
  const CadMeasures cad = aneurysm_cad_measures(g);
  const double fluid = tag_volume(s, tags::fluid) + tag_volume(s, tags::sac);
  const double solid =
      tag_volume(s, tags::artery) + tag_volume(s, tags::aneurysm);
  std::cout << "  " << std::left << std::setw(30) << "quantity" << std::right
            << std::setw(14) << "measured" << std::setw(14) << "reference"
            << std::setw(14) << "difference\n";
  print_row("CAD sharp volume / analytic", cad_sharp.lumen_volume, v_sharp);
  print_row("CAD sharp area / analytic", cad_sharp.wall_area, a_sharp);
  print_row("fillet: CAD volume / sharp", cad.lumen_volume, v_sharp);
  print_row("fillet: CAD area / sharp", cad.wall_area, a_sharp);
  print_row("mesh lumen volume / CAD", fluid, cad.lumen_volume);
  print_row("mesh fsi area / CAD", s.area.at(tags::fsi), cad.wall_area);
  print_row("mesh solid volume / sharp", solid, v_outer - v_sharp);
  // The quadratures are exact enough to check OpenCASCADE.
  EXPECT_NEAR(cad_sharp.lumen_volume / v_sharp, 1, 1e-5);
  EXPECT_NEAR(cad_sharp.wall_area / a_sharp, 1, 1e-3);
  // The 0.5 mm fillet changes the lumen by well under 1 %.
  EXPECT_GT(cad.lumen_volume, v_sharp);
  EXPECT_LT(cad.lumen_volume, 1.01 * v_sharp);
  EXPECT_LT(cad.wall_area, a_sharp);
  EXPECT_GT(cad.wall_area, 0.98 * a_sharp);
  // Mesh vs CAD: inscribed polygons lose O(h^2/r) (about 1 % at h = 0.45).
  EXPECT_NEAR(fluid / cad.lumen_volume, 1, 0.02);
  EXPECT_NEAR(s.area.at(tags::fsi) / cad.wall_area, 1, 0.02);
  // The wall: 0.2 thick around the lumen; the filleted neck's outer wall
  // differs from the sharp union by about the fillet's effect.
  EXPECT_NEAR(solid / (v_outer - v_sharp), 1, 0.03);

  // Inlet and outlet: flat discs of area pi r^2, annuli of the wall.
  for (auto [tag, exact] :
       {std::pair{tags::inlet, M_PI * rt * rt},
        std::pair{tags::outlet, M_PI * rt * rt},
        std::pair{tags::clamp_inlet, M_PI * ((rt + e) * (rt + e) - rt * rt)},
        std::pair{tags::clamp_outlet, M_PI * ((rt + e) * (rt + e) - rt * rt)}})
  {
    double area, polygon;
    expect_flat_section(m, tag, 1, 0.0, area, polygon);
    print_row(std::string(tags::name_of(tags::facet_names, tag)) + " area",
              area, exact);
    EXPECT_NEAR(area, polygon, 1e-12 * exact);
    EXPECT_NEAR(area / exact, 1, 0.025);
  }
  // The inlet is the disc at x = -4.3.
  for (std::int64_t f = 0; f < m.num_facets(); ++f)
  {
    if (m.facet_tags[f] == tags::inlet)
    {
      EXPECT_LT(m.x[3 * m.facets[3 * f]], 0);
    }
    if (m.facet_tags[f] == tags::outlet)
    {
      EXPECT_GT(m.x[3 * m.facets[3 * f]], 0);
    }
  }

  // Sac rule: distance of the centroid to the centreline (the wall's
  // weak-region rules are tested in test_weak_region).
  for (std::int64_t c = 0; c < m.num_cells(); ++c)
  {
    double p[3] = {0, 0, 0};
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 3; ++k)
        p[k] += 0.25 * m.x[3 * m.cells[4 * c + j] + k];
    const double d = centreline_distance(g, p);
    const auto t = m.cell_tags[c];
    if (tags::is_fluid_cell(t))
    {
      ASSERT_EQ(t, d > rt ? tags::sac : tags::fluid) << "cell " << c;
    }
  }
  // The sac is the sphere's part outside the tube, less its wall layer.
  std::cout << "  sac volume " << tag_volume(s, tags::sac)
            << ", sphere outside the tube "
            << v_sharp - M_PI * M_PI * rt * rt * g.torus_radius << "\n";
}

// The graded family: one length ratio between levels in every size, and
// at L1 the refinement where the size field asks for it, on the lumen
// faces and inside the sac, with the mesh as sound as the uniform levels.
TEST(Meshing, GradedLevelsRefineSacAndNeck)
{
  const double r = graded_level_ratio;
  std::cout << "  level  core    sac     neck    grading bl_1st  growth  "
               "layers wall\n";
  for (int k = 1; k <= 4; ++k)
  {
    const MeshSizes a = aneurysm_sizes("L" + std::to_string(k));
    std::cout
        << "  L" << k << std::fixed << std::setprecision(4) << std::setw(9)
        << a.core_size << std::setw(8) << a.sac_size << std::setw(8)
        << a.neck_size << std::setw(8) << a.size_grading << std::setw(8)
        << a.bl_first_layer << std::setw(8) << a.bl_growth << std::setw(6)
        << geometric_layers(a.bl_first_layer, a.bl_total, a.bl_growth).size()
        << std::setw(6) << a.solid_layers << "\n"
        << std::defaultfloat;
    EXPECT_TRUE(a.graded());
    EXPECT_EQ(a.bl_total, 0.3);
    EXPECT_EQ(a.solid_layers, std::lround(2 * std::pow(r, k - 1)));
    if (k == 1)
      continue;
    const MeshSizes b = aneurysm_sizes("L" + std::to_string(k - 1));
    for (auto [coarser, finer] : {std::pair{b.core_size, a.core_size},
                                  {b.sac_size, a.sac_size},
                                  {b.neck_size, a.neck_size},
                                  {b.size_grading, a.size_grading},
                                  {b.bl_first_layer, a.bl_first_layer},
                                  {b.bl_growth - 1, a.bl_growth - 1}})
      EXPECT_NEAR(coarser / finer, r, 1e-12);
  }
  EXPECT_THROW(aneurysm_sizes("L5"), std::runtime_error);
  EXPECT_THROW(aneurysm_sizes("L0"), std::runtime_error);

  const AneurysmGeometry g;
  const MeshSizes sizes = aneurysm_sizes("L1");
  // The field: neck size on the fillet, sac size in the sphere, core size
  // far down the artery.
  const double on_neck[3] = {
      0, g.sphere_height - std::sqrt(2.2 * 2.2 - 1.1 * 1.1), 1.1};
  const double in_sac[3] = {0, g.sphere_height, 0};
  const double in_artery[3] = {-g.torus_radius, 0.5, 0};
  EXPECT_DOUBLE_EQ(aneurysm_size_at(g, sizes, in_sac), sizes.sac_size);
  EXPECT_DOUBLE_EQ(aneurysm_size_at(g, sizes, in_artery), sizes.core_size);
  EXPECT_DOUBLE_EQ(aneurysm_size_at(g, sizes, on_neck), sizes.neck_size);

  const TetMesh m = mesh_aneurysm(g, sizes);
  const MeshStatistics s = mesh_statistics(m);
  std::cout << "R, level L1:\n";
  print_statistics(std::cout, s);
  for (auto t : {tags::fluid, tags::sac, tags::artery, tags::aneurysm})
    EXPECT_GT(s.cells.count(t) ? s.cells.at(t) : 0, 0)
        << tags::name_of(tags::cell_names, t);
  expect_closed_boundaries(m);
  expect_valid_cells(s, 2.0);
  for (auto& [tag, q] : s.quality)
    EXPECT_GT(q.min_mean_ratio, 0.1) << tags::name_of(tags::cell_names, tag);
  // Inscribed polygons lose volume O((h/r)^2), h the torus facets' edge
  // (its coarsest): the level coarse loses 0.11 (h/r)^2 (1.06 % at h =
  // 0.436); the bound allows 0.15 (h/r)^2.
  const LumenFaces faces = aneurysm_lumen_faces(m, g);
  const double h_r = faces.torus.mean_edge / g.lumen_radius;
  const CadMeasures cad = aneurysm_cad_measures(g);
  const double fluid = tag_volume(s, tags::fluid) + tag_volume(s, tags::sac);
  print_row("mesh lumen volume / CAD", fluid, cad.lumen_volume);
  print_row("mesh fsi area / CAD", s.area.at(tags::fsi), cad.wall_area);
  std::cout << "  volume loss / (h/r)^2: "
            << (1 - fluid / cad.lumen_volume) / (h_r * h_r) << "\n";
  EXPECT_NEAR(fluid / cad.lumen_volume, 1, 0.15 * h_r * h_r);
  EXPECT_NEAR(s.area.at(tags::fsi) / cad.wall_area, 1, 0.15 * h_r * h_r);

  // Edge lengths against the field's value: gmsh's and TetGen's meshes
  // come within about a third of their target.
  const double sac_core = mean_edge_length(
      m,
      [&](const double* c)
      {
        return std::hypot(c[0], c[1] - g.sphere_height, c[2]) <
                   g.sphere_radius - sizes.bl_total - 0.1 &&
               centreline_distance(g, c) > g.lumen_radius + 0.5;
      });
  const double artery_core = mean_edge_length(
      m,
      [&](const double* c)
      {
        return c[0] < -3.0 && c[1] > 1.0 &&
               centreline_distance(g, c) < g.lumen_radius - sizes.bl_total;
      });
  std::cout << "  mean edge   measured   target\n"
            << "  fillet   " << std::setw(10) << faces.fillet.mean_edge
            << std::setw(9) << sizes.neck_size << "  (" << faces.fillet.facets
            << " facets, " << faces.fillet_across << " across)\n"
            << "  dome     " << std::setw(10) << faces.dome.mean_edge
            << std::setw(9) << sizes.sac_size << "\n"
            << "  sac core " << std::setw(10) << sac_core << std::setw(9)
            << sizes.sac_size << "\n"
            << "  artery   " << std::setw(10) << artery_core << std::setw(9)
            << sizes.core_size << "\n";
  for (auto [measured, target] :
       {std::pair{faces.fillet.mean_edge, sizes.neck_size},
        {faces.dome.mean_edge, sizes.sac_size},
        {sac_core, sizes.sac_size},
        {artery_core, sizes.core_size}})
  {
    EXPECT_GT(measured, 0.65 * target);
    EXPECT_LT(measured, 1.35 * target);
  }
  // The graded sac is finer than the artery, not only on its wall.
  EXPECT_LT(sac_core, 0.85 * artery_core);
}

TEST(Meshing, TubeTinyMatchesAnalyticShape)
{
  const TubeGeometry g;
  const TetMesh m = mesh_tube(g, tube_sizes("tiny"));
  const MeshStatistics s = mesh_statistics(m);
  std::cout << "tube, level tiny:\n";
  print_statistics(std::cout, s);
  EXPECT_EQ(s.cells.size(), 2u); // fluid and artery only
  for (auto& [name, t] : tags::facet_names)
    EXPECT_GT(s.facets.count(t) ? s.facets.at(t) : 0, 0) << name;
  expect_closed_boundaries(m);
  expect_valid_cells(s, 2.0);
  const double r = g.radius, e = g.wall, L = g.length;
  // Inscribed polygons of the rims: n sides of the circle of radius r.
  std::cout << "  " << std::left << std::setw(30) << "quantity" << std::right
            << std::setw(14) << "measured" << std::setw(14) << "exact"
            << std::setw(14) << "difference\n";
  print_row("fluid volume", tag_volume(s, tags::fluid), M_PI * r * r * L);
  print_row("solid volume", tag_volume(s, tags::artery),
            M_PI * ((r + e) * (r + e) - r * r) * L);
  print_row("fsi area", s.area.at(tags::fsi), 2 * M_PI * r * L);
  print_row("exterior area", s.area.at(tags::exterior), 2 * M_PI * (r + e) * L);
  EXPECT_NEAR(tag_volume(s, tags::fluid) / (M_PI * r * r * L), 1, 0.05);
  EXPECT_NEAR(tag_volume(s, tags::artery) /
                  (M_PI * ((r + e) * (r + e) - r * r) * L),
              1, 0.05);
  for (auto [tag, z] :
       {std::pair{tags::inlet, 0.0}, std::pair{tags::outlet, L},
        std::pair{tags::clamp_inlet, 0.0}, std::pair{tags::clamp_outlet, L}})
  {
    double area, polygon;
    expect_flat_section(m, tag, 2, z, area, polygon);
    EXPECT_NEAR(area, polygon, 1e-10 * area);
  }
  double area, polygon;
  expect_flat_section(m, tags::inlet, 2, 0, area, polygon);
  print_row("inlet area", area, M_PI * r * r);
  EXPECT_NEAR(area / (M_PI * r * r), 1, 0.05);
}

TEST(Meshing, FluidTubeRefinesCleanly)
{
  TubeGeometry g;
  g.radius = 1;
  g.length = 4;
  g.wall = 0;
  const double exact = M_PI * g.radius * g.radius * g.length;
  std::vector<double> errors;
  std::cout << "  fluid-only tube r = 1, L = 4\n       h     cells     volume "
               "error     rate\n";
  for (double h : {0.4, 0.2, 0.1})
  {
    const TetMesh m = mesh_tube(g, fluid_tube_sizes(h));
    const MeshStatistics s = mesh_statistics(m);
    EXPECT_EQ(s.cells.size(), 1u);
    EXPECT_EQ(s.facets.size(), 3u); // inlet, outlet, fsi
    expect_closed_boundaries(m);
    expect_valid_cells(s, 5.0);
    errors.push_back(std::abs(tag_volume(s, tags::fluid) - exact) / exact);
    std::cout << std::setw(8) << h << std::setw(10) << m.num_cells()
              << std::setw(14) << errors.back() << std::setw(9)
              << (errors.size() > 1
                      ? std::log2(errors[errors.size() - 2] / errors.back())
                      : 0.0)
              << "\n";
  }
  // Volume error of inscribed polygons: second order.
  EXPECT_GT(std::log2(errors[0] / errors[1]), 1.6);
  EXPECT_GT(std::log2(errors[1] / errors[2]), 1.6);
}

// The first index where two arrays differ, or -1 (gtest would print whole
// meshes).
template <class T>
std::int64_t first_difference(const std::vector<T>& a, const std::vector<T>& b)
{
  if (a.size() != b.size())
    return std::min(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i] != b[i])
      return i;
  return -1;
}

void expect_identical(const TetMesh& a, const TetMesh& b)
{
  EXPECT_EQ(first_difference(a.x, b.x), -1) << "coordinates";
  EXPECT_EQ(first_difference(a.cells, b.cells), -1) << "cells";
  EXPECT_EQ(first_difference(a.cell_tags, b.cell_tags), -1) << "cell tags";
  EXPECT_EQ(first_difference(a.facets, b.facets), -1) << "facets";
  EXPECT_EQ(first_difference(a.facet_tags, b.facet_tags), -1) << "facet tags";
}

// Restarts and stored-value regression tests need the same mesh for the same
// parameters. gmsh 4.8's 3D mesher failed this (its result depended on heap
// addresses: the second generation in a process differed from the first),
// hence the TetGen core; every other stage must stay reproducible too.
TEST(Meshing, RegenerationIsBitIdentical)
{
  const TetMesh tube = mesh_tube({}, tube_sizes("tiny"));
  const TetMesh coarse = mesh_aneurysm({}, aneurysm_sizes("coarse"));
  const TetMesh graded = mesh_aneurysm({}, aneurysm_sizes("L1"));
  // Two empty meshes would compare equal: each must be a whole mesh, and
  // the graded level not the uniform one.
  for (const TetMesh* m : {&tube, &coarse, &graded})
  {
    ASSERT_GT(m->num_cells(), 1000);
    ASSERT_GT(m->num_facets(), 100);
    ASSERT_EQ(m->cell_tags.size(), static_cast<std::size_t>(m->num_cells()));
  }
  ASSERT_NE(mesh_fingerprint(coarse), mesh_fingerprint(graded));
  expect_identical(tube, mesh_tube({}, tube_sizes("tiny")));
  expect_identical(coarse, mesh_aneurysm({}, aneurysm_sizes("coarse")));
  expect_identical(graded, mesh_aneurysm({}, aneurysm_sizes("L1")));
  for (auto [name, m] :
       {std::pair{"tube tiny", &tube}, std::pair{"aneurysm coarse", &coarse},
        std::pair{"aneurysm L1", &graded}})
    std::cout << "  " << name << ": " << m->num_nodes() << " nodes, "
              << m->num_cells() << " cells, fingerprint " << std::hex
              << mesh_fingerprint(*m) << std::dec << ", generated twice\n";
}

TEST(Meshing, GmshFileRoundTripAndMissingGroup)
{
  const TetMesh m = mesh_tube({}, tube_sizes("tiny"));
  const auto dir = std::filesystem::temp_directory_path() / "anxfsi_meshing";
  std::filesystem::create_directories(dir);
  const auto file = dir / "tube_tiny.msh";
  write_gmsh(m, file);
  const TetMesh r = read_gmsh(file);
  EXPECT_EQ(r.num_nodes(), m.num_nodes());
  EXPECT_EQ(r.num_cells(), m.num_cells());
  EXPECT_EQ(r.num_facets(), m.num_facets());
  const auto sm = mesh_statistics(m), sr = mesh_statistics(r);
  for (auto& [tag, v] : sm.volume)
    EXPECT_NEAR(sr.volume.at(tag), v, 1e-9 * v);
  for (auto& [tag, a] : sm.area)
    EXPECT_NEAR(sr.area.at(tag), a, 1e-9 * a);

  TetMesh broken = m;
  broken.facets.clear();
  broken.facet_tags.clear();
  for (std::int64_t f = 0; f < m.num_facets(); ++f)
    if (m.facet_tags[f] != tags::outlet)
    {
      broken.facets.insert(broken.facets.end(), &m.facets[3 * f],
                           &m.facets[3 * f] + 3);
      broken.facet_tags.push_back(m.facet_tags[f]);
    }
  const auto broken_file = dir / "no_outlet.msh";
  write_gmsh(broken, broken_file);
  try
  {
    read_gmsh(broken_file);
    ADD_FAILURE() << "a mesh without outlet was accepted";
  }
  catch (const std::runtime_error& e)
  {
    const std::string what = e.what();
    std::cout << "  expected error: " << what << "\n";
    EXPECT_NE(what.find("no_outlet.msh"), std::string::npos);
    EXPECT_NE(what.find("\"outlet\""), std::string::npos);
  }
  EXPECT_THROW(read_gmsh(dir / "absent.msh"), std::runtime_error);
}

TEST(Meshing, StlDomeSubstitution)
{
  // The shipped domes are the generator's output: regenerate and compare.
  const auto dir = std::filesystem::temp_directory_path() / "anxfsi_domes";
  const auto files = write_synthetic_domes(dir);
  ASSERT_EQ(files.size(), 3u);
  const std::filesystem::path shipped =
      std::filesystem::path(ANXFSI_SOURCE_DIR) / "meshing" / "domes";
  for (auto& f : files)
  {
    const LumenSurface a = read_stl(f), b = read_stl(shipped / f.filename());
    EXPECT_EQ(a.triangles, b.triangles) << f.filename();
    ASSERT_EQ(a.x.size(), b.x.size());
    for (std::size_t i = 0; i < a.x.size(); ++i)
      ASSERT_NEAR(a.x[i], b.x[i], 1e-6) << f.filename();
  }
  // An open STL is refused.
  LumenSurface open = synthetic_dome(DomeShape::ellipsoid, 1);
  open.triangles.resize(open.triangles.size() - 3);
  write_stl(open, dir / "open.stl");
  AneurysmGeometry bad;
  bad.weak_region = WeakRegionRule::centroid; // the rule of STL domes
  bad.dome_stl = (dir / "open.stl").string();
  EXPECT_THROW(mesh_aneurysm(bad, aneurysm_sizes("coarse")),
               std::runtime_error);

  AneurysmGeometry g;
  g.weak_region = WeakRegionRule::centroid;
  g.dome_stl = (shipped / "ellipsoid.stl").string();
  const TetMesh m = mesh_aneurysm(g, aneurysm_sizes("coarse"));
  const MeshStatistics s = mesh_statistics(m);
  std::cout << "S (ellipsoid dome), level coarse:\n";
  print_statistics(std::cout, s);
  for (auto t : {tags::fluid, tags::sac, tags::artery, tags::aneurysm})
    EXPECT_GT(s.cells.count(t) ? s.cells.at(t) : 0, 0);
  for (auto& [name, t] : tags::facet_names)
    EXPECT_GT(s.facets.count(t) ? s.facets.at(t) : 0, 0) << name;
  expect_closed_boundaries(m);
  // The neck of an STL dome is rounded on the mesh, not by OCC: its wall
  // cells are worse than the filleted sphere's.
  expect_valid_cells(s, 0.5);
  double area, polygon;
  expect_flat_section(m, tags::inlet, 1, 0, area, polygon);
  EXPECT_NEAR(area / (M_PI * 1.4 * 1.4), 1, 0.025);
  // The dome's lumen: the half torus plus about the ellipsoid's volume
  // outside it (4/3 pi 1.9^2 2.6 = 39.3 minus the part in the tube).
  const double fluid = tag_volume(s, tags::fluid) + tag_volume(s, tags::sac);
  std::cout << "  ellipsoid-dome lumen volume " << fluid << "\n";
  EXPECT_GT(fluid, M_PI * M_PI * 1.96 * 4.3 + 25);
  EXPECT_LT(fluid, M_PI * M_PI * 1.96 * 4.3 + 4.0 / 3 * M_PI * 1.9 * 1.9 * 2.6);
}
