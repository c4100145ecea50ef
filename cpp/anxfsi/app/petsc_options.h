// Solver settings from the case file's [petsc.<prefix>] tables into the PETSc
// options database, where each solver reads them through its own prefix;
// options PETSc rejects or no solver reads are errors naming them.
#pragma once

#include "anxfsi/config/case_config.h"
#include <functional>
#include <string>
#include <vector>

namespace anxfsi::app
{
/// The options prefixes of the solvers a run of `c` creates: the fluid's,
/// the solid's and the mesh motion's, as its physics needs them.
std::vector<std::string> solver_prefixes(const config::Case& c);

/// Check that every option of c.petsc belongs to one of the run's solvers
/// (its full name -<prefix><key> starts with one of `prefixes`).
/// @throws config::ConfigError naming every option that does not
void check_petsc_prefixes(const config::Case& c,
                          const std::vector<std::string>& prefixes);

/// check_petsc_prefixes, then set `-<prefix><key> <value>` for every entry
/// of c.petsc. Collective (the options database is per process; every rank
/// sets the same).
/// @throws config::ConfigError naming the option PETSc refuses
void apply_petsc_options(const config::Case& c,
                         const std::vector<std::string>& prefixes);

/// Run `work` (create and run the solvers), turning PETSc's complaints
/// about the case's options into config errors that name them as
/// `[petsc.PREFIX] key`: options that no solver read once set up
/// (petsc::UnusedOptions), and a PETSc error while a solver applied
/// options the case set for it (petsc::Error::applies_options()).
void name_petsc_option_errors(const config::Case& c,
                              const std::function<void()>& work);
} // namespace anxfsi::app
