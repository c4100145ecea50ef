// Case-file PETSc options into the options database.
#include "anxfsi/app/petsc_options.h"
#include <petscsys.h>
#include <stdexcept>

namespace anxfsi::app
{
void apply_petsc_options(const config::Case& c)
{
  for (auto& [prefix, options] : c.petsc)
    for (auto& [key, value] : options)
    {
      const std::string name = "-" + prefix + key;
      if (PetscOptionsSetValue(nullptr, name.c_str(),
                               value.empty() ? nullptr : value.c_str()) != 0)
        throw std::runtime_error("PETSc refused the option " + name + " " +
                                 value + " (from [petsc." + prefix + "])");
    }
}
} // namespace anxfsi::app
