// ctest-ranks: 1
// ctest-libs: anxfsi_meshing
// The aneurysm's weak region (artery/aneurysm wall): the conforming rule
// puts the boundary on one curve of the lumen at every mesh level, its
// aneurysm area converges to the CAD patch's; the centroid rule still
// reproduces the old tagging exactly.
#include "anxfsi/core/tags.h"
#include "meshing/benchmark_family.h"
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <gtest/gtest.h>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

using namespace anxfsi;
using namespace anxfsi::meshing;

namespace
{
using Triple = std::array<std::int64_t, 3>;

/// What the weak region of one mesh looks like on Γ_FSI.
struct WeakRegionSummary
{
  std::int64_t aneurysm_cells = 0, artery_cells = 0;
  double aneurysm_area = 0, artery_area = 0; ///< of Γ_FSI, mm^2
  double aneurysm_volume = 0;                ///< of the wall, mm^3
  /// Distance from the centreline circle of the vertices of Γ_FSI facets:
  /// smallest on aneurysm facets, largest on artery facets.
  double min_aneurysm_distance = 1e300, max_artery_distance = 0;
  double seconds = 0; ///< meshing time
  double aneurysm_fraction() const
  {
    return aneurysm_area / (aneurysm_area + artery_area);
  }
};

double triangle_area(const TetMesh& m, const Triple& f)
{
  const double* a = &m.x[3 * f[0]];
  std::array<double, 3> u, v;
  for (int k = 0; k < 3; ++k)
  {
    u[k] = m.x[3 * f[1] + k] - a[k];
    v[k] = m.x[3 * f[2] + k] - a[k];
  }
  const double n0 = u[1] * v[2] - u[2] * v[1], n1 = u[2] * v[0] - u[0] * v[2],
               n2 = u[0] * v[1] - u[1] * v[0];
  return 0.5 * std::sqrt(n0 * n0 + n1 * n1 + n2 * n2);
}

double tet_volume(const TetMesh& m, std::int64_t c)
{
  const std::int64_t* v = &m.cells[4 * c];
  std::array<std::array<double, 3>, 3> e;
  for (int j = 0; j < 3; ++j)
    for (int k = 0; k < 3; ++k)
      e[j][k] = m.x[3 * v[j + 1] + k] - m.x[3 * v[0] + k];
  return std::abs(e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
                  e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
                  e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0])) /
         6;
}

WeakRegionSummary mesh_and_summarise(const AneurysmGeometry& g,
                                     const std::string& level,
                                     TetMesh* out = nullptr)
{
  const auto start = std::chrono::steady_clock::now();
  TetMesh m = mesh_aneurysm(g, aneurysm_sizes(level));
  WeakRegionSummary s;
  s.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  // The tag of the wall cell behind each face of a wall cell.
  std::map<Triple, std::int32_t> wall_face;
  for (std::int64_t c = 0; c < m.num_cells(); ++c)
  {
    const auto t = m.cell_tags[c];
    if (t != tags::artery && t != tags::aneurysm)
      continue;
    (t == tags::aneurysm ? s.aneurysm_cells : s.artery_cells)++;
    if (t == tags::aneurysm)
      s.aneurysm_volume += tet_volume(m, c);
    for (int skip = 0; skip < 4; ++skip)
    {
      Triple f;
      int k = 0;
      for (int j = 0; j < 4; ++j)
        if (j != skip)
          f[k++] = m.cells[4 * c + j];
      std::sort(f.begin(), f.end());
      wall_face[f] = t;
    }
  }
  for (std::int64_t f = 0; f < m.num_facets(); ++f)
  {
    if (m.facet_tags[f] != tags::fsi)
      continue;
    Triple v{m.facets[3 * f], m.facets[3 * f + 1], m.facets[3 * f + 2]};
    std::sort(v.begin(), v.end());
    const bool aneurysm = wall_face.at(v) == tags::aneurysm;
    (aneurysm ? s.aneurysm_area : s.artery_area) += triangle_area(m, v);
    for (auto i : v)
    {
      const double d = centreline_distance(g, &m.x[3 * i]);
      if (aneurysm)
        s.min_aneurysm_distance = std::min(s.min_aneurysm_distance, d);
      else
        s.max_artery_distance = std::max(s.max_artery_distance, d);
    }
  }
  if (out)
    *out = std::move(m);
  return s;
}

void print_header()
{
  std::cout << std::left << std::setw(8) << "level" << std::setw(12) << "rule"
            << std::right << std::setw(10) << "aneurysm" << std::setw(12)
            << "FSI area" << std::setw(10) << "CAD" << std::setw(10)
            << "mesh/CAD" << std::setw(10) << "fraction" << std::setw(10)
            << "volume" << std::setw(20) << "boundary d range" << std::setw(8)
            << "time\n";
  std::cout << std::left << std::setw(8) << "" << std::setw(12) << ""
            << std::right << std::setw(10) << "cells" << std::setw(12)
            << "[mm^2]" << std::setw(10) << "[mm^2]" << std::setw(10) << ""
            << std::setw(10) << "" << std::setw(10) << "[mm^3]" << std::setw(20)
            << "[mm]" << std::setw(8) << "[s]\n";
}

void print_row(const std::string& level, const std::string& rule,
               const WeakRegionSummary& s, double cad_area)
{
  std::ostringstream range;
  range << std::fixed << std::setprecision(4) << s.min_aneurysm_distance << "-"
        << s.max_artery_distance;
  std::cout << std::left << std::setw(8) << level << std::setw(12) << rule
            << std::right << std::setw(10) << s.aneurysm_cells << std::fixed
            << std::setprecision(4) << std::setw(12) << s.aneurysm_area
            << std::setw(10) << cad_area << std::setw(10)
            << s.aneurysm_area / cad_area << std::setw(10)
            << s.aneurysm_fraction() << std::setw(10) << s.aneurysm_volume
            << std::setw(20) << range.str() << std::setprecision(2)
            << std::setw(8) << s.seconds << "\n"
            << std::defaultfloat;
}
} // namespace

TEST(WeakRegion, ConformingBoundaryIsOneCurveAtEveryLevel)
{
  AneurysmGeometry conforming; // the default rule
  ASSERT_EQ(conforming.weak_region, WeakRegionRule::conforming);
  AneurysmGeometry centroid;
  centroid.weak_region = WeakRegionRule::centroid;
  const double d_star = conforming.weak_region_distance;
  const CadMeasures cad = aneurysm_cad_measures(conforming);
  std::cout << "d* = " << d_star << " mm; CAD aneurysm patch "
            << cad.aneurysm_wall_area << " of " << cad.wall_area << " mm^2\n";
  EXPECT_GT(cad.aneurysm_wall_area, 0.25 * cad.wall_area);
  EXPECT_LT(cad.aneurysm_wall_area, 0.4 * cad.wall_area);
  EXPECT_EQ(aneurysm_cad_measures(centroid).aneurysm_wall_area, 0);

  print_header();
  std::map<std::string, WeakRegionSummary> on, off;
  for (const std::string level : {"coarse", "medium"})
  {
    on[level] = mesh_and_summarise(conforming, level);
    off[level] = mesh_and_summarise(centroid, level);
    print_row(level, "conforming", on[level], cad.aneurysm_wall_area);
    print_row(level, "centroid", off[level], cad.aneurysm_wall_area);
  }
  for (const std::string level : {"coarse", "medium"})
  {
    const WeakRegionSummary& s = on[level];
    // Aneurysm facets on the far side of the curve, artery facets on the
    // near side: the boundary's nodes lie on the curve (gmsh puts them on
    // the OCC intersection curve, to far below 1e-6 mm).
    EXPECT_GE(s.min_aneurysm_distance, d_star - 1e-6) << level;
    EXPECT_LE(s.max_artery_distance, d_star + 1e-6) << level;
    // The inscribed triangulation loses area as (h / r)^2: measured
    // 0.16-0.18 (h / sphere_radius)^2 at coarse, medium and fine (the
    // fillet's smaller radius is in the constant); 0.3 leaves a margin.
    const double h = aneurysm_sizes(level).core_size;
    const double deficit = 1 - s.aneurysm_area / cad.aneurysm_wall_area;
    EXPECT_GT(deficit, 0) << level;
    EXPECT_LT(deficit, 0.3 * std::pow(h / conforming.sphere_radius, 2))
        << level;
  }
  // Second order: the deficit falls with h^2 ((0.25 / 0.45)^2 = 0.31).
  const double deficit_coarse =
      1 - on["coarse"].aneurysm_area / cad.aneurysm_wall_area;
  const double deficit_medium =
      1 - on["medium"].aneurysm_area / cad.aneurysm_wall_area;
  EXPECT_LT(deficit_medium, 0.45 * deficit_coarse);
  // The centroid rule's boundary wanders on Γ_FSI (its facets' vertices
  // straddle d*), and its share of Γ_FSI moves between levels about three
  // times as much as the conforming one's (whose change is only the
  // triangulation's).
  EXPECT_LT(off["medium"].min_aneurysm_distance,
            off["medium"].max_artery_distance - 0.05);
  const double change_on = std::abs(on["medium"].aneurysm_fraction() -
                                    on["coarse"].aneurysm_fraction());
  const double change_off = std::abs(off["medium"].aneurysm_fraction() -
                                     off["coarse"].aneurysm_fraction());
  std::cout << std::setprecision(5)
            << "aneurysm share of Γ_FSI, coarse -> medium: conforming "
            << on["coarse"].aneurysm_fraction() << " -> "
            << on["medium"].aneurysm_fraction() << " (change " << change_on
            << "), centroid " << off["coarse"].aneurysm_fraction() << " -> "
            << off["medium"].aneurysm_fraction() << " (change " << change_off
            << "); CAD " << cad.aneurysm_wall_area / cad.wall_area << "\n";
  EXPECT_LT(change_on, 0.5 * change_off);
  // d* reproduces the centroid rule's region: equal aneurysm wall volumes
  // (to 0.1 % at medium and fine; coarse has the centroid rule's largest
  // jags).
  for (const std::string level : {"coarse", "medium"})
    EXPECT_NEAR(on[level].aneurysm_volume / off[level].aneurysm_volume, 1,
                level == "coarse" ? 0.01 : 0.002)
        << level;
}

TEST(WeakRegion, CentroidRuleReproducesTheOldTagging)
{
  AneurysmGeometry g;
  g.weak_region = WeakRegionRule::centroid;
  TetMesh m;
  mesh_and_summarise(g, "coarse", &m);
  std::map<std::int32_t, std::int64_t> count;
  for (auto t : m.cell_tags)
    ++count[t];
  std::cout << "centroid rule, coarse: fluid " << count[tags::fluid] << ", sac "
            << count[tags::sac] << ", artery " << count[tags::artery]
            << ", aneurysm " << count[tags::aneurysm] << " cells\n";
  // The counts of the generator before the conforming rule existed.
  EXPECT_EQ(count[tags::fluid], 17872);
  EXPECT_EQ(count[tags::sac], 9696);
  EXPECT_EQ(count[tags::artery], 8098);
  EXPECT_EQ(count[tags::aneurysm], 4322);
  for (std::int64_t c = 0; c < m.num_cells(); ++c)
  {
    if (m.cell_tags[c] != tags::artery && m.cell_tags[c] != tags::aneurysm)
      continue;
    double p[3] = {0, 0, 0};
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 3; ++k)
        p[k] += 0.25 * m.x[3 * m.cells[4 * c + j] + k];
    ASSERT_EQ(m.cell_tags[c],
              centreline_distance(g, p) > g.lumen_radius + g.wall
                  ? tags::aneurysm
                  : tags::artery)
        << "cell " << c;
  }
}

TEST(WeakRegion, StlDomesNeedTheCentroidRule)
{
  AneurysmGeometry g;
  g.dome_stl = std::string(ANXFSI_SOURCE_DIR) + "/meshing/domes/bleb.stl";
  EXPECT_THROW(mesh_aneurysm(g, aneurysm_sizes("coarse")), std::runtime_error);
  AneurysmGeometry inside;
  inside.weak_region_distance = 1.3; // inside the lumen: no split
  EXPECT_THROW(mesh_aneurysm(inside, aneurysm_sizes("coarse")),
               std::runtime_error);
}
