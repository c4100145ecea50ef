// A distributed DOLFINx mesh together with its cell and facet tags, and the
// step that builds one from a serial TetMesh.
#pragma once

#include "anxfsi/core/tet_mesh.h"
#include <dolfinx/mesh/Mesh.h>
#include <dolfinx/mesh/MeshTags.h>
#include <memory>
#include <mpi.h>
#include <vector>

namespace anxfsi
{
/// A DOLFINx mesh with the tags of its cells (tags::Cell) and of its
/// boundary facets (tags::Facet). Coordinates are in metres.
struct TaggedMesh
{
  std::shared_ptr<dolfinx::mesh::Mesh> mesh;
  std::shared_ptr<dolfinx::mesh::MeshTags<std::int32_t>> cell_tags;
  std::shared_ptr<dolfinx::mesh::MeshTags<std::int32_t>> facet_tags;
};

/// This rank's owned facets tagged `facet_tag`, in the facet tags' order
/// (none without facet tags). Owned only, so that a sum over them counts
/// each facet once across ranks.
std::vector<std::int32_t> owned_facets(const TaggedMesh& m,
                                       std::int32_t facet_tag);

/// Distribute a mesh held on rank 0 over `comm` (other ranks pass an empty
/// TetMesh). Node i of the input keeps input index i
/// (`geometry().input_global_indices()`), which the FSI interface map uses.
/// @param[in] length_scale factor from the input unit to metres (1e-3 for mm)
TaggedMesh distribute(MPI_Comm comm, const TetMesh& on_root,
                      double length_scale);

/// Tags of dimension `dim` from entities given by their nodes' input
/// indices (any rank may hold any entity; collective).
std::shared_ptr<dolfinx::mesh::MeshTags<std::int32_t>>
make_tags(const std::shared_ptr<dolfinx::mesh::Mesh>& mesh, int dim,
          std::span<const std::int64_t> entities,
          std::span<const std::int32_t> values);
} // namespace anxfsi
