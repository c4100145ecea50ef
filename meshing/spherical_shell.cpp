// gmsh OCC construction of the spherical-shell verification mesh.
#include "meshing/spherical_shell.h"
#include <algorithm>
#include <cmath>
#include <gmsh.h>
#include <stdexcept>
#include <string>

namespace anxfsi::meshing
{
TetMesh spherical_shell(const SphericalShellOptions& options)
{
  if (!(options.inner_radius > 0) || !(options.thickness > 0) ||
      !(options.mesh_size > 0))
    throw std::runtime_error("spherical_shell: inner_radius, thickness and "
                             "mesh_size must be positive");
  const double r_inner = options.inner_radius;
  const double r_outer = r_inner + options.thickness;

  GmshSession session(options.gmsh);
  gmsh::model::add("spherical_shell");
  // Latitude 0..pi/2 and azimuth 0..pi/2 give the octant.
  const double pi = std::acos(-1.0);
  const double lat_min = options.octant ? 0.0 : -pi / 2;
  const double azimuth = options.octant ? pi / 2 : 2 * pi;
  const int outer = gmsh::model::occ::addSphere(0, 0, 0, r_outer, -1, lat_min,
                                                pi / 2, azimuth);
  const int inner = gmsh::model::occ::addSphere(0, 0, 0, r_inner, -1, lat_min,
                                                pi / 2, azimuth);
  gmsh::vectorpair shell;
  std::vector<gmsh::vectorpair> map;
  gmsh::model::occ::cut({{3, outer}}, {{3, inner}}, shell, map);
  gmsh::model::occ::synchronize();
  if (shell.size() != 1)
    throw std::runtime_error("spherical_shell: the boolean cut gave " +
                             std::to_string(shell.size()) + " volumes");

  // Spherical faces by their extent: the bounding box of a sphere patch
  // reaches its radius, plane faces are told apart by their type.
  std::vector<int> fsi, exterior;
  gmsh::vectorpair faces;
  gmsh::model::getBoundary(shell, faces, false, false, false);
  for (auto [dim, tag] : faces)
  {
    std::string type;
    gmsh::model::getType(dim, tag, type);
    if (type == "Plane")
      continue;
    double x0, y0, z0, x1, y1, z1;
    gmsh::model::getBoundingBox(dim, tag, x0, y0, z0, x1, y1, z1);
    const double extent = std::max({x1, y1, z1});
    (extent < 0.5 * (r_inner + r_outer) ? fsi : exterior)
        .push_back(std::abs(tag));
  }
  if (fsi.empty() || exterior.empty())
    throw std::runtime_error("spherical_shell: could not identify the inner "
                             "and outer spheres");
  const std::string cell_name(
      tags::name_of(tags::cell_names, options.cell_tag));
  gmsh::model::setPhysicalName(
      3, gmsh::model::addPhysicalGroup(3, {shell[0].second}), cell_name);
  gmsh::model::setPhysicalName(2, gmsh::model::addPhysicalGroup(2, fsi), "fsi");
  gmsh::model::setPhysicalName(2, gmsh::model::addPhysicalGroup(2, exterior),
                               "exterior");

  gmsh::option::setNumber("Mesh.MeshSizeMin", options.mesh_size);
  gmsh::option::setNumber("Mesh.MeshSizeMax", options.mesh_size);
  gmsh::option::setNumber("Mesh.MeshSizeFromCurvature", 0);
  gmsh::option::setNumber("Mesh.MeshSizeExtendFromBoundary", 0);
  gmsh::option::setNumber("Mesh.MeshSizeFromPoints", 0);
  gmsh::option::setNumber("Mesh.Optimize", 1);
  gmsh::model::mesh::generate(3);
  return tet_mesh_from_model({cell_name}, {"fsi", "exterior"},
                             "spherical_shell");
}
} // namespace anxfsi::meshing
