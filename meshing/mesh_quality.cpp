// Volumes, areas and shape measures of tetrahedral meshes.
#include "meshing/mesh_quality.h"
#include "anxfsi/core/tags.h"
#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>

namespace anxfsi::meshing
{
namespace
{
using Vec = std::array<double, 3>;
Vec point(const TetMesh& m, std::int64_t v)
{
  return {m.x[3 * v], m.x[3 * v + 1], m.x[3 * v + 2]};
}
Vec sub(const Vec& a, const Vec& b)
{
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
Vec cross(const Vec& a, const Vec& b)
{
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
          a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec& a, const Vec& b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
double norm(const Vec& a) { return std::sqrt(dot(a, a)); }
} // namespace

double cell_volume(const TetMesh& mesh, std::int64_t c)
{
  const auto* n = &mesh.cells[4 * c];
  const Vec a = point(mesh, n[0]);
  return dot(sub(point(mesh, n[1]), a),
             cross(sub(point(mesh, n[2]), a), sub(point(mesh, n[3]), a))) /
         6.0;
}

MeshStatistics mesh_statistics(const TetMesh& mesh)
{
  MeshStatistics s;
  s.nodes = mesh.num_nodes();
  for (std::int64_t c = 0; c < mesh.num_cells(); ++c)
  {
    const std::int32_t tag = mesh.cell_tags[c];
    const auto* n = &mesh.cells[4 * c];
    Vec p[4];
    for (int j = 0; j < 4; ++j)
      p[j] = point(mesh, n[j]);
    const double v = cell_volume(mesh, c);
    ++s.cells[tag];
    s.volume[tag] += v;
    auto& q = s.quality[tag];
    q.min_volume = q.cells++ == 0 ? v : std::min(q.min_volume, v);
    // Face normals (outward for a positive cell); the dihedral angle at
    // the edge shared by faces i and j is pi minus the angle between them.
    Vec normal[4];
    for (int i = 0; i < 4; ++i)
    {
      const Vec& a = p[(i + 1) % 4];
      const Vec& b = p[(i + 2) % 4];
      const Vec& cc = p[(i + 3) % 4];
      Vec nn = cross(sub(b, a), sub(cc, a));
      if (dot(nn, sub(p[i], a)) > 0)
        nn = {-nn[0], -nn[1], -nn[2]};
      const double l = norm(nn);
      normal[i] = {nn[0] / l, nn[1] / l, nn[2] / l};
    }
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
      {
        const double angle =
            180.0 -
            std::acos(std::clamp(dot(normal[i], normal[j]), -1.0, 1.0)) *
                180.0 / M_PI;
        q.min_dihedral_deg = std::min(q.min_dihedral_deg, angle);
        q.max_dihedral_deg = std::max(q.max_dihedral_deg, angle);
      }
    double edges2 = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
        edges2 += dot(sub(p[i], p[j]), sub(p[i], p[j]));
    const double ratio =
        12.0 * std::cbrt(std::pow(3.0 * std::abs(v), 2)) / edges2;
    q.min_mean_ratio = std::min(q.min_mean_ratio, ratio);
    q.mean_mean_ratio += ratio;
  }
  for (auto& [tag, q] : s.quality)
    q.mean_mean_ratio /= q.cells;
  for (std::int64_t f = 0; f < mesh.num_facets(); ++f)
  {
    const auto* n = &mesh.facets[3 * f];
    const Vec a = point(mesh, n[0]);
    ++s.facets[mesh.facet_tags[f]];
    s.area[mesh.facet_tags[f]] +=
        0.5 * norm(cross(sub(point(mesh, n[1]), a), sub(point(mesh, n[2]), a)));
  }
  return s;
}

void print_statistics(std::ostream& out, const MeshStatistics& s)
{
  const auto flags = out.flags();
  out << "  nodes " << s.nodes << "\n";
  out << "  " << std::left << std::setw(10) << "cells" << std::right
      << std::setw(10) << "count" << std::setw(14) << "volume" << std::setw(12)
      << "min dihed" << std::setw(12) << "max dihed" << std::setw(12)
      << "min ratio" << std::setw(12) << "mean ratio"
      << "\n";
  for (auto& [tag, count] : s.cells)
  {
    const auto& q = s.quality.at(tag);
    out << "  " << std::left << std::setw(10)
        << tags::name_of(tags::cell_names, tag) << std::right << std::setw(10)
        << count << std::setw(14) << std::setprecision(6) << s.volume.at(tag)
        << std::setw(12) << std::setprecision(3) << q.min_dihedral_deg
        << std::setw(12) << q.max_dihedral_deg << std::setw(12)
        << q.min_mean_ratio << std::setw(12) << q.mean_mean_ratio << "\n";
  }
  out << "  " << std::left << std::setw(14) << "facets" << std::right
      << std::setw(10) << "count" << std::setw(14) << "area"
      << "\n";
  for (auto& [tag, count] : s.facets)
    out << "  " << std::left << std::setw(14)
        << tags::name_of(tags::facet_names, tag) << std::right << std::setw(10)
        << count << std::setw(14) << std::setprecision(6) << s.area.at(tag)
        << "\n";
  out.flags(flags);
}
} // namespace anxfsi::meshing
