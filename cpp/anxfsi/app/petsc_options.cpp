// Case-file PETSc options into the options database; PETSc's complaints
// about them in the case file's terms.
#include "anxfsi/app/petsc_options.h"
#include "anxfsi/app/solver_settings.h"
#include "anxfsi/core/petsc_check.h"
#include <algorithm>
#include <cctype>
#include <petscsys.h>

namespace anxfsi::app
{
namespace
{
/// One option of the case: its table, key and value.
struct CaseOption
{
  std::string prefix, key, value;
  std::string name() const { return prefix + key; } // without the '-'
};

std::vector<CaseOption> case_options(const config::Case& c)
{
  std::vector<CaseOption> all;
  for (auto& [prefix, options] : c.petsc)
    for (auto& [key, value] : options)
      all.push_back({prefix, key, value});
  return all;
}

std::string lower(std::string s)
{
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char ch) { return std::tolower(ch); });
  return s;
}

/// PETSc option names are case-insensitive.
bool starts_with(const std::string& s, const std::string& prefix)
{
  return lower(s).rfind(lower(prefix), 0) == 0;
}

/// `[petsc.fluid_] ksp_type`, with ` = "value"` if asked.
std::string describe(const CaseOption& o, bool with_value = false)
{
  std::string s = "[petsc." + o.prefix + "] " + o.key;
  if (with_value)
    s += " = \"" + o.value + "\"";
  return s;
}

/// Does `word` appear in `text` as a whole (not inside a longer name)?
bool mentions(const std::string& text, const std::string& word)
{
  if (word.empty())
    return false;
  const auto part = [](char ch)
  { return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_'; };
  for (std::size_t k = text.find(word); k != std::string::npos;
       k = text.find(word, k + 1))
  {
    const std::size_t end = k + word.size();
    if ((k == 0 || !part(text[k - 1])) &&
        (end == text.size() || !part(text[end])))
      return true;
  }
  return false;
}

std::string join(const std::vector<std::string>& parts, const std::string& by)
{
  std::string s;
  for (const std::string& p : parts)
    s += (s.empty() ? "" : by) + p;
  return s;
}

/// The config error for options nobody read, named as in the case file.
std::string unused_message(const config::Case& c, const petsc::UnusedOptions& e)
{
  if (e.names().empty())
    return e.what();
  const std::vector<CaseOption> all = case_options(c);
  std::vector<std::string> named;
  for (const std::string& name : e.names())
  {
    auto o = std::find_if(all.begin(), all.end(),
                          [&](const CaseOption& o)
                          { return lower(o.name()) == lower(name); });
    named.push_back(o != all.end() ? describe(*o)
                                   : "-" + name + " (not from the case file)");
  }
  return join(named, ", ") + ": no solver reads " +
         (named.size() == 1 ? "this PETSc option" : "these PETSc options") +
         " (misspelt, or not used by the solver type chosen; prefix " +
         e.prefix() + ")";
}

/// The config error for a PETSc error while a solver applied options the
/// case set for it, or "" if the case set none for that object.
std::string rejected_message(const config::Case& c, const petsc::Error& e)
{
  std::vector<CaseOption> candidates;
  for (const CaseOption& o : case_options(c))
    if (starts_with(o.name(), e.options_prefix()))
      candidates.push_back(o);
  if (candidates.empty())
    return "";
  // PETSc's message usually quotes the value it rejects ("Unable to find
  // requested KSP type nonsense") or the option's name.
  std::vector<std::string> blamed, listed;
  for (const CaseOption& o : candidates)
  {
    listed.push_back(describe(o, true));
    if (mentions(e.petsc_message(), o.value) ||
        mentions(e.petsc_message(), o.name()))
      blamed.push_back(describe(o, true));
  }
  if (!blamed.empty())
    return join(blamed, ", ") + ": PETSc rejects " +
           (blamed.size() == 1 ? "it" : "them") + ": " + e.what();
  return "PETSc rejects the options of prefix " + e.options_prefix() +
         " from the case (" + join(listed, ", ") + "): " + e.what();
}
} // namespace

std::vector<std::string> solver_prefixes(const config::Case& c)
{
  const config::PhysicsSection& p = c.physics;
  std::vector<std::string> prefixes;
  if (p.fluid)
    prefixes.push_back(fluid_parameters(c).options_prefix);
  if (p.solid)
    prefixes.push_back(solid_parameters(c).petsc_prefix);
  if (p.fluid && p.solid)
    prefixes.push_back(mesh_motion_parameters(c).petsc_prefix);
  return prefixes;
}

void check_petsc_prefixes(const config::Case& c,
                          const std::vector<std::string>& prefixes)
{
  std::vector<std::string> orphans;
  for (const CaseOption& o : case_options(c))
    if (std::none_of(prefixes.begin(), prefixes.end(),
                     [&](const std::string& p)
                     { return starts_with(o.name(), p); }))
      orphans.push_back(describe(o));
  if (orphans.empty())
    return;
  throw config::ConfigError(
      join(orphans, ", ") + ": no solver of this run reads " +
      (orphans.size() == 1 ? "this option" : "these options") +
      " (the run's solvers have the options prefixes " + join(prefixes, ", ") +
      ")");
}

void apply_petsc_options(const config::Case& c,
                         const std::vector<std::string>& prefixes)
{
  check_petsc_prefixes(c, prefixes);
  for (const CaseOption& o : case_options(c))
  {
    // Not "-" + o.name(): GCC 12's -Wrestrict misfires on it.
    const std::string name = std::string("-").append(o.name());
    try
    {
      ANXFSI_PETSC_CHECK(PetscOptionsSetValue(
          nullptr, name.c_str(), o.value.empty() ? nullptr : o.value.c_str()));
    }
    catch (const petsc::Error& e)
    {
      throw config::ConfigError(describe(o, true) +
                                ": PETSc refuses it: " + e.what());
    }
  }
}

void name_petsc_option_errors(const config::Case& c,
                              const std::function<void()>& work)
{
  try
  {
    work();
  }
  catch (const petsc::UnusedOptions& e)
  {
    throw config::ConfigError(unused_message(c, e));
  }
  catch (const petsc::Error& e)
  {
    if (!e.applies_options())
      throw;
    const std::string message = rejected_message(c, e);
    if (message.empty())
      throw; // our own defaults failed: not an input error
    throw config::ConfigError(message);
  }
}
} // namespace anxfsi::app
