// Checked PETSc calls: an error code becomes an exception naming the call,
// where it was made and PETSc's own message (as dolfinx::la::petsc::error),
// and the check that a solver's options were all read once it is set up.
#pragma once

#include "anxfsi/core/errors.h"
#include <mpi.h>
#include <petscsys.h>
#include <string>
#include <vector>

namespace anxfsi::petsc
{
/// A PETSc call returned an error code (exit code 1, unless the caller
/// blames the options it applied: see options_prefix()).
class Error : public std::runtime_error
{
public:
  Error(const std::string& what, int code, std::string function,
        std::string petsc_message, bool applies_options,
        std::string options_prefix);

  /// PETSc's error code.
  int code() const { return _code; }

  /// The PETSc function called, e.g. "KSPSetFromOptions".
  const std::string& function() const { return _function; }

  /// PETSc's message for the error, e.g. "Unable to find requested KSP
  /// type nonsense".
  const std::string& petsc_message() const { return _petsc_message; }

  /// True for a call that applies an object's options (*SetFromOptions,
  /// the first set-up of a solver, an option read by our own code).
  bool applies_options() const { return _applies_options; }

  /// The options prefix of that object, e.g. "fluid_".
  const std::string& options_prefix() const { return _options_prefix; }

private:
  int _code;
  bool _applies_options;
  std::string _function, _petsc_message, _options_prefix;
};

/// Options under a solver's prefix that nothing read once the solver was
/// set up: misspelt, or meant for another solver type (bad input).
class UnusedOptions : public InputError
{
public:
  UnusedOptions(const std::string& prefix, std::vector<std::string> names);

  /// The solver's options prefix.
  const std::string& prefix() const { return _prefix; }

  /// Full option names without the leading '-', e.g. "fluid_ksp_rtoll"
  /// (empty when only other ranks had some).
  const std::vector<std::string>& names() const { return _names; }

private:
  std::string _prefix;
  std::vector<std::string> _names;
};

/// Make PETSc return its error codes silently instead of printing a
/// traceback, remembering the message for the exception check() throws.
/// Call once, after PetscInitialize.
void use_exceptions_for_errors();

/// Throw Error if `code` is not 0.
/// @param[in] call the call as written, e.g. "KSPSetUp(_ksp)"
/// @param[in] file, line where it was made
void check(PetscErrorCode code, const char* call, const char* file, int line);

/// As check(), for a call that applies the options of an object
/// (PetscObject) whose options prefix the Error then carries.
void check_options(PetscErrorCode code, const char* call, PetscObject object,
                   const char* file, int line);

/// As check(), but print a warning instead of throwing (destructors).
void warn(PetscErrorCode code, const char* call, const char* file,
          int line) noexcept;

/// Throw UnusedOptions if any option under `prefix` (on any rank of
/// `comm`) has not been read, except those PETSc reads only when solving
/// (ksp_converged_reason, under any sub-prefix). Call once the solver of
/// that prefix and all its inner solvers are set up. Collective.
void check_options_used(MPI_Comm comm, const std::string& prefix);
} // namespace anxfsi::petsc

/// Check the error code of a PETSc call: ANXFSI_PETSC_CHECK(KSPSetUp(ksp)).
#define ANXFSI_PETSC_CHECK(call)                                               \
  ::anxfsi::petsc::check((call), #call, __FILE__, __LINE__)

/// Check a call that applies the options of `object` (a KSP, PC, ...).
#define ANXFSI_PETSC_CHECK_OPTIONS(call, object)                               \
  ::anxfsi::petsc::check_options((call), #call,                                \
                                 reinterpret_cast<PetscObject>(object),        \
                                 __FILE__, __LINE__)

/// Check a call where nothing may be thrown: a warning on stderr instead.
#define ANXFSI_PETSC_WARN(call)                                                \
  ::anxfsi::petsc::warn((call), #call, __FILE__, __LINE__)
