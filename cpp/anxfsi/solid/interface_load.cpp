// The vertex-force to P2-load transfer (forms/wall_interface_load.py).
#include "anxfsi/solid/interface_load.h"
#include "wall_interface_load.h"
#include <algorithm>
#include <dolfinx/fem/assembler.h>
#include <dolfinx/fem/utils.h>
#include <stdexcept>

namespace anxfsi::solid
{
namespace fem = dolfinx::fem;

InterfaceLoadTransfer::InterfaceLoadTransfer(
    const std::shared_ptr<const fem::FunctionSpace>& vertex_space,
    const std::shared_ptr<const fem::FunctionSpace>& load_space,
    const dolfinx::mesh::MeshTags<std::int32_t>& facet_tags)
{
  if (vertex_space->dofmap()->index_map_bs() != 3 ||
      load_space->dofmap()->index_map_bs() != 3)
    throw std::runtime_error(
        "InterfaceLoadTransfer: needs vector spaces of block size 3");
  const std::map<fem::IntegralType, const dolfinx::mesh::MeshTags<int>*>
      subdomains{{fem::IntegralType::exterior_facet, &facet_tags}};
  using Coefficients =
      std::map<std::string, std::shared_ptr<const fem::Function<T>>>;
  using Constants =
      std::map<std::string, std::shared_ptr<const fem::Constant<T>>>;
  _traction = std::make_shared<Function>(vertex_space);
  _load_form = std::make_shared<fem::Form<T>>(fem::create_form<T>(
      *form_wall_interface_load_interface_load, {load_space},
      Coefficients{{"vertex_traction", _traction}}, Constants{}, subdomains));
  // The lumped area of the reference interface, once: owned entries after
  // the reverse scatter, then shared with the ghosts.
  auto area_form =
      fem::create_form<T>(*form_wall_interface_load_lumped_area, {vertex_space},
                          Coefficients{}, Constants{}, subdomains);
  dolfinx::la::Vector<T> area(vertex_space->dofmap()->index_map, 3);
  fem::assemble_vector<T>(area.mutable_array(), area_form);
  area.scatter_rev(std::plus<T>());
  area.scatter_fwd();
  std::span<const T> m = area.array();
  _lumped_area.assign(m.begin(), m.end());
}

void InterfaceLoadTransfer::apply(const Function& vertex_force, Function& load)
{
  std::span<const T> f = vertex_force.x()->array();
  std::span<T> t = _traction->x()->mutable_array();
  const std::int32_t num_owned =
      _traction->function_space()->dofmap()->index_map->size_local() * 3;
  // Vertices off Γ_FSI (m = 0) carry no interface force.
  for (std::int32_t i = 0; i < num_owned; ++i)
    t[i] = _lumped_area[i] > 0 ? f[i] / _lumped_area[i] : 0.0;
  _traction->x()->scatter_fwd();

  std::span<T> b = load.x()->mutable_array();
  std::fill(b.begin(), b.end(), 0.0);
  fem::assemble_vector<T>(b, *_load_form);
  load.x()->scatter_rev(std::plus<T>());
}
} // namespace anxfsi::solid
