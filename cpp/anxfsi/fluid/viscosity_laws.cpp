// Look-ups in the registry of the compiled viscosity laws.
#include "anxfsi/fluid/viscosity_laws.h"
#include <iomanip>
#include <sstream>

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

namespace
{
std::string bound(const LawBound& b)
{
  if (!b.constant.empty())
    return b.constant;
  std::ostringstream s;
  s << b.value;
  return s.str();
}
} // namespace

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
    {
      std::ostringstream value;
      if (c.fixed)
        value << "fixed " << *c.default_value;
      else if (c.default_value)
        value << "default " << *c.default_value;
      else
        value << "required";
      out << "  " << std::setw(18) << std::left << c.key << std::setw(8)
          << c.unit << std::setw(16)
          << ((c.lower.open ? "(" : "[") + bound(c.lower) + ", " +
              bound(c.upper) + (c.upper.open ? ")" : "]"))
          << std::setw(18) << value.str() << c.description << "\n";
    }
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
