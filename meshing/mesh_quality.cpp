// Volumes, areas and shape measures of tetrahedral meshes.
#include "meshing/mesh_quality.h"
#include "anxfsi/core/tags.h"
#include "anxfsi/core/tet_geometry.h"
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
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
    out << "  " << std::left << std::setw(14) << tags::facet_name(tag)
        << std::right << std::setw(10) << count << std::setw(14)
        << std::setprecision(6) << s.area.at(tag) << "\n";
  out.flags(flags);
}

double mean_edge_length(const TetMesh& mesh,
                        const std::function<bool(const double*)>& select)
{
  double sum = 0;
  std::int64_t edges = 0;
  for (std::int64_t c = 0; c < mesh.num_cells(); ++c)
  {
    const auto p = cell_points(mesh, c);
    double centroid[3] = {0, 0, 0};
    for (const Point& q : p)
      for (int k = 0; k < 3; ++k)
        centroid[k] += 0.25 * q[k];
    if (!select(centroid))
      continue;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j, ++edges)
        sum += geometry::norm(geometry::sub(p[i], p[j]));
  }
  return edges ? sum / edges : 0.0;
}

LumenFaces aneurysm_lumen_faces(const TetMesh& mesh, const AneurysmGeometry& g)
{
  // gmsh evaluates the faces' parametrisations: its nodes are on them to
  // about 1e-13 mm; the facets of a neighbouring face stay at least a
  // fraction of the fillet radius away except along the shared rim.
  const double tolerance = 1e-7;
  auto on_sphere = [&](const Point& p)
  {
    return std::abs(std::hypot(p[0], p[1] - g.sphere_height, p[2]) -
                    g.sphere_radius) < tolerance;
  };
  auto on_torus = [&](const Point& p)
  {
    return std::abs(centreline_distance(g, p.data()) - g.lumen_radius) <
           tolerance;
  };
  LumenFaces faces;
  double neck_length = 0;
  for (std::int64_t f = 0; f < mesh.num_facets(); ++f)
  {
    if (mesh.facet_tags[f] != tags::fsi)
      continue;
    const auto* n = &mesh.facets[3 * f];
    const Point p[3] = {point(mesh, n[0]), point(mesh, n[1]),
                        point(mesh, n[2])};
    int sphere = 0, torus = 0;
    for (const Point& q : p)
    {
      sphere += on_sphere(q);
      torus += on_torus(q);
    }
    LumenFace& face =
        sphere == 3 ? faces.dome : (torus == 3 ? faces.torus : faces.fillet);
    ++face.facets;
    face.area +=
        0.5 * geometry::norm(geometry::cross(geometry::sub(p[1], p[0]),
                                             geometry::sub(p[2], p[0])));
    for (int k = 0; k < 3; ++k)
    {
      const double edge = geometry::norm(geometry::sub(p[(k + 1) % 3], p[k]));
      face.mean_edge += edge;
      if (&face == &faces.fillet && on_torus(p[k]) && on_torus(p[(k + 1) % 3]))
        neck_length += edge;
    }
  }
  for (LumenFace* face : {&faces.dome, &faces.fillet, &faces.torus})
    if (face->facets > 0)
      face->mean_edge /= 3.0 * face->facets;
  if (neck_length > 0 && faces.fillet.mean_edge > 0)
    faces.fillet_across =
        faces.fillet.area / neck_length / faces.fillet.mean_edge;
  return faces;
}

std::uint64_t mesh_fingerprint(const TetMesh& mesh)
{
  std::uint64_t h = 1469598103934665603ull;
  auto add = [&](const auto& array)
  {
    const auto* bytes = reinterpret_cast<const unsigned char*>(array.data());
    for (std::size_t i = 0; i < array.size() * sizeof(array[0]); ++i)
    {
      h ^= bytes[i];
      h *= 1099511628211ull;
    }
  };
  add(mesh.x);
  add(mesh.cells);
  add(mesh.cell_tags);
  add(mesh.facets);
  add(mesh.facet_tags);
  return h;
}
} // namespace anxfsi::meshing
