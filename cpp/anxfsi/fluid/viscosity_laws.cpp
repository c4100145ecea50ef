// Look-ups in the registry of the compiled viscosity laws.
#include "anxfsi/fluid/viscosity_laws.h"

namespace anxfsi::fluid
{
const LawConstant* ViscosityLaw::constant(const std::string& key) const
{
  for (const LawConstant& c : constants)
    if (c.key == key)
      return &c;
  return nullptr;
}

const ViscosityLaw* find_viscosity_law(const std::string& name)
{
  for (const ViscosityLaw& law : viscosity_laws())
    if (law.name == name)
      return &law;
  return nullptr;
}

void print_viscosity_laws(std::ostream& out)
{
  out << "viscosity laws (fluid.viscosity_model; constants in the table "
         "given):\n";
  for (const ViscosityLaw& law : viscosity_laws())
  {
    out << "\n"
        << law.name << ": " << law.title << "\n  " << law.formula << "\n  file "
        << law.source << ", table [" << law.table << "]\n";
    for (const LawConstant& c : law.constants)
      print_law_constant(out, c);
  }
}

std::vector<std::string> viscosity_law_names()
{
  std::vector<std::string> names;
  for (const ViscosityLaw& law : viscosity_laws())
    names.push_back(law.name);
  return names;
}
} // namespace anxfsi::fluid
