// Global measures of a distributed tagged mesh: counts, tagged volumes and
// areas, and element quality. Used by `anxfsi info`, by tests comparing
// serial and parallel loads, and to watch element quality in ALE runs.
#pragma once

#include "anxfsi/core/tagged_mesh.h"
#include <map>

namespace anxfsi
{
/// Shape statistics of tetrahedra.
struct ElementQuality
{
  double min_dihedral_deg = 180; ///< smallest dihedral angle [degrees]
  double max_dihedral_deg = 0;   ///< largest dihedral angle [degrees]
  /// Mean-ratio quality 12 (3V)^(2/3) / sum(edge^2): 1 regular, -> 0 flat.
  double min_shape = 1;
  double mean_shape = 0;
  double min_volume = 0; ///< smallest |V| [m^3]
  /// Number of cells whose signed volume has the opposite sign of the
  /// majority (0 for a valid mesh in its reference orientation).
  std::int64_t num_inverted = 0;
};

/// Counts and measures, summed over all ranks (owned entities only, so the
/// result does not depend on the partition).
struct MeshMeasures
{
  std::int64_t num_cells = 0;
  std::int64_t num_vertices = 0;
  std::map<std::int32_t, std::int64_t> cells_per_tag;
  std::map<std::int32_t, double> volume_per_tag; ///< m^3
  std::map<std::int32_t, std::int64_t> facets_per_tag;
  std::map<std::int32_t, double> area_per_tag; ///< m^2
  double volume = 0;                           ///< m^3
  ElementQuality quality;
};

/// Collective over the mesh's communicator.
MeshMeasures measure(const TaggedMesh& m);

/// Signed volume of each local cell (owned and ghost) [m^3].
std::vector<double> signed_cell_volumes(const dolfinx::mesh::Mesh& mesh);

/// Quality of the owned cells, collective.
ElementQuality element_quality(const dolfinx::mesh::Mesh& mesh);
} // namespace anxfsi
