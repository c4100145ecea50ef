#include "anxfsi/fluid/schur_preconditioner.h"
#include <dolfinx/fem/assembler.h>
#include <dolfinx/fem/petsc.h>
#include <dolfinx/la/petsc.h>
#include <stdexcept>

namespace anxfsi::fluid
{
CahouetChabardPreconditioner::CahouetChabardPreconditioner(
    std::shared_ptr<const dolfinx::fem::FunctionSpace> Q,
    std::shared_ptr<const dolfinx::fem::Form<T>> laplacian,
    std::shared_ptr<const dolfinx::fem::Form<T>> weighted_mass,
    std::vector<std::shared_ptr<const dolfinx::fem::DirichletBC<T>>>
        traction_bcs,
    std::vector<std::int32_t> schur_to_q)
    : _Q(Q), _laplacian(laplacian), _weighted_mass(weighted_mass),
      _bcs(std::move(traction_bcs)), _schur_to_q(std::move(schur_to_q)),
      _mass(Q->dofmap()->index_map, 1)
{
  if (static_cast<std::int32_t>(_schur_to_q.size()) !=
      Q->dofmap()->index_map->size_local())
    throw std::runtime_error("CahouetChabardPreconditioner: the Schur block "
                             "must hold exactly the owned pressure dofs");
  _K = dolfinx::fem::petsc::create_matrix(*_laplacian, "aij");
  _xq = dolfinx::la::petsc::create_vector(*Q->dofmap()->index_map, 1);
  VecDuplicate(_xq, &_yq);
}

CahouetChabardPreconditioner::~CahouetChabardPreconditioner()
{
  if (_amg)
    PCDestroy(&_amg);
  if (_K)
    MatDestroy(&_K);
  for (Vec* v : {&_xq, &_yq})
    if (*v)
      VecDestroy(v);
}

void CahouetChabardPreconditioner::attach(PC pc)
{
  PCSetType(pc, PCSHELL);
  PCShellSetContext(pc, this);
  PCShellSetApply(pc, &CahouetChabardPreconditioner::apply);
  PCShellSetName(pc, "Cahouet-Chabard: rho bdf0 AMG(K_p)^-1 + lumped "
                     "(M_p / mu)^-1");
  if (!_amg)
  {
    // The Laplacian's AMG takes options under <Schur prefix>laplacian_.
    const char* prefix = nullptr;
    PCGetOptionsPrefix(pc, &prefix);
    PCCreate(PetscObjectComm(reinterpret_cast<PetscObject>(pc)), &_amg);
    PCSetOptionsPrefix(_amg, prefix);
    PCAppendOptionsPrefix(_amg, "laplacian_");
    PCSetType(_amg, PCHYPRE);
    PCSetFromOptions(_amg);
  }
}

void CahouetChabardPreconditioner::update(double reaction)
{
  _reaction = reaction;
  std::span<T> m = _mass.mutable_array();
  std::fill(m.begin(), m.end(), 0.0);
  dolfinx::fem::assemble_vector(m, *_weighted_mass);
  _mass.scatter_rev(std::plus<T>());
  if (reaction == 0)
    return; // steady: the mass term alone
  MatZeroEntries(_K);
  dolfinx::fem::assemble_matrix(
      dolfinx::la::petsc::Matrix::set_block_fn(_K, ADD_VALUES), *_laplacian,
      _bcs);
  MatAssemblyBegin(_K, MAT_FLUSH_ASSEMBLY);
  MatAssemblyEnd(_K, MAT_FLUSH_ASSEMBLY);
  dolfinx::fem::set_diagonal(
      dolfinx::la::petsc::Matrix::set_fn(_K, INSERT_VALUES), *_Q, _bcs);
  MatAssemblyBegin(_K, MAT_FINAL_ASSEMBLY);
  MatAssemblyEnd(_K, MAT_FINAL_ASSEMBLY);
  PCSetOperators(_amg, _K, _K);
  PCSetUp(_amg);
}

PetscErrorCode CahouetChabardPreconditioner::apply(PC pc, Vec x, Vec y)
{
  void* context = nullptr;
  PCShellGetContext(pc, &context);
  auto& self = *static_cast<CahouetChabardPreconditioner*>(context);
  const std::vector<std::int32_t>& q_of = self._schur_to_q;
  std::span<const T> m = self._mass.array();
  const PetscScalar* xs = nullptr;
  PetscScalar* ys = nullptr;
  VecGetArrayRead(x, &xs);
  VecGetArray(y, &ys);
  if (self._reaction != 0)
  {
    PetscScalar* xq = nullptr;
    VecGetArray(self._xq, &xq);
    for (std::size_t k = 0; k < q_of.size(); ++k)
      xq[q_of[k]] = xs[k];
    VecRestoreArray(self._xq, &xq);
    PCApply(self._amg, self._xq, self._yq);
    const PetscScalar* yq = nullptr;
    VecGetArrayRead(self._yq, &yq);
    for (std::size_t k = 0; k < q_of.size(); ++k)
      ys[k] = self._reaction * yq[q_of[k]];
    VecRestoreArrayRead(self._yq, &yq);
  }
  else
    std::fill_n(ys, q_of.size(), 0.0);
  for (std::size_t k = 0; k < q_of.size(); ++k)
    ys[k] += xs[k] / m[q_of[k]];
  VecRestoreArray(y, &ys);
  VecRestoreArrayRead(x, &xs);
  return 0;
}
} // namespace anxfsi::fluid
