// From nodal forces at the vertices of Γ_FSI (the P1 fluid's consistent
// interface forces) to the load vector of a quadratic wall.
#pragma once

#include <dolfinx/fem/Form.h>
#include <dolfinx/fem/Function.h>
#include <dolfinx/fem/FunctionSpace.h>
#include <dolfinx/la/Vector.h>
#include <dolfinx/mesh/MeshTags.h>
#include <memory>
#include <petscsystypes.h>

namespace anxfsi::solid
{
/// Transfer of vertex forces f_i on Γ_FSI to a P2 displacement space
/// through the traction they represent (forms/_wall_model.py,
/// interface_load_forms): t_i = f_i / m_i with the lumped P1 area
/// m_i = \int_Γ phi_i dA of the reference interface, then
/// b_j = \int_Γ t_h . psi_j dA. The total force is conserved exactly
/// (sum_j b_j = sum_i f_i), and a smooth traction t gives the load of t to
/// the order of the lumped recovery.
class InterfaceLoadTransfer
{
public:
  using T = PetscScalar;
  using Function = dolfinx::fem::Function<T>;

  /// @param[in] vertex_space P1 vector space of the vertex forces
  /// @param[in] load_space P2 vector space of the load (same mesh)
  /// @param[in] facet_tags the mesh's facet tags (Γ_FSI = tags::fsi)
  /// Collective.
  InterfaceLoadTransfer(
      const std::shared_ptr<const dolfinx::fem::FunctionSpace>& vertex_space,
      const std::shared_ptr<const dolfinx::fem::FunctionSpace>& load_space,
      const dolfinx::mesh::MeshTags<std::int32_t>& facet_tags);

  /// load = the P2 load of `vertex_force` (read at owned dofs only).
  /// Afterwards the owned entries of `load` hold the assembled load and
  /// the ghosts hold zero contributions (add owned entries only).
  /// Collective.
  void apply(const Function& vertex_force, Function& load);

private:
  std::shared_ptr<Function> _traction; ///< t_h, P1 vector
  std::vector<T> _lumped_area;         ///< m_i per P1 dof entry
  std::shared_ptr<dolfinx::fem::Form<T>> _load_form;
};
} // namespace anxfsi::solid
