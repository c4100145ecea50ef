// Closed-surface tetrahedralisation with TetGen.
#include "meshing/core_fill.h"
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <dlfcn.h>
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
} // namespace

CoreFill fill_closed_surface(const std::vector<double>& x,
                             const std::vector<std::int64_t>& triangles,
                             double size, const SizeField& size_field)
{
  if (!(size > 0))
    throw std::runtime_error("core fill: size must be positive");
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
