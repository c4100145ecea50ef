// Dome surfaces that replace the sphere of the idealised aneurysm: STL input
// and output, and synthetic domes fitted to the benchmark's neck.
#pragma once

#include "meshing/layered_mesh.h"
#include <filesystem>
#include <string>
#include <vector>

namespace anxfsi::meshing
{
/// Read an ASCII or binary STL file. Vertices closer than `merge_tolerance`
/// (relative to the bounding box diagonal) are merged.
/// @throws std::runtime_error naming the file if it cannot be read
LumenSurface read_stl(const std::filesystem::path& file,
                      double merge_tolerance = 1e-9);

/// Write `surface` as an ASCII STL file named `name` inside.
void write_stl(const LumenSurface& surface, const std::filesystem::path& file,
               const std::string& name = "dome");

/// Add a closed triangulated surface to gmsh's OpenCASCADE model as a
/// polyhedral solid (one plane face per triangle) and return its volume
/// tag. Needs an initialised gmsh.
/// @throws std::runtime_error if the STL is not a closed manifold surface
int add_occ_solid_from_stl(const std::filesystem::path& file);

/// The synthetic domes shipped with the project.
enum class DomeShape
{
  ellipsoid, ///< elongated along the dome axis (+y)
  tilted,    ///< an elongated dome leaning 30 degrees towards -x
  bleb,      ///< the benchmark sphere with a daughter bleb near its top
};

/// The file stem of a shape ("ellipsoid", "tilted", "bleb").
std::string dome_name(DomeShape shape);

/// A closed, outward-oriented dome surface over the neck of the idealised
/// aneurysm (torus radius 4.3, lumen radius 1.4): its lower end dips into
/// the torus lumen near (0, 4.8, 0) like the benchmark sphere, so fusing it
/// with the half torus gives one neck. Built by mapping a subdivided
/// icosahedron (`subdivisions` levels: 20 4^n triangles).
LumenSurface synthetic_dome(DomeShape shape, int subdivisions = 3);

/// Write all synthetic domes as <directory>/<name>.stl; returns the paths.
std::vector<std::filesystem::path>
write_synthetic_domes(const std::filesystem::path& directory,
                      int subdivisions = 3);
} // namespace anxfsi::meshing
