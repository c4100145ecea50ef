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

std::string admissible_interval(const LawConstant& c)
{
  // A stream, not string operator+: GCC 12 -Wrestrict misfires on
  // "(" + std::string.
  auto end = [](std::ostream& s, const LawBound& b) -> std::ostream&
  {
    if (b.constant.empty())
      return s << b.value;
    return s << b.constant;
  };
  std::ostringstream s;
  s << (c.lower.open ? '(' : '[');
  end(s, c.lower) << ", ";
  end(s, c.upper) << (c.upper.open ? ')' : ']');
  return s.str();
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
    {
      std::ostringstream value;
      if (c.fixed)
        value << "fixed " << *c.default_value;
      else if (c.default_value)
        value << "default " << *c.default_value;
      else
        value << "required";
      out << "  " << std::setw(18) << std::left << c.key << std::setw(8)
          << c.unit << std::setw(16) << admissible_interval(c) << std::setw(18)
          << value.str() << c.description << "\n";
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
