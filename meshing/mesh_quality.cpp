// Volumes, areas and shape measures of tetrahedral meshes.
#include "meshing/mesh_quality.h"
#include "anxfsi/core/tags.h"
#include "anxfsi/core/tet_geometry.h"
#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>

namespace anxfsi::meshing
{
namespace
{
using geometry::Point;
Point point(const TetMesh& m, std::int64_t v)
{
  return {m.x[3 * v], m.x[3 * v + 1], m.x[3 * v + 2]};
}
std::array<Point, 4> cell_points(const TetMesh& m, std::int64_t c)
{
  const auto* n = &m.cells[4 * c];
  return {point(m, n[0]), point(m, n[1]), point(m, n[2]), point(m, n[3])};
}
} // namespace

double cell_volume(const TetMesh& mesh, std::int64_t c)
{
  return geometry::signed_volume(cell_points(mesh, c));
}

MeshStatistics mesh_statistics(const TetMesh& mesh)
{
  MeshStatistics s;
  s.nodes = mesh.num_nodes();
  for (std::int64_t c = 0; c < mesh.num_cells(); ++c)
  {
    const std::int32_t tag = mesh.cell_tags[c];
    const geometry::TetShape shape = geometry::tet_shape(cell_points(mesh, c));
    const double v = shape.volume;
    ++s.cells[tag];
    s.volume[tag] += v;
    auto& q = s.quality[tag];
    q.min_volume = q.cells++ == 0 ? v : std::min(q.min_volume, v);
    q.min_dihedral_deg = std::min(q.min_dihedral_deg, shape.min_dihedral_deg);
    q.max_dihedral_deg = std::max(q.max_dihedral_deg, shape.max_dihedral_deg);
    q.min_mean_ratio = std::min(q.min_mean_ratio, shape.mean_ratio);
    q.mean_mean_ratio += shape.mean_ratio;
  }
  for (auto& [tag, q] : s.quality)
    q.mean_mean_ratio /= q.cells;
  for (std::int64_t f = 0; f < mesh.num_facets(); ++f)
  {
    const auto* n = &mesh.facets[3 * f];
    ++s.facets[mesh.facet_tags[f]];
    s.area[mesh.facet_tags[f]] += geometry::triangle_area(
        point(mesh, n[0]), point(mesh, n[1]), point(mesh, n[2]));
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
