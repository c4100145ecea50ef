// Splitting a combined fluid+solid mesh into the interface-first pair.
#include "anxfsi/core/tet_mesh.h"
#include "anxfsi/core/tags.h"
#include <algorithm>
#include <stdexcept>
#include <string>

namespace anxfsi
{
namespace
{
/// Copy the cells selected by `keep` into `part`, renumbering nodes with
/// `new_index` (which must already hold the interface nodes first).
void extract(const TetMesh& whole, bool (*keep)(std::int32_t),
             std::vector<std::int64_t>& new_index, std::int64_t& next,
             TetMesh& part)
{
  for (std::int64_t c = 0; c < whole.num_cells(); ++c)
  {
    if (!keep(whole.cell_tags[c]))
      continue;
    for (int v = 0; v < 4; ++v)
    {
      std::int64_t node = whole.cells[4 * c + v];
      if (new_index[node] < 0)
        new_index[node] = next++;
      part.cells.push_back(new_index[node]);
    }
    part.cell_tags.push_back(whole.cell_tags[c]);
  }
  part.x.resize(3 * next);
  for (std::int64_t n = 0; n < whole.num_nodes(); ++n)
    if (new_index[n] >= 0)
      std::copy_n(whole.x.begin() + 3 * n, 3,
                  part.x.begin() + 3 * new_index[n]);
}

void add_facets(const TetMesh& whole, bool (*belongs)(std::int32_t),
                const std::vector<std::int64_t>& new_index, TetMesh& part,
                const char* part_name)
{
  for (std::int64_t f = 0; f < whole.num_facets(); ++f)
  {
    std::int32_t tag = whole.facet_tags[f];
    if (!belongs(tag))
      continue;
    for (int v = 0; v < 3; ++v)
    {
      std::int64_t node = new_index[whole.facets[3 * f + v]];
      if (node < 0)
      {
        throw std::runtime_error(
            "facet " + std::to_string(f) + " tagged '" + tags::facet_name(tag) +
            "' has a node that no " + part_name + " cell uses");
      }
      part.facets.push_back(node);
    }
    part.facet_tags.push_back(tag);
  }
}

bool is_solid_cell(std::int32_t tag) { return !tags::is_fluid_cell(tag); }
} // namespace

DomainMeshes split_fluid_solid(const TetMesh& whole)
{
  const std::int64_t num_nodes = whole.num_nodes();
  if (whole.cell_tags.size() != static_cast<std::size_t>(whole.num_cells()) ||
      whole.facet_tags.size() != static_cast<std::size_t>(whole.num_facets()))
  {
    throw std::runtime_error("mesh has a tag count that differs from its "
                             "cell or facet count");
  }
  for (std::int64_t node : whole.cells)
    if (node < 0 || node >= num_nodes)
      throw std::runtime_error("mesh cell refers to node " +
                               std::to_string(node) + " of " +
                               std::to_string(num_nodes));

  const bool has_solid = std::any_of(whole.cell_tags.begin(),
                                     whole.cell_tags.end(), is_solid_cell);

  // Interface nodes first, numbered in order of first appearance on the
  // Γ_FSI facets, identically in both parts.
  DomainMeshes domain;
  std::vector<std::int64_t> fluid_index(num_nodes, -1);
  std::int64_t num_interface = 0;
  if (has_solid)
  {
    for (std::int64_t f = 0; f < whole.num_facets(); ++f)
      if (whole.facet_tags[f] == tags::fsi)
        for (int v = 0; v < 3; ++v)
        {
          std::int64_t node = whole.facets[3 * f + v];
          if (fluid_index[node] < 0)
            fluid_index[node] = num_interface++;
        }
    if (num_interface == 0)
      throw std::runtime_error("mesh has solid cells but no 'fsi' facets");
  }
  std::vector<std::int64_t> solid_index = fluid_index;
  domain.num_interface_nodes = num_interface;

  std::int64_t next = num_interface;
  extract(whole, tags::is_fluid_cell, fluid_index, next, domain.fluid);
  add_facets(whole, tags::is_fluid_facet, fluid_index, domain.fluid, "fluid");
  if (has_solid)
  {
    next = num_interface;
    extract(whole, is_solid_cell, solid_index, next, domain.solid);
    add_facets(whole, tags::is_solid_facet, solid_index, domain.solid, "solid");
  }
  return domain;
}
} // namespace anxfsi
