// Access to gmsh from the meshing library: session lifetime, and conversion
// between the current gmsh model and anxfsi::TetMesh.
#pragma once

#include "anxfsi/core/tet_mesh.h"
#include <filesystem>

namespace anxfsi::meshing
{
/// How the generators drive gmsh.
struct GmshOptions
{
  /// gmsh General.Verbosity (0 silent ... 5 debug). Above 0 gmsh also
  /// prints to the terminal.
  int verbosity = 0;
  /// Threads for gmsh (General.NumThreads); 1 keeps runs reproducible.
  int num_threads = 1;
};

/// Initialises gmsh on construction and finalises it on destruction. gmsh
/// has one global state: only one session may be alive at a time.
class GmshSession
{
public:
  explicit GmshSession(const GmshOptions& options = {});
  ~GmshSession();
  GmshSession(const GmshSession&) = delete;
  GmshSession& operator=(const GmshSession&) = delete;
};

/// Build a TetMesh from the current gmsh model's mesh. Cells come from the
/// 3D physical groups named after tags::cell_names, triangles from the 2D
/// groups named after tags::facet_names or outlet_k (tags::facet_tag;
/// other groups are ignored). Nodes
/// not used by any tetrahedron are dropped.
/// @param[in] required_cells names of the cell groups that must exist
/// @param[in] required_facets names of the facet groups that must exist
/// @param[in] source what to name in error messages (e.g. the file)
/// @throws std::runtime_error naming `source` and the group if a required
/// group is missing or empty, or if a group holds non-tetrahedral cells.
TetMesh tet_mesh_from_model(const std::vector<std::string>& required_cells,
                            const std::vector<std::string>& required_facets,
                            const std::string& source = "gmsh model");

/// Read a gmsh .msh file whose physical groups carry the tag names
/// ("fluid", "sac", "artery", "aneurysm", "inlet", "outlet", "fsi",
/// "exterior", "clamp_inlet", "clamp_outlet", and for several outlets
/// "outlet_1" (= "outlet"), "outlet_2", ...). "fluid", "inlet", "outlet"
/// (or "outlet_1") and "fsi" are required; the solid groups are optional
/// (fluid-only domain), but if any solid cell group exists "exterior" is
/// required too. Coordinates are taken as they are in the file.
/// @throws std::runtime_error naming the file and the missing group
TetMesh read_gmsh(const std::filesystem::path& file,
                  const GmshOptions& options = {});

/// Write `mesh` as a gmsh .msh 4.1 file with the same physical group names,
/// so read_gmsh(write_gmsh(m)) == m up to node order.
void write_gmsh(const TetMesh& mesh, const std::filesystem::path& file,
                const GmshOptions& options = {});
} // namespace anxfsi::meshing
