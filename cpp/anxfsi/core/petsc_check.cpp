// PETSc error codes into exceptions; options nobody read.
#include "anxfsi/core/petsc_check.h"
#include <algorithm>
#include <cctype>
#include <iostream>

namespace anxfsi::petsc
{
namespace
{
/// The first report of the latest PETSc error (PETSc calls the handler
/// again at every level the code passes on its way up, as REPEAT).
struct RecordedError
{
  bool set = false;
  PetscErrorCode code = 0;
  int line = 0;
  std::string message, function, file;
};

RecordedError& recorded()
{
  static RecordedError error;
  return error;
}

PetscErrorCode record_error(MPI_Comm, int line, const char* function,
                            const char* file, PetscErrorCode code,
                            PetscErrorType type, const char* message, void*)
{
  if (type != PETSC_ERROR_REPEAT)
  {
    try
    {
      RecordedError& r = recorded();
      r = {true,
           code,
           line,
           message ? message : "",
           function ? function : "",
           file ? file : ""};
    }
    catch (...)
    {
      // Out of memory: the exception will carry less detail.
    }
  }
  return code; // passed up to the caller, whose check throws
}

std::string trimmed(std::string s)
{
  const auto space = [](unsigned char c) { return std::isspace(c); };
  s.erase(std::find_if_not(s.rbegin(), s.rend(), space).base(), s.end());
  s.erase(s.begin(), std::find_if_not(s.begin(), s.end(), space));
  return s;
}

/// "KSPSetType" from "KSPSetType(_ksp, KSPCG)".
std::string function_of(const char* call)
{
  const std::string s(call);
  return trimmed(s.substr(0, s.find('(')));
}

/// A source path from `marker` on ("anxfsi/fluid/x.cpp", "src/ksp/...").
std::string short_path(const std::string& file, const std::string& marker)
{
  const std::size_t k = file.rfind(marker);
  return k == std::string::npos ? file : file.substr(k + 1);
}

Error make_error(PetscErrorCode code, const char* call, const char* file,
                 int line, bool applies_options = false,
                 std::string options_prefix = "")
{
  const char* text = nullptr;
  char* specific = nullptr;
  if (PetscErrorMessage(code, &text, &specific) != 0)
    text = specific = nullptr; // report without them
  RecordedError r = recorded();
  recorded() = {};
  const bool ours = r.set && r.code == code;
  std::string message = trimmed(ours ? r.message : (specific ? specific : ""));
  const std::string function = function_of(call);
  std::string what = function + " failed (" + short_path(file, "/anxfsi/") +
                     ":" + std::to_string(line) + "): ";
  if (!message.empty())
    what += message + " ";
  what += "(PETSc error " + std::to_string(code);
  if (text)
    what += ": " + trimmed(text);
  if (ours && !r.function.empty())
    what += "; raised in " + r.function + " at " + short_path(r.file, "/src/") +
            ":" + std::to_string(r.line);
  what += ")";
  return Error(what, code, function, message, applies_options,
               std::move(options_prefix));
}

bool starts_with_nocase(const std::string& s, const std::string& prefix)
{
  return s.size() >= prefix.size() &&
         std::equal(prefix.begin(), prefix.end(), s.begin(),
                    [](char a, char b)
                    { return std::tolower(a) == std::tolower(b); });
}

/// Options that PETSc reads in KSPSolve, not when the solver is set up.
bool read_when_solving(const std::string& name)
{
  for (const std::string option : {"ksp_converged_reason"})
    if (name.size() >= option.size() &&
        starts_with_nocase(name.substr(name.size() - option.size()), option) &&
        (name.size() == option.size() ||
         name[name.size() - option.size() - 1] == '_'))
      return true;
  return false;
}

std::string unused_message(const std::string& prefix,
                           const std::vector<std::string>& names)
{
  if (names.empty())
    return "another rank has PETSc options under prefix " + prefix +
           " that no solver reads";
  std::string list;
  for (const std::string& n : names)
    list += (list.empty() ? "-" : ", -") + n;
  return "PETSc options under prefix " + prefix +
         " that no solver reads: " + list;
}
} // namespace

Error::Error(const std::string& what, int code, std::string function,
             std::string petsc_message, bool applies_options,
             std::string options_prefix)
    : std::runtime_error(what), _code(code), _applies_options(applies_options),
      _function(std::move(function)), _petsc_message(std::move(petsc_message)),
      _options_prefix(std::move(options_prefix))
{
}

UnusedOptions::UnusedOptions(const std::string& prefix,
                             std::vector<std::string> names)
    : InputError(unused_message(prefix, names)), _prefix(prefix),
      _names(std::move(names))
{
}

void use_exceptions_for_errors()
{
  ANXFSI_PETSC_CHECK(PetscPushErrorHandler(&record_error, nullptr));
}

void check(PetscErrorCode code, const char* call, const char* file, int line)
{
  if (code != 0)
    throw make_error(code, call, file, line);
}

void check_options(PetscErrorCode code, const char* call, PetscObject object,
                   const char* file, int line)
{
  if (code == 0)
    return;
  const char* prefix = nullptr;
  if (object && PetscObjectGetOptionsPrefix(object, &prefix) != 0)
    prefix = nullptr; // report without it
  throw make_error(code, call, file, line, true, prefix ? prefix : "");
}

void warn(PetscErrorCode code, const char* call, const char* file,
          int line) noexcept
{
  if (code == 0)
    return;
  try
  {
    std::cerr << "anxfsi: warning: "
              << make_error(code, call, file, line).what() << std::endl;
  }
  catch (...)
  {
  }
}

void check_options_used(MPI_Comm comm, const std::string& prefix)
{
  PetscInt n = 0;
  char** names = nullptr;
  char** values = nullptr;
  ANXFSI_PETSC_CHECK(PetscOptionsLeftGet(nullptr, &n, &names, &values));
  std::vector<std::string> unused;
  for (PetscInt i = 0; i < n; ++i)
  {
    std::string name = names[i];
    if (!name.empty() && name[0] == '-')
      name.erase(0, 1);
    if (starts_with_nocase(name, prefix) && !read_when_solving(name))
      unused.push_back(name);
  }
  ANXFSI_PETSC_CHECK(PetscOptionsLeftRestore(nullptr, &n, &names, &values));
  // Every rank fails, also if the options differ between ranks.
  int local = unused.empty() ? 0 : 1, any = 0;
  MPI_Allreduce(&local, &any, 1, MPI_INT, MPI_MAX, comm);
  if (any)
    throw UnusedOptions(prefix, std::move(unused));
}
} // namespace anxfsi::petsc
