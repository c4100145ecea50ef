// Distance from the nodes of a distributed mesh to a tagged boundary
// surface (Γ_FSI), the input of the mesh-motion stiffening weight.
#pragma once

#include "anxfsi/core/tagged_mesh.h"
#include <cstdint>
#include <vector>

namespace anxfsi::motion
{
/// Exact Euclidean distance from every local geometry node (owned and
/// ghost, in the order of `mesh.mesh->geometry().x()`) to the union of the
/// triangles tagged `facet_tag` in `mesh.facet_tags`, on whichever rank
/// they are owned.
///
/// Algorithm: every rank sends its owned tagged triangles (node input
/// indices and coordinates) to all ranks (MPI_Allgatherv), builds a small
/// serial triangle mesh of the whole surface and a DOLFINx BoundingBoxTree
/// on it, and queries it for its own nodes (closest entity via the
/// midpoint tree, then the exact point-triangle distance by GJK). Cost:
/// the surface has N_s = O(N^(2/3)) triangles for N mesh nodes, so the
/// gather and the tree (O(N_s log N_s)) are small next to the
/// O((N / p) log N_s) queries; overall ~N log N, independent of the
/// partition. Memory per rank: O(N_s).
///
/// Collective over the mesh's communicator.
/// @throws std::runtime_error if no facet carries `facet_tag` on any rank
std::vector<double> distance_to_tagged_facets(const TaggedMesh& mesh,
                                              std::int32_t facet_tag);
} // namespace anxfsi::motion
