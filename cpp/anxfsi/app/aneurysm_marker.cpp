// aneurysm_marker: the aneurysm wall's nodes as a P1 field.
#include "anxfsi/app/aneurysm_marker.h"
#include "anxfsi/core/mpi.h"
#include <algorithm>
#include <basix/finite-element.h>
#include <dolfinx/fem/FunctionSpace.h>
#include <dolfinx/fem/utils.h>

namespace anxfsi::app
{
std::shared_ptr<const dolfinx::fem::Function<double>>
aneurysm_marker(const Domain& domain, std::ostream& out)
{
  const std::vector<std::int64_t>& wall = domain.aneurysm_wall_nodes;
  if (!domain.fluid || wall.empty())
    return nullptr;
  const auto& mesh = domain.fluid->mesh;
  auto space = std::make_shared<dolfinx::fem::FunctionSpace>(
      dolfinx::fem::create_functionspace(
          mesh,
          basix::create_element(basix::element::family::P,
                                basix::cell::type::tetrahedron, 1,
                                basix::element::lagrange_variant::unset, false),
          1));
  auto marker = std::make_shared<dolfinx::fem::Function<double>>(space);
  marker->name = "aneurysm";
  // P1 on the P1 geometry: a cell's geometry nodes and dofs come in the
  // same (vertex) order. Every rank decides its own and ghost nodes from
  // the same global list, so no exchange is needed.
  const auto& x_dofmap = mesh->geometry().dofmap();
  const std::vector<std::int64_t>& input =
      mesh->geometry().input_global_indices();
  std::span<double> values = marker->x()->mutable_array();
  for (std::int32_t c = 0; c < x_dofmap.num_nodes(); ++c)
  {
    auto nodes = x_dofmap.links(c);
    auto dofs = space->dofmap()->cell_dofs(c);
    for (std::size_t i = 0; i < dofs.size(); ++i)
      if (std::binary_search(wall.begin(), wall.end(), input[nodes[i]]))
        values[dofs[i]] = 1.0;
  }
  if (mpi_rank(mesh->comm()) == 0)
    out << "aneurysm region: " << domain.aneurysm_wall_facets
        << " lumen facets of the `aneurysm` wall, " << wall.size()
        << " wall nodes: the field `aneurysm` (1 there; at t = 0) of "
           "wall.xdmf and fluid.xdmf\n";
  return marker;
}
} // namespace anxfsi::app
