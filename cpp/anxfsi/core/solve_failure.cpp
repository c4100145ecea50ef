// Why a PETSc linear solve failed: the reasons of the KSP, its PC and MUMPS.
#include "anxfsi/core/solve_failure.h"
#include "anxfsi/core/petsc_check.h"
#include <cstring>
#include <petscmat.h>

namespace anxfsi::petsc
{
std::string mumps_error_hint(PetscInt infog1)
{
  switch (infog1)
  {
  case -8:
  case -9:
  case -11:
  case -12:
  case -14:
  case -15:
  case -17:
  case -20:
    return "MUMPS's workspace was too small: raise mat_mumps_icntl_14 (extra "
           "workspace in percent, PETSc's default 20) under the solver's "
           "[petsc.PREFIX]";
  case -10:
    return "the matrix is numerically singular (a part of the domain held by "
           "no boundary condition?)";
  case -13:
    return "a memory allocation failed: the machine is out of memory (use "
           "more ranks or nodes)";
  case -19:
    return "the memory limit mat_mumps_icntl_23 (MB per rank) is too small";
  default:
    return "see INFOG(1) in the MUMPS users' guide";
  }
}

std::string solve_failure(KSP ksp)
{
  KSPConvergedReason reason;
  ANXFSI_PETSC_CHECK(KSPGetConvergedReason(ksp, &reason));
  std::string what = std::string(KSPConvergedReasons[reason]) + " (reason " +
                     std::to_string(static_cast<int>(reason)) + ")";
  if (reason != KSP_DIVERGED_PC_FAILED)
    return what;

  PC pc;
  ANXFSI_PETSC_CHECK(KSPGetPC(ksp, &pc));
  PCFailedReason pc_reason; // reduced over the ranks by KSPSolve
  ANXFSI_PETSC_CHECK(PCGetFailedReason(pc, &pc_reason));
  what += ": preconditioner " + std::string(PCFailedReasons[pc_reason]);

  PetscBool factor = PETSC_FALSE;
  ANXFSI_PETSC_CHECK(PetscObjectTypeCompareAny(
      reinterpret_cast<PetscObject>(pc), &factor, PCLU, PCCHOLESKY, ""));
  if (!factor)
    return what;
  MatSolverType type = nullptr;
  ANXFSI_PETSC_CHECK(PCFactorGetMatSolverType(pc, &type));
  if (!type || std::strcmp(type, MATSOLVERMUMPS) != 0)
    return what;
  Mat F;
  ANXFSI_PETSC_CHECK(PCFactorGetMatrix(pc, &F));
  PetscInt infog1 = 0, infog2 = 0; // the same on every rank
  ANXFSI_PETSC_CHECK(MatMumpsGetInfog(F, 1, &infog1));
  ANXFSI_PETSC_CHECK(MatMumpsGetInfog(F, 2, &infog2));
  return what + "; MUMPS INFOG(1) = " + std::to_string(infog1) +
         ", INFOG(2) = " + std::to_string(infog2) + ": " +
         mumps_error_hint(infog1);
}
} // namespace anxfsi::petsc
