// The section Poisson problem of an inlet (forms/inlet_section.py) and the
// Dirichlet data made from its solution.
#include "anxfsi/fluid/section_poisson_inlet.h"
#include "anxfsi/core/petsc_check.h"
#include "anxfsi/core/solve_failure.h"
#include <algorithm>
#include <cassert>
#include <dolfinx/common/IndexMap.h>
#include <dolfinx/fem/DirichletBC.h>
#include <dolfinx/fem/FunctionSpace.h>
#include <dolfinx/fem/assembler.h>
#include <dolfinx/fem/petsc.h>
#include <dolfinx/fem/utils.h>
#include <dolfinx/la/petsc.h>
#include <dolfinx/mesh/Mesh.h>
#include <dolfinx/mesh/utils.h>
#include <inlet_section.h>
#include <iterator>
#include <stdexcept>
#include <string>

namespace anxfsi::fluid
{
namespace
{
using T = PetscScalar;
namespace fem = dolfinx::fem;

/// Every dof of S except the section's interior ones: the section's rim
/// (its dofs on any other exterior facet) and all dofs off the section.
std::vector<std::int32_t>
fixed_dofs(const fem::FunctionSpace& S,
           const dolfinx::mesh::MeshTags<std::int32_t>& facets,
           std::int32_t tag)
{
  const dolfinx::mesh::Mesh& mesh = *S.mesh();
  const int fdim = mesh.topology().dim() - 1;
  std::vector<std::int32_t> section = facets.find(tag);
  std::vector<std::int32_t> others;
  {
    std::vector<std::int32_t> exterior =
        dolfinx::mesh::exterior_facet_indices(mesh.topology());
    std::sort(section.begin(), section.end());
    std::set_difference(exterior.begin(), exterior.end(), section.begin(),
                        section.end(), std::back_inserter(others));
  }
  std::vector<std::int32_t> on_section =
      fem::locate_dofs_topological(S, fdim, section);
  std::vector<std::int32_t> rim = fem::locate_dofs_topological(S, fdim, others);
  std::sort(on_section.begin(), on_section.end());
  std::sort(rim.begin(), rim.end());
  std::vector<char> free(S.dofmap()->index_map->size_local() +
                             S.dofmap()->index_map->num_ghosts(),
                         0);
  for (std::int32_t d : on_section)
    free[d] = 1;
  for (std::int32_t d : rim)
    free[d] = 0;
  std::vector<std::int32_t> fixed;
  for (std::size_t d = 0; d < free.size(); ++d)
    if (!free[d])
      fixed.push_back(static_cast<std::int32_t>(d));
  return fixed;
}

/// Solve A phi = b by CG (options prefix inlet_section_).
int solve(MPI_Comm comm, Mat A, Vec b, Vec phi)
{
  KSP ksp = nullptr;
  ANXFSI_PETSC_CHECK(KSPCreate(comm, &ksp));
  ANXFSI_PETSC_CHECK(KSPSetOptionsPrefix(ksp, "inlet_section_"));
  ANXFSI_PETSC_CHECK(KSPSetType(ksp, KSPCG));
  PC pc = nullptr;
  ANXFSI_PETSC_CHECK(KSPGetPC(ksp, &pc));
  ANXFSI_PETSC_CHECK(PCSetType(pc, PCJACOBI));
  // A tight tolerance: the profile is Dirichlet data that every later step
  // reuses, and serial and parallel runs should see the same one.
  ANXFSI_PETSC_CHECK(
      KSPSetTolerances(ksp, 1e-13, 1e-300, PETSC_DEFAULT, 10000));
  ANXFSI_PETSC_CHECK(KSPSetOperators(ksp, A, A));
  ANXFSI_PETSC_CHECK_OPTIONS(KSPSetFromOptions(ksp), ksp);
  ANXFSI_PETSC_CHECK(KSPSolve(ksp, b, phi));
  KSPConvergedReason reason;
  ANXFSI_PETSC_CHECK(KSPGetConvergedReason(ksp, &reason));
  PetscInt iterations = 0;
  ANXFSI_PETSC_CHECK(KSPGetIterationNumber(ksp, &iterations));
  if (reason < 0)
  {
    const std::string why = petsc::solve_failure(ksp);
    ANXFSI_PETSC_WARN(KSPDestroy(&ksp));
    throw std::runtime_error("inlet section profile: the Poisson solve "
                             "failed: " +
                             why);
  }
  ANXFSI_PETSC_CHECK(KSPDestroy(&ksp));
  return static_cast<int>(iterations);
}
} // namespace

SectionPoissonInlet::SectionPoissonInlet(
    const fem::FunctionSpace& V,
    const dolfinx::mesh::MeshTags<std::int32_t>& facets, std::int32_t tag,
    int degree)
    : _disc(measure_facet_disc(facets, tag))
{
  if (V.dofmap()->bs() != 3 || (degree != 1 && degree != 2))
    throw std::runtime_error("SectionPoissonInlet: V must be a P1 or P2 "
                             "vector space of block size 3");
  auto mesh = std::const_pointer_cast<dolfinx::mesh::Mesh>(V.mesh());
  auto S = std::make_shared<fem::FunctionSpace>(fem::create_functionspace(
      degree == 1 ? functionspace_form_inlet_section_a1
                  : functionspace_form_inlet_section_a2,
      "v_0", mesh));
  auto make =
      [&](const ufcx_form& form,
          const std::vector<std::shared_ptr<const fem::FunctionSpace>>& spaces)
  {
    return std::make_shared<fem::Form<T>>(fem::create_form<T>(
        form, spaces,
        std::map<std::string, std::shared_ptr<const fem::Function<T>>>{},
        std::map<std::string, std::shared_ptr<const fem::Constant<T>>>{},
        {{fem::IntegralType::exterior_facet, &facets}}, mesh));
  };
  auto a = make(degree == 1 ? *form_inlet_section_a1 : *form_inlet_section_a2,
                {S, S});
  auto L =
      make(degree == 1 ? *form_inlet_section_L1 : *form_inlet_section_L2, {S});
  auto zero = std::make_shared<fem::Function<T>>(S);
  auto bc = std::make_shared<const fem::DirichletBC<T>>(
      std::shared_ptr<const fem::Function<T>>(zero),
      fixed_dofs(*S, facets, tag));
  const std::vector<std::shared_ptr<const fem::DirichletBC<T>>> bcs{bc};

  Mat A = fem::petsc::create_matrix(*a);
  ANXFSI_PETSC_CHECK(MatZeroEntries(A));
  fem::assemble_matrix(dolfinx::la::petsc::Matrix::set_block_fn(A, ADD_VALUES),
                       *a, bcs);
  ANXFSI_PETSC_CHECK(MatAssemblyBegin(A, MAT_FLUSH_ASSEMBLY));
  ANXFSI_PETSC_CHECK(MatAssemblyEnd(A, MAT_FLUSH_ASSEMBLY));
  fem::set_diagonal<T>(dolfinx::la::petsc::Matrix::set_fn(A, INSERT_VALUES), *S,
                       bcs);
  ANXFSI_PETSC_CHECK(MatAssemblyBegin(A, MAT_FINAL_ASSEMBLY));
  ANXFSI_PETSC_CHECK(MatAssemblyEnd(A, MAT_FINAL_ASSEMBLY));

  dolfinx::la::Vector<T> b(S->dofmap()->index_map, 1);
  fem::assemble_vector<T>(b.mutable_array(), *L);
  b.scatter_rev(std::plus<T>());
  fem::set_bc<T>(b.mutable_array(), bcs); // zero: no lifting needed
  fem::Function<T> phi(S);
  Vec b_petsc = dolfinx::la::petsc::create_vector_wrap(b);
  Vec phi_petsc = dolfinx::la::petsc::create_vector_wrap(*phi.x());
  _iterations = solve(mesh->comm(), A, b_petsc, phi_petsc);
  // b . phi = ∫ phi over the section (phi and the fixed rows of b are 0).
  PetscScalar flux = 0;
  ANXFSI_PETSC_CHECK(VecDot(b_petsc, phi_petsc, &flux));
  ANXFSI_PETSC_WARN(VecDestroy(&b_petsc));
  ANXFSI_PETSC_WARN(VecDestroy(&phi_petsc));
  ANXFSI_PETSC_WARN(MatDestroy(&A));
  phi.x()->scatter_fwd();

  // S and V share their element's node layout: map cell by cell.
  std::span<const T> shape = phi.x()->array();
  const auto& cells = *mesh->topology().index_map(mesh->topology().dim());
  const std::int32_t num_cells = cells.size_local() + cells.num_ghosts();
  _unit.assign(3 * (V.dofmap()->index_map->size_local() +
                    V.dofmap()->index_map->num_ghosts()),
               0.0);
  for (std::int32_t c = 0; c < num_cells; ++c)
  {
    auto s_dofs = S->dofmap()->cell_dofs(c);
    auto v_dofs = V.dofmap()->cell_dofs(c);
    assert(s_dofs.size() == v_dofs.size());
    for (std::size_t i = 0; i < s_dofs.size(); ++i)
      for (int k = 0; k < 3; ++k)
        _unit[3 * v_dofs[i] + k] = -shape[s_dofs[i]] / flux * _disc.normal[k];
  }
}

void SectionPoissonInlet::fill(double flow_rate,
                               fem::Function<PetscScalar>& g) const
{
  std::span<PetscScalar> values = g.x()->mutable_array();
  assert(values.size() == _unit.size());
  for (std::size_t i = 0; i < values.size(); ++i)
    values[i] = flow_rate * _unit[i];
}
} // namespace anxfsi::fluid
