// Closed-surface tetrahedralisation with TetGen.
#include "meshing/core_fill.h"
#include "anxfsi/core/tet_geometry.h"
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <dlfcn.h>
#include <map>
#include <stdexcept>
#include <string>
#define TETLIBRARY
#include <tetgen.h>

namespace anxfsi::meshing
{
namespace
{
using Tetrahedralize = void (*)(char*, tetgenio*, tetgenio*, tetgenio*,
                                tetgenio*);

// TetGen's tetrahedralize(), from libtet loaded with its own symbols first:
// libgmsh exports an older, incompatible tetgenmesh class under the same
// names, and with ordinary linking libtet's internal calls would go to it.
Tetrahedralize tetgen()
{
  static const Tetrahedralize function = []
  {
    void* library =
        dlopen("libtet.so.1.5", RTLD_NOW | RTLD_LOCAL | RTLD_DEEPBIND);
    if (!library)
      throw std::runtime_error(std::string("core fill: cannot load TetGen: ") +
                               dlerror());
    void* symbol = dlsym(library, "_Z14tetrahedralizePcP8tetgenioS1_S1_S1_");
    if (!symbol)
      throw std::runtime_error("core fill: libtet has no tetrahedralize()");
    return reinterpret_cast<Tetrahedralize>(symbol);
  }();
  return function;
}

// Twice the volume of the regular tetrahedron of edge h: the bound on a
// cell's volume (see the switches below).
double volume_bound(double h) { return 2 * h * h * h / (6 * std::sqrt(2.0)); }

// The size field of the fill running on this thread: TetGen's callback is
// a plain function pointer.
thread_local const SizeField* active_field = nullptr;

// TetGen's tetunsuitable callback: split a tetrahedron whose volume
// exceeds the bound of the size at its centroid.
bool too_big(REAL* a, REAL* b, REAL* c, REAL* d, REAL*, REAL)
{
  double centroid[3], e[3][3];
  for (int k = 0; k < 3; ++k)
  {
    centroid[k] = 0.25 * (a[k] + b[k] + c[k] + d[k]);
    e[0][k] = b[k] - a[k];
    e[1][k] = c[k] - a[k];
    e[2][k] = d[k] - a[k];
  }
  const double volume =
      std::abs(e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
               e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
               e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0])) /
      6;
  return volume > volume_bound((*active_field)(centroid));
}
using geometry::cross;
using geometry::dot;
using geometry::sub;
using Vec = geometry::Point;

/// Where segment p-q passes through the interior of triangle (a, b, c)
/// (Moeller-Trumbore, strictly inside both), or nothing.
std::optional<Vec> segment_crosses(const Vec& p, const Vec& q, const Vec& a,
                                   const Vec& b, const Vec& c)
{
  constexpr double margin = 1e-9; // barycentric: touching is not crossing
  const Vec d = sub(q, p), e1 = sub(b, a), e2 = sub(c, a);
  const Vec h = cross(d, e2);
  const double det = dot(e1, h);
  if (std::abs(det) < 1e-14 * std::sqrt(dot(d, d) * dot(e1, e1) * dot(e2, e2)))
    return std::nullopt; // parallel
  const Vec s = sub(p, a);
  const double u = dot(s, h) / det;
  const Vec w = cross(s, e1);
  const double v = dot(d, w) / det, t = dot(e2, w) / det;
  if (u > margin && v > margin && u + v < 1 - margin && t > margin &&
      t < 1 - margin)
    return Vec{p[0] + t * d[0], p[1] + t * d[1], p[2] + t * d[2]};
  return std::nullopt;
}
} // namespace

std::vector<Crossing>
surface_crossings(const std::vector<double>& x,
                  const std::vector<std::int64_t>& triangles, std::size_t limit)
{
  std::vector<Crossing> crossings;
  const std::size_t n = triangles.size() / 3;
  auto corner = [&](std::size_t t, int k)
  {
    const std::int64_t v = triangles[3 * t + k];
    return Vec{x[3 * v], x[3 * v + 1], x[3 * v + 2]};
  };
  double h = 0;
  std::vector<Vec> lo(n), hi(n);
  for (std::size_t t = 0; t < n; ++t)
  {
    lo[t] = hi[t] = corner(t, 0);
    for (int k = 0; k < 3; ++k)
    {
      const Vec p = corner(t, k), e = sub(corner(t, (k + 1) % 3), p);
      h = std::max(h, std::sqrt(dot(e, e)));
      for (int j = 0; j < 3; ++j)
      {
        lo[t][j] = std::min(lo[t][j], p[j]);
        hi[t][j] = std::max(hi[t][j], p[j]);
      }
    }
  }
  if (!(h > 0))
    return crossings;
  // Each triangle in every cell its box touches (boxes are at most one
  // cell wide, so at most 8 cells).
  std::map<std::array<std::int64_t, 3>, std::vector<std::size_t>> grid;
  auto cell = [h](double c)
  { return static_cast<std::int64_t>(std::floor(c / h)); };
  for (std::size_t t = 0; t < n; ++t)
    for (std::int64_t i = cell(lo[t][0]); i <= cell(hi[t][0]); ++i)
      for (std::int64_t j = cell(lo[t][1]); j <= cell(hi[t][1]); ++j)
        for (std::int64_t k = cell(lo[t][2]); k <= cell(hi[t][2]); ++k)
          grid[{i, j, k}].push_back(t);
  for (const auto& [key, members] : grid)
    for (std::size_t a = 0; a < members.size(); ++a)
      for (std::size_t b = a + 1; b < members.size(); ++b)
      {
        const std::size_t s = members[a], t = members[b];
        bool overlap = true;
        for (int j = 0; j < 3; ++j)
          overlap = overlap && lo[s][j] <= hi[t][j] && lo[t][j] <= hi[s][j];
        bool shared = false;
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j)
            shared = shared || triangles[3 * s + i] == triangles[3 * t + j];
        if (!overlap || shared)
          continue;
        // A pair in several cells is tested in one only: the cell of the
        // lowest corner of their boxes' overlap, which both touch.
        if (key !=
            std::array<std::int64_t, 3>{cell(std::max(lo[s][0], lo[t][0])),
                                        cell(std::max(lo[s][1], lo[t][1])),
                                        cell(std::max(lo[s][2], lo[t][2]))})
          continue;
        std::optional<Vec> p;
        for (auto [one, other] : {std::pair{s, t}, std::pair{t, s}})
          for (int k = 0; k < 3 && !p; ++k)
            p = segment_crosses(corner(one, k), corner(one, (k + 1) % 3),
                                corner(other, 0), corner(other, 1),
                                corner(other, 2));
        if (p)
        {
          crossings.push_back({s, t, *p});
          if (crossings.size() == limit)
            return crossings;
        }
      }
  return crossings;
}

CoreFill fill_closed_surface(const std::vector<double>& x,
                             const std::vector<std::int64_t>& triangles,
                             double size, const SizeField& size_field)
{
  if (!(size > 0))
    throw std::runtime_error("core fill: size must be positive");
  if (const auto c = surface_crossings(x, triangles, 1); !c.empty())
  {
    const auto& p = c.front().at;
    char where[96];
    std::snprintf(where, sizeof where, "(%.3f, %.3f, %.3f)", p[0], p[1], p[2]);
    throw SelfIntersection(
        p, std::string("core fill: the surface to fill intersects itself "
                       "at ") +
               where);
  }
  const std::size_t num_nodes = x.size() / 3;
  const std::size_t num_triangles = triangles.size() / 3;

  // tetgenio frees its arrays with delete[] on destruction.
  tetgenio in, out;
  in.firstnumber = 0;
  in.numberofpoints = static_cast<int>(num_nodes);
  in.pointlist = new REAL[x.size()];
  std::copy(x.begin(), x.end(), in.pointlist);
  in.numberoffacets = static_cast<int>(num_triangles);
  in.facetlist = new tetgenio::facet[num_triangles];
  for (std::size_t t = 0; t < num_triangles; ++t)
  {
    tetgenio::facet& f = in.facetlist[t];
    f.numberofpolygons = 1;
    f.polygonlist = new tetgenio::polygon[1];
    f.numberofholes = 0;
    f.holelist = nullptr;
    f.polygonlist[0].numberofvertices = 3;
    f.polygonlist[0].vertexlist = new int[3];
    for (int k = 0; k < 3; ++k)
      f.polygonlist[0].vertexlist[k] = static_cast<int>(triangles[3 * t + k]);
  }

  // p: the input is a surface; Y: add no nodes on it; q: radius-edge ratio
  // <= 1.4 and dihedral angles >= 12 degrees; o/150: optimise towards
  // dihedral angles <= 150 degrees; a: volume bound, see below; z: 0-based
  // numbering; Q: quiet. The bound is 2 volumes of the regular tetrahedron
  // of edge `size` (edge 1.26 size); TetGen's cells stay well below it. With
  // 4 the tube level C fluid mesh had gmsh's cell count (178.6k vs 178.0k)
  // but the fluid-only tubes of the Poiseuille and Womersley tests were
  // coarser than gmsh's and missed their bounds; 2 passes them and gives
  // tube C 209.6k fluid cells (paper ~176k).
  // A size field adds TetGen's callback, checked for every cell it
  // considers for refinement (in its Delaunay refinement, after the
  // volume bound).
  const double max_volume = volume_bound(size);
  if (size_field)
    in.tetunsuitable = too_big;
  active_field = &size_field;
  char switches[64];
  std::snprintf(switches, sizeof switches, "pYq1.4/12o/150a%.17gzQ",
                max_volume);
  try
  {
    tetgen()(switches, &in, &out, nullptr, nullptr);
  }
  catch (int code) // how TetGen reports its errors
  {
    active_field = nullptr;
    throw std::runtime_error("core fill: TetGen failed with code " +
                             std::to_string(code) +
                             " (3: self-intersecting surface)");
  }
  active_field = nullptr;
  // The surface nodes must come out first and unchanged (-Y, and none is
  // unused).
  if (out.numberofpoints < in.numberofpoints || out.numberofcorners != 4 ||
      !std::equal(x.begin(), x.end(), out.pointlist))
    throw std::runtime_error("core fill: TetGen changed the surface nodes");

  CoreFill fill;
  fill.interior_x.assign(out.pointlist + x.size(),
                         out.pointlist + 3 * out.numberofpoints);
  fill.cells.assign(out.tetrahedronlist,
                    out.tetrahedronlist + 4 * out.numberoftetrahedra);
  return fill;
}
} // namespace anxfsi::meshing
