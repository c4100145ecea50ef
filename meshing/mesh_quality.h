// Measures of a TetMesh used by the meshing tests and the benchmark:
// volumes and areas per tag, element shape quality.
#pragma once

#include "anxfsi/core/tet_mesh.h"
#include "meshing/benchmark_family.h"
#include <cstdint>
#include <functional>
#include <map>
#include <ostream>

namespace anxfsi::meshing
{
/// Shape measures over a set of tetrahedra.
struct ShapeQuality
{
  std::int64_t cells = 0;
  double min_volume = 0;         ///< smallest signed volume
  double min_dihedral_deg = 180; ///< smallest dihedral angle [deg]
  double max_dihedral_deg = 0;   ///< largest dihedral angle [deg]
  /// Smallest mean-ratio quality 12 (3V)^(2/3) / sum of squared edge
  /// lengths: 1 for the regular tetrahedron, 0 for a flat one.
  double min_mean_ratio = 1;
  double mean_mean_ratio = 0;
};

/// Counts and measures of a mesh, per cell tag and per facet tag.
struct MeshStatistics
{
  std::int64_t nodes = 0;
  std::map<std::int32_t, std::int64_t> cells;   ///< per cell tag
  std::map<std::int32_t, double> volume;        ///< per cell tag
  std::map<std::int32_t, ShapeQuality> quality; ///< per cell tag
  std::map<std::int32_t, std::int64_t> facets;  ///< per facet tag
  std::map<std::int32_t, double> area;          ///< per facet tag
};

/// Signed volume of tetrahedron `c` (positive if its nodes 1, 2, 3 turn
/// counter-clockwise seen from node 0's far side).
double cell_volume(const TetMesh& mesh, std::int64_t c);

/// Compute the statistics of `mesh`.
MeshStatistics mesh_statistics(const TetMesh& mesh);

/// Print the statistics as a table with tag names.
void print_statistics(std::ostream& out, const MeshStatistics& stats);

/// Mean edge length of the cells whose centroid satisfies `select`.
/// @return 0 if no cell does
double mean_edge_length(const TetMesh& mesh,
                        const std::function<bool(const double*)>& select);

/// Facets of one CAD face of the aneurysm lumen.
struct LumenFace
{
  std::int64_t facets = 0;
  double area = 0;
  double mean_edge = 0; ///< mean edge length of its facets
};

/// The aneurysm lumen (fsi facets) by the CAD face they mesh, told apart
/// by their nodes, which gmsh puts on the faces to rounding: the sphere's
/// (dome), the torus's, and those with nodes on neither, the neck fillet.
struct LumenFaces
{
  LumenFace dome, fillet, torus;
  /// Facets across the fillet: its area over the neck's length (the
  /// fillet's torus-side rim) and the fillet's mean edge length.
  double fillet_across = 0;
};
LumenFaces aneurysm_lumen_faces(const TetMesh& mesh,
                                const AneurysmGeometry& geometry);

/// FNV-1a hash of every array of the mesh, bit for bit: equal for
/// bit-identical meshes, different (all but surely) otherwise.
std::uint64_t mesh_fingerprint(const TetMesh& mesh);
} // namespace anxfsi::meshing
