// Solver settings from the case file's [petsc.<prefix>] tables into the PETSc
// options database, where each solver reads them through its own prefix.
#pragma once

#include "anxfsi/config/case_config.h"

namespace anxfsi::app
{
/// Set `-<prefix><key> <value>` for every entry of c.petsc. Collective
/// (the options database is per process; every rank sets the same).
/// @throws std::runtime_error naming the option PETSc refuses
void apply_petsc_options(const config::Case& c);
} // namespace anxfsi::app
