// Why a PETSc linear solve failed, in words a user can act on.
#pragma once

#include <petscksp.h>
#include <string>

namespace anxfsi::petsc
{
/// The reason of a failed KSPSolve by name and number
/// ("DIVERGED_ITS (reason -3)"); for a failed preconditioner also
/// its own reason and, for a MUMPS factorisation, INFOG(1) and INFOG(2)
/// with what the code means (workspace, memory, singular matrix).
/// Collective on the KSP: call it on every rank after the solve.
std::string solve_failure(KSP ksp);

/// What MUMPS's INFOG(1) error code means, with the option that helps
/// (for other codes: where to look it up).
std::string mumps_error_hint(PetscInt infog1);
} // namespace anxfsi::petsc
