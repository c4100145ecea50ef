// Reading and writing FSI domains in our XDMF/HDF5 layout (written by
// `anxfsi mesh`, read in parallel). gmsh .msh input is in meshing/.
#pragma once

#include "anxfsi/core/tagged_mesh.h"
#include "anxfsi/core/tet_mesh.h"
#include <filesystem>
#include <optional>
#include <vector>

namespace anxfsi
{
/// The distributed meshes of one domain. A part that was not asked for (the
/// solid of a rigid case) is not read and stays empty.
struct Domain
{
  std::optional<TaggedMesh> fluid;
  std::optional<TaggedMesh> solid;
  std::int64_t num_interface_nodes = 0; ///< see DomainMeshes
  /// The aneurysm wall's lumen side: the Γ_FSI nodes of the solid's fsi
  /// facets whose cell is tagged `aneurysm`, by input index (the same in
  /// both meshes, DomainMeshes), sorted; and the number of those facets.
  /// Read whether or not the solid is loaded; empty without an aneurysm.
  std::vector<std::int64_t> aneurysm_wall_nodes;
  std::int64_t aneurysm_wall_facets = 0;
  std::map<std::string, std::string> metadata;
};

/// Which parts of a domain to load.
struct DomainParts
{
  bool fluid = true;
  bool solid = true;
};

/// Write `domain` as <stem>.xdmf + <stem>.h5 (grids "fluid", "fluid_cells",
/// "fluid_facets", "solid", ...; opens in ParaView) and <stem>.mesh.toml
/// (interface size, tag names, metadata). Serial: call on one rank.
void write_domain(const std::filesystem::path& stem,
                  const DomainMeshes& domain);

/// Read a domain written by write_domain, in parallel over `comm`.
/// @throws std::runtime_error naming the file if it is missing or malformed
Domain read_domain(MPI_Comm comm, const std::filesystem::path& stem,
                   DomainParts parts, double length_scale);
} // namespace anxfsi
