// The open wall surface of a synthetic Y bifurcation (gmsh OpenCASCADE,
// lengths in mm) for the vessel-surface tests: the surface pipeline's input
// with its exact volume and wall area.
#pragma once

#include "meshing/gmsh_model.h"
#include "meshing/layered_mesh.h"
#include <cmath>
#include <gmsh.h>
#include <string>
#include <vector>

namespace anxfsi::test
{
/// The open wall of a Y bifurcation: trunk r 1 along +y to the origin
/// (inlet at y = -6), branches r 0.8 (+45 deg, length 6) and r 0.7 (-45
/// deg, length 8), a ball of r 1 at the junction; with the exact (OCC)
/// volume and wall area.
struct OpenY
{
  meshing::LumenSurface wall;
  double volume = 0, wall_area = 0;
};

/// A sphere fused with the Y: a synthetic aneurysm.
struct Bulge
{
  double centre[3] = {0, 0, 0};
  double radius = 0; ///< 0: none
};

/// With a bulge, `bulge_area` is the exact area of its cap (the sphere's
/// face on the lumen).
inline OpenY open_y(double h, const Bulge& bulge = {},
                    double* bulge_area = nullptr)
{
  meshing::GmshSession session;
  namespace occ = gmsh::model::occ;
  gmsh::model::add("open_y");
  const double a = M_PI / 4;
  const int trunk = occ::addCylinder(0, -6, 0, 0, 6, 0, 1.0);
  gmsh::vectorpair tools{
      {3, occ::addSphere(0, 0, 0, 1.0)},
      {3, occ::addCylinder(0, 0, 0, 6 * std::sin(a), 6 * std::cos(a), 0, 0.8)},
      {3,
       occ::addCylinder(0, 0, 0, -8 * std::sin(a), 8 * std::cos(a), 0, 0.7)}};
  if (bulge.radius > 0)
    tools.push_back({3, occ::addSphere(bulge.centre[0], bulge.centre[1],
                                       bulge.centre[2], bulge.radius)});
  gmsh::vectorpair lumen;
  std::vector<gmsh::vectorpair> map;
  occ::fuse({{3, trunk}}, tools, lumen, map);
  occ::synchronize();
  OpenY y;
  if (bulge_area)
    *bulge_area = 0;
  occ::getMass(3, lumen.at(0).second, y.volume);
  gmsh::vectorpair faces;
  gmsh::model::getBoundary(lumen, faces, false, false, false);
  std::vector<int> wall;
  for (auto [dim, face] : faces)
  {
    std::string type;
    gmsh::model::getType(2, std::abs(face), type);
    if (type == "Plane")
      continue; // the end discs
    wall.push_back(std::abs(face));
    double area;
    occ::getMass(2, std::abs(face), area);
    y.wall_area += area;
    double c[3];
    occ::getCenterOfMass(2, std::abs(face), c[0], c[1], c[2]);
    if (bulge_area && type == "Sphere" &&
        std::hypot(c[0] - bulge.centre[0], c[1] - bulge.centre[1],
                   c[2] - bulge.centre[2]) < bulge.radius)
      *bulge_area += area;
  }
  gmsh::option::setNumber("Mesh.MeshSizeMin", h);
  gmsh::option::setNumber("Mesh.MeshSizeMax", h);
  gmsh::option::setNumber("Mesh.MeshSizeFromCurvature", 0);
  gmsh::model::mesh::generate(2);
  y.wall = meshing::lumen_surface_from_model(wall);
  return y;
}
} // namespace anxfsi::test
