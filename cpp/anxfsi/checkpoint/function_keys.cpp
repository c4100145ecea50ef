// Partition-independent dof names and mesh fingerprints.
#include "anxfsi/checkpoint/function_keys.h"
#include "anxfsi/checkpoint/errors.h"
#include <algorithm>
#include <array>
#include <dolfinx/common/IndexMap.h>
#include <dolfinx/fem/CoordinateElement.h>
#include <dolfinx/fem/DofMap.h>
#include <dolfinx/fem/ElementDofLayout.h>
#include <dolfinx/fem/FiniteElement.h>
#include <dolfinx/mesh/cell_types.h>

namespace anxfsi::checkpoint
{
namespace
{
/// The local geometry node at each vertex of the reference cell.
std::vector<int> vertex_nodes(const dolfinx::mesh::Mesh& mesh, int vertices)
{
  const dolfinx::fem::ElementDofLayout layout =
      mesh.geometry().cmap().create_dof_layout();
  std::vector<int> nodes(vertices);
  for (int v = 0; v < vertices; ++v)
    nodes[v] = layout.entity_dofs(0, v).at(0);
  return nodes;
}

/// The largest number of dofs a scalar (leaf) element of `layout` has on
/// one edge.
int dofs_per_edge(const dolfinx::fem::ElementDofLayout& layout)
{
  if (layout.num_sub_dofmaps() == 0)
    return layout.num_entity_dofs(1);
  int n = 0;
  for (int k = 0; k < layout.num_sub_dofmaps(); ++k)
  {
    const int component[1] = {k};
    n = std::max(n, dofs_per_edge(layout.sub_layout(component)));
  }
  return n;
}

/// Throws unless every dof of V is on a vertex, on an edge (one per scalar
/// element) or inside a cell.
void check_supported(const dolfinx::fem::FunctionSpace& V)
{
  if (!V.component().empty())
    throw CheckpointError("cannot checkpoint a subspace view: collapse it or "
                          "store the whole Function");
  const dolfinx::fem::ElementDofLayout& layout =
      V.dofmap()->element_dof_layout();
  const int tdim = V.mesh()->topology().dim();
  for (int d = 2; d < tdim; ++d)
    if (layout.num_entity_dofs(d) > 0)
      throw CheckpointError("cannot checkpoint element " +
                            V.element()->signature() +
                            ": it has dofs on faces (only vertex, single "
                            "edge and cell dofs are supported: P1, P2, DG, "
                            "mixed)");
  // One dof of a scalar element on an edge has no orientation to record;
  // several would need one.
  if (tdim > 1 && dofs_per_edge(layout) > 1)
    throw CheckpointError("cannot checkpoint element " +
                          V.element()->signature() +
                          ": it has several dofs per edge");
}

/// Collects the rows, one per entity: an entity met again through another
/// cell is skipped, and (owned_only) so is one whose dofs are ghosts here.
class RowCollector
{
public:
  RowCollector(const dolfinx::fem::DofMap& dofmap, bool owned_only)
      : _bs(dofmap.bs()), _owned_blocks(dofmap.index_map->size_local()),
        _owned_only(owned_only),
        _seen(dofmap.index_map->size_local() + dofmap.index_map->num_ghosts(),
              0)
  {
  }

  /// The row of the entity `key` whose dofs are `entity_dofs` of the
  /// cell's `cell_dofs`. Its dofs must be all owned or all ghosts here.
  void add(DofRows& rows, std::int64_t key,
           std::span<const std::int32_t> cell_dofs,
           const std::vector<int>& entity_dofs)
  {
    const std::int32_t first = cell_dofs[entity_dofs.front()];
    if (_seen[first] || (_owned_only && first >= _owned_blocks))
      return;
    _seen[first] = 1;
    rows.keys.push_back(key);
    for (int j : entity_dofs)
    {
      const std::int32_t block = cell_dofs[j];
      if ((block < _owned_blocks) != (first < _owned_blocks))
        throw CheckpointError("dofs of one entity have different owners");
      for (int k = 0; k < _bs; ++k)
        rows.positions.push_back(block * _bs + k);
    }
  }

private:
  int _bs;
  std::int32_t _owned_blocks;
  bool _owned_only;
  std::vector<char> _seen;
};
} // namespace

FunctionKeys function_keys(const dolfinx::fem::FunctionSpace& V,
                           bool owned_only)
{
  check_supported(V);
  const dolfinx::mesh::Mesh& mesh = *V.mesh();
  const dolfinx::fem::DofMap& dofmap = *V.dofmap();
  const dolfinx::fem::ElementDofLayout& layout = dofmap.element_dof_layout();
  const int tdim = mesh.topology().dim();
  const int bs = dofmap.bs();
  const int num_vertices =
      dolfinx::mesh::cell_num_entities(mesh.topology().cell_type(), 0);
  const std::vector<int> node_at = vertex_nodes(mesh, num_vertices);
  const auto& x_dofmap = mesh.geometry().dofmap();
  const std::vector<std::int64_t>& input_index =
      mesh.geometry().input_global_indices();
  const std::vector<std::int64_t>& original_cell =
      mesh.topology().original_cell_index;
  auto cell_map = mesh.topology().index_map(tdim);
  const std::int32_t num_cells =
      cell_map->size_local() + cell_map->num_ghosts();

  const std::int64_t num_nodes = mesh.geometry().index_map()->size_global();
  const dolfinx::graph::AdjacencyList<int> edge_vertices =
      dolfinx::mesh::get_entity_vertices(mesh.topology().cell_type(), 1);

  FunctionKeys keys;
  keys.vertices.width = layout.num_entity_dofs(0) * bs;
  keys.edges.width = tdim > 1 ? layout.num_entity_dofs(1) * bs : 0;
  keys.cells.width = layout.num_entity_dofs(tdim) * bs;
  RowCollector rows(dofmap, owned_only);
  for (std::int32_t c = 0; c < num_cells; ++c)
  {
    auto cell_dofs = dofmap.cell_dofs(c);
    auto nodes = x_dofmap.links(c);
    if (keys.vertices.width > 0)
      for (int v = 0; v < num_vertices; ++v)
        rows.add(keys.vertices, input_index[nodes[node_at[v]]], cell_dofs,
                 layout.entity_dofs(0, v));
    if (keys.edges.width > 0)
      for (int e = 0; e < edge_vertices.num_nodes(); ++e)
      {
        auto ends = edge_vertices.links(e);
        std::int64_t a = input_index[nodes[node_at[ends[0]]]];
        std::int64_t b = input_index[nodes[node_at[ends[1]]]];
        rows.add(keys.edges, std::min(a, b) * num_nodes + std::max(a, b),
                 cell_dofs, layout.entity_dofs(1, e));
      }
    // Ghost cells may lack an original index; their dofs are ghosts, filled
    // by a forward scatter after reading.
    if (keys.cells.width > 0 &&
        c < static_cast<std::int32_t>(original_cell.size()))
      rows.add(keys.cells, original_cell[c], cell_dofs,
               layout.entity_dofs(tdim, 0));
  }
  return keys;
}

MeshFingerprint mesh_fingerprint(const dolfinx::mesh::Mesh& mesh)
{
  const int tdim = mesh.topology().dim();
  auto cell_map = mesh.topology().index_map(tdim);
  const std::vector<std::int64_t>& input_index =
      mesh.geometry().input_global_indices();
  const std::vector<std::int64_t>& original_cell =
      mesh.topology().original_cell_index;
  const auto& x_dofmap = mesh.geometry().dofmap();
  if (original_cell.size() < static_cast<std::size_t>(cell_map->size_local()))
    throw CheckpointError("the mesh has no original cell indices");

  std::uint64_t local = 0;
  std::vector<std::int64_t> nodes;
  for (std::int32_t c = 0; c < cell_map->size_local(); ++c)
  {
    nodes.clear();
    for (std::int32_t n : x_dofmap.links(c))
      nodes.push_back(input_index[n]);
    std::sort(nodes.begin(), nodes.end());
    std::uint64_t h = 1469598103934665603ull;
    auto mix = [&h](std::uint64_t v)
    {
      for (int b = 0; b < 8; ++b)
      {
        h ^= (v >> (8 * b)) & 0xff;
        h *= 1099511628211ull;
      }
    };
    mix(original_cell[c]);
    for (std::int64_t n : nodes)
      mix(n);
    local += h;
  }
  MeshFingerprint f;
  MPI_Allreduce(&local, &f.hash, 1, MPI_UINT64_T, MPI_SUM, mesh.comm());
  f.nodes = mesh.geometry().index_map()->size_global();
  f.cells = cell_map->size_global();
  return f;
}
} // namespace anxfsi::checkpoint
