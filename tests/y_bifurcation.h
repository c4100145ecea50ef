// A synthetic Y bifurcation for the multi-outlet tests: a trunk (the inlet)
// and two straight daughter branches (outlet_1, outlet_2) of OpenCASCADE
// cylinders fused with a ball at the junction, meshed by gmsh and written
// as a .msh whose physical groups carry the tag names (fluid, inlet,
// outlet_1, outlet_2, fsi). Lengths in mm.
#pragma once

#include "meshing/gmsh_model.h"
#include <array>
#include <cmath>
#include <filesystem>
#include <gmsh.h>
#include <stdexcept>
#include <string>
#include <vector>

namespace anxfsi::test
{
struct YBifurcation
{
  double trunk_radius = 1.0, trunk_length = 6.0; ///< along +y to the origin
  /// The branches leave the origin at +-angle from the y axis.
  std::array<double, 2> radius{0.8, 0.8}, length{6.0, 8.0};
  double angle_deg = 45.0;
  double cell_size = 0.3;
  /// Names of the groups of branch 1 and 2 and of the inlet (a test may
  /// rename or drop one: "" writes none).
  std::array<std::string, 2> outlet_names{"outlet_1", "outlet_2"};

  std::array<double, 3> direction(int branch) const
  {
    const double a = angle_deg * M_PI / 180 * (branch == 0 ? 1 : -1);
    return {std::sin(a), std::cos(a), 0.0};
  }

  /// Mesh it and write `file` (gmsh 4.1 .msh; serial: call on one rank).
  void write(const std::filesystem::path& file) const
  {
    meshing::GmshSession session;
    namespace occ = gmsh::model::occ;
    gmsh::model::add("y_bifurcation");
    const int trunk =
        occ::addCylinder(0, -trunk_length, 0, 0, trunk_length, 0, trunk_radius);
    gmsh::vectorpair tools{{3, occ::addSphere(0, 0, 0, trunk_radius)}};
    for (int b = 0; b < 2; ++b)
    {
      const auto d = direction(b);
      tools.push_back({3, occ::addCylinder(0, 0, 0, length[b] * d[0],
                                           length[b] * d[1], 0, radius[b])});
    }
    gmsh::vectorpair lumen;
    std::vector<gmsh::vectorpair> map;
    occ::fuse({{3, trunk}}, tools, lumen, map);
    occ::synchronize();
    if (lumen.size() != 1)
      throw std::runtime_error("YBifurcation: the fuse is not one volume");
    // The end discs by their centres; every other face is the wall.
    std::vector<std::array<double, 3>> ends{{0, -trunk_length, 0}};
    for (int b = 0; b < 2; ++b)
    {
      const auto d = direction(b);
      ends.push_back({length[b] * d[0], length[b] * d[1], 0});
    }
    std::vector<std::vector<int>> end_faces(3);
    std::vector<int> wall;
    gmsh::vectorpair faces;
    gmsh::model::getBoundary(lumen, faces, false, false, false);
    for (auto [dim, face] : faces)
    {
      double x, y, z;
      occ::getCenterOfMass(2, std::abs(face), x, y, z);
      bool end = false;
      for (std::size_t e = 0; e < ends.size() && !end; ++e)
        if (std::hypot(x - ends[e][0], y - ends[e][1], z - ends[e][2]) < 1e-6)
        {
          end_faces[e].push_back(std::abs(face));
          end = true;
        }
      if (!end)
        wall.push_back(std::abs(face));
    }
    gmsh::option::setNumber("Mesh.MeshSizeMin", cell_size);
    gmsh::option::setNumber("Mesh.MeshSizeMax", cell_size);
    gmsh::option::setNumber("Mesh.MeshSizeFromCurvature", 0);
    auto group =
        [](int dim, const std::vector<int>& entities, const std::string& name)
    {
      if (!name.empty() && !entities.empty())
        gmsh::model::setPhysicalName(
            dim, gmsh::model::addPhysicalGroup(dim, entities), name);
    };
    group(3, {lumen[0].second}, "fluid");
    group(2, end_faces[0], "inlet");
    group(2, end_faces[1], outlet_names[0]);
    group(2, end_faces[2], outlet_names[1]);
    group(2, wall, "fsi");
    gmsh::model::mesh::generate(3);
    std::filesystem::create_directories(file.parent_path());
    gmsh::write(file.string());
  }

  /// Poiseuille resistance 8 mu L / (pi r^4) [Pa s/m^3] of branch b (its
  /// length from the junction point, lengths in mm -> m).
  double poiseuille_resistance(int b, double mu) const
  {
    const double r = radius[b] * 1e-3, l = length[b] * 1e-3;
    return 8 * mu * l / (M_PI * std::pow(r, 4));
  }
};
} // namespace anxfsi::test
