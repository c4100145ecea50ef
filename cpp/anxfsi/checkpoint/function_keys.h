// Names for the dofs of a Function that survive repartitioning: a dof at a
// mesh vertex is named by the vertex's input node index (DOLFINx keeps the
// index a node had in the mesh file), a dof on an edge by the input indices
// of its two vertices, a dof inside a cell by the cell's original index.
// Together with a fingerprint of the mesh they let a run on M ranks restore
// what a run on N ranks wrote.
#pragma once

#include <cstdint>
#include <dolfinx/fem/FunctionSpace.h>
#include <dolfinx/mesh/Mesh.h>
#include <vector>

namespace anxfsi::checkpoint
{
/// The dofs of one entity kind (vertices, edges or cells) as rows: row i holds
/// the values of entity keys[i] at positions[i * width, (i + 1) * width) of the
/// Function's array (each entity's dofs in the element's order, block
/// components innermost).
struct DofRows
{
  std::vector<std::int64_t> keys;
  std::vector<std::int32_t> positions;
  int width = 0; ///< dofs per entity x block size (0: no dofs of this kind)
};

/// A space's dofs at vertices, on edges and inside cells.
struct FunctionKeys
{
  DofRows vertices; ///< keyed by input node index
  /// keyed by lo * N + hi, lo < hi the input node indices of the edge's
  /// vertices and N the global number of nodes
  DofRows edges;
  DofRows cells; ///< keyed by original cell index
};

/// The rows of the dofs of `V` on this rank: only owned dofs (for writing)
/// or every dof whose entity is known here (for reading). Local.
/// @throws CheckpointError for elements with dofs on faces, with several
/// dofs per edge (only P1, P2, DG and mixed spaces of them are supported)
/// or for a subspace view
FunctionKeys function_keys(const dolfinx::fem::FunctionSpace& V,
                           bool owned_only);

/// Global node and cell counts and an order-independent hash of every cell's
/// original index and input node indices: equal for the same mesh file on any
/// number of ranks, whatever the current (moved) coordinates. Collective.
struct MeshFingerprint
{
  std::int64_t nodes = 0;
  std::int64_t cells = 0;
  std::uint64_t hash = 0;
  bool operator==(const MeshFingerprint&) const = default;
};
MeshFingerprint mesh_fingerprint(const dolfinx::mesh::Mesh& mesh);
} // namespace anxfsi::checkpoint
