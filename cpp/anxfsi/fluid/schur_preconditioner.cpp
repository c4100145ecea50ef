#include "anxfsi/fluid/schur_preconditioner.h"
#include "anxfsi/core/petsc_check.h"
#include <algorithm>
#include <array>
#include <dolfinx/fem/assembler.h>
#include <dolfinx/fem/petsc.h>
#include <dolfinx/la/petsc.h>
#include <dolfinx/mesh/Mesh.h>
#include <sstream>
#include <stdexcept>
#include <string>

namespace anxfsi::fluid
{
namespace
{
/// BoomerAMG for the 3-D pressure Laplacian: HMIS coarsening, ext+i
/// interpolation (at most 4 weights per row), one level of aggressive
/// coarsening and strong threshold 0.5, instead of hypre's Falgout and
/// classical interpolation at 0.25, whose denser coarse levels made its
/// V-cycle most of a Krylov iteration. R2 coarse, systole: 7 % more Krylov
/// iterations at 0.66x the cost each, the fluid 0.74x
/// (docs/results/fluid_speed, 2026-12-24 evening).
constexpr std::array<std::array<const char*, 2>, 5> laplacian_amg_defaults{{
    {"pc_hypre_boomeramg_coarsen_type", "HMIS"},
    {"pc_hypre_boomeramg_interp_type", "ext+i"},
    {"pc_hypre_boomeramg_P_max", "4"},
    {"pc_hypre_boomeramg_agg_nl", "1"},
    {"pc_hypre_boomeramg_strong_threshold", "0.5"},
}};

/// Whether the options database holds `name` ("-prefix_key"), without
/// marking it used: PetscOptionsHasName would, and the options check would
/// then miss a user's option that no solver reads (another pc_type).
bool option_is_set(const std::string& name)
{
  char* all = nullptr;
  ANXFSI_PETSC_CHECK(PetscOptionsGetAll(nullptr, &all));
  std::istringstream words(all ? all : "");
  ANXFSI_PETSC_CHECK(PetscFree(all));
  std::string word;
  while (words >> word)
    if (word == name)
      return true;
  return false;
}

/// `pc`'s options with laplacian_amg_defaults for those the user did not
/// set; the database is as before once they are read.
void set_from_options_with_amg_defaults(PC pc)
{
  const char* prefix = nullptr;
  ANXFSI_PETSC_CHECK(PCGetOptionsPrefix(pc, &prefix));
  std::vector<std::string> added;
  for (const auto& [key, value] : laplacian_amg_defaults)
  {
    const std::string name = std::string("-") + (prefix ? prefix : "") + key;
    if (option_is_set(name))
      continue;
    ANXFSI_PETSC_CHECK(PetscOptionsSetValue(nullptr, name.c_str(), value));
    added.push_back(name);
  }
  const PetscErrorCode error = PCSetFromOptions(pc);
  // Cleared even when unused (another pc_type): not the user's options.
  for (const std::string& name : added)
    ANXFSI_PETSC_CHECK(PetscOptionsClearValue(nullptr, name.c_str()));
  petsc::check_options(error, "PCSetFromOptions(pc)",
                       reinterpret_cast<PetscObject>(pc), __FILE__, __LINE__);
}
} // namespace

PressureSchurPreconditioner::PressureSchurPreconditioner(
    std::shared_ptr<const dolfinx::fem::FunctionSpace> Q,
    std::shared_ptr<const dolfinx::fem::Form<T>> laplacian,
    std::shared_ptr<const dolfinx::fem::Form<T>> viscous_mass,
    std::shared_ptr<const dolfinx::fem::Form<T>> convection,
    std::shared_ptr<const dolfinx::fem::Form<T>> mass,
    std::shared_ptr<dolfinx::fem::Constant<T>> inv_reaction,
    const std::shared_ptr<dolfinx::fem::Constant<T>>& weights,
    std::vector<std::shared_ptr<const dolfinx::fem::DirichletBC<T>>>
        traction_bcs,
    std::vector<std::int32_t> schur_to_q, Weights w)
    : _Q(std::move(Q)), _laplacian(std::move(laplacian)),
      _viscous_mass(std::move(viscous_mass)),
      _convection(std::move(convection)), _mass(std::move(mass)),
      _inv_reaction(std::move(inv_reaction)), _bcs(std::move(traction_bcs)),
      _schur_to_q(std::move(schur_to_q)), _weights(w),
      _m_viscous(_Q->dofmap()->index_map, 1), _m(_Q->dofmap()->index_map, 1)
{
  if (static_cast<std::int32_t>(_schur_to_q.size()) !=
      _Q->dofmap()->index_map->size_local())
    throw std::runtime_error("PressureSchurPreconditioner: the Schur block "
                             "must hold exactly the owned pressure dofs");
  weights->value = {w.pspg, w.lsic, w.convection};
  _K = dolfinx::fem::petsc::create_matrix(*_laplacian, "aij");
  if (w.convection != 0)
    _D = dolfinx::fem::petsc::create_matrix(*_convection, "aij");
  _xq = dolfinx::la::petsc::create_vector(*_Q->dofmap()->index_map, 1);
  ANXFSI_PETSC_CHECK(VecDuplicate(_xq, &_yq));
  ANXFSI_PETSC_CHECK(VecDuplicate(_xq, &_zq));
}

PressureSchurPreconditioner::~PressureSchurPreconditioner()
{
  if (_amg)
    ANXFSI_PETSC_WARN(PCDestroy(&_amg));
  for (Mat* A : {&_K, &_D})
    if (*A)
      ANXFSI_PETSC_WARN(MatDestroy(A));
  for (Vec* v : {&_xq, &_yq, &_zq})
    if (*v)
      ANXFSI_PETSC_WARN(VecDestroy(v));
}

void PressureSchurPreconditioner::attach(PC pc)
{
  ANXFSI_PETSC_CHECK(PCSetType(pc, PCSHELL));
  ANXFSI_PETSC_CHECK(PCShellSetContext(pc, this));
  ANXFSI_PETSC_CHECK(PCShellSetApply(pc, &PressureSchurPreconditioner::apply));
  ANXFSI_PETSC_CHECK(
      PCShellSetName(pc, "pressure Schur approximation: AMG(K_w)^-1 + lumped "
                         "M_v^-1 + lumped M^-1 D_w AMG(K_w)^-1"));
  if (!_amg)
  {
    // The Laplacian's AMG takes options under <Schur prefix>laplacian_.
    const char* prefix = nullptr;
    ANXFSI_PETSC_CHECK(PCGetOptionsPrefix(pc, &prefix));
    ANXFSI_PETSC_CHECK(
        PCCreate(PetscObjectComm(reinterpret_cast<PetscObject>(pc)), &_amg));
    ANXFSI_PETSC_CHECK(PCSetOptionsPrefix(_amg, prefix));
    ANXFSI_PETSC_CHECK(PCAppendOptionsPrefix(_amg, "laplacian_"));
    ANXFSI_PETSC_CHECK(PCSetType(_amg, PCHYPRE));
    set_from_options_with_amg_defaults(_amg);
  }
}

void PressureSchurPreconditioner::assemble(Mat A,
                                           const dolfinx::fem::Form<T>& form,
                                           bool with_bcs)
{
  ANXFSI_PETSC_CHECK(MatZeroEntries(A));
  dolfinx::fem::assemble_matrix(
      dolfinx::la::petsc::Matrix::set_block_fn(A, ADD_VALUES), form, {});
  ANXFSI_PETSC_CHECK(MatAssemblyBegin(A, MAT_FINAL_ASSEMBLY));
  ANXFSI_PETSC_CHECK(MatAssemblyEnd(A, MAT_FINAL_ASSEMBLY));
  if (!with_bcs)
    return;
  // Dirichlet rows and columns that keep the operator's own diagonal: a
  // unit diagonal would make those rows of the inverse off by the
  // operator's scale (units of m for K_p), a mode GMRES resolves slowly.
  std::vector<PetscInt> rows;
  auto map = _Q->dofmap()->index_map;
  for (const auto& bc : _bcs)
  {
    auto [dofs, owned] = bc->dof_indices();
    std::vector<std::int64_t> global(owned);
    map->local_to_global(dofs.first(owned), global);
    rows.insert(rows.end(), global.begin(), global.end());
  }
  Vec diagonal;
  ANXFSI_PETSC_CHECK(MatCreateVecs(A, &diagonal, nullptr));
  ANXFSI_PETSC_CHECK(MatGetDiagonal(A, diagonal));
  ANXFSI_PETSC_CHECK(
      MatZeroRowsColumns(A, rows.size(), rows.data(), 1.0, nullptr, nullptr));
  const PetscScalar* d = nullptr;
  ANXFSI_PETSC_CHECK(VecGetArrayRead(diagonal, &d));
  const std::int64_t first = map->local_range()[0];
  for (PetscInt r : rows)
    ANXFSI_PETSC_CHECK(MatSetValue(A, r, r, d[r - first], INSERT_VALUES));
  ANXFSI_PETSC_CHECK(VecRestoreArrayRead(diagonal, &d));
  ANXFSI_PETSC_CHECK(VecDestroy(&diagonal));
  ANXFSI_PETSC_CHECK(MatAssemblyBegin(A, MAT_FINAL_ASSEMBLY));
  ANXFSI_PETSC_CHECK(MatAssemblyEnd(A, MAT_FINAL_ASSEMBLY));
}

void PressureSchurPreconditioner::assemble_lumped(
    dolfinx::la::Vector<T>& m, const dolfinx::fem::Form<T>& form)
{
  std::span<T> values = m.mutable_array();
  std::fill(values.begin(), values.end(), 0.0);
  dolfinx::fem::assemble_vector(values, form);
  m.scatter_rev(std::plus<T>());
}

bool PressureSchurPreconditioner::update(double reaction)
{
  _inv_reaction->value[0] = reaction > 0 ? 1.0 / reaction : 0.0;
  _use_laplacian = reaction > 0 || _weights.pspg != 0;
  assemble_lumped(_m_viscous, *_viscous_mass);
  if (!_use_laplacian)
    return false; // steady Cahouet-Chabard: the viscous mass alone
  if (_D)
  {
    assemble_lumped(_m, *_mass);
    assemble(_D, *_convection, true);
  }
  // K_w = (1/(rho bdf0)) K_p on the current mesh (c_pspg = 0): the AMG
  // set-up, the dearest part of this preconditioner, only when dt or the
  // geometry moved (every coupling sub-iteration in FSI).
  std::span<const double> x = _Q->mesh()->geometry().x();
  const bool same_local =
      _reuse_laplacian && _weights.pspg == 0 && reaction == _built_reaction &&
      std::equal(x.begin(), x.end(), _built_geometry.begin(),
                 _built_geometry.end());
  int same = same_local ? 1 : 0;
  MPI_Allreduce(MPI_IN_PLACE, &same, 1, MPI_INT, MPI_MIN, _Q->mesh()->comm());
  if (same)
    return false;
  assemble(_K, *_laplacian, true);
  ANXFSI_PETSC_CHECK(PCSetOperators(_amg, _K, _K));
  ANXFSI_PETSC_CHECK(PCSetUp(_amg));
  _built_reaction = reaction;
  _built_geometry.assign(x.begin(), x.end());
  return true;
}

// A PETSc callback: errors go back to PETSc as codes (PetscCall), never as
// exceptions through its C frames.
PetscErrorCode PressureSchurPreconditioner::apply(PC pc, Vec x, Vec y)
{
  PetscFunctionBeginUser;
  void* context = nullptr;
  PetscCall(PCShellGetContext(pc, &context));
  auto& self = *static_cast<PressureSchurPreconditioner*>(context);
  const std::vector<std::int32_t>& q_of = self._schur_to_q;
  std::span<const T> m_v = self._m_viscous.array(), m = self._m.array();
  const PetscScalar* xs = nullptr;
  PetscScalar* ys = nullptr;
  PetscCall(VecGetArrayRead(x, &xs));
  PetscCall(VecGetArray(y, &ys));
  for (std::size_t k = 0; k < q_of.size(); ++k)
    ys[k] = xs[k] / m_v[q_of[k]];
  if (self._use_laplacian)
  {
    // z = AMG(K_w)^-1 x, in the pressure space's ordering.
    PetscScalar* xq = nullptr;
    PetscCall(VecGetArray(self._xq, &xq));
    for (std::size_t k = 0; k < q_of.size(); ++k)
      xq[q_of[k]] = xs[k];
    PetscCall(VecRestoreArray(self._xq, &xq));
    PetscCall(PCApply(self._amg, self._xq, self._zq));
    if (self._D)
      PetscCall(MatMult(self._D, self._zq, self._yq)); // D_w z
    const PetscScalar *zq = nullptr, *yq = nullptr;
    PetscCall(VecGetArrayRead(self._zq, &zq));
    if (self._D)
      PetscCall(VecGetArrayRead(self._yq, &yq));
    for (std::size_t k = 0; k < q_of.size(); ++k)
    {
      const std::int32_t i = q_of[k];
      ys[k] += zq[i] + (yq ? yq[i] / m[i] : 0.0);
    }
    PetscCall(VecRestoreArrayRead(self._zq, &zq));
    if (yq)
      PetscCall(VecRestoreArrayRead(self._yq, &yq));
  }
  PetscCall(VecRestoreArray(y, &ys));
  PetscCall(VecRestoreArrayRead(x, &xs));
  PetscFunctionReturn(0);
}
} // namespace anxfsi::fluid
