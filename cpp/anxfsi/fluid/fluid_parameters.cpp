// The [fluid] section of a case file and the range checks of the fluid
// solver's parameters.
#include "anxfsi/fluid/fluid_parameters.h"
#include "anxfsi/core/parameter_error.h"
#include "anxfsi/core/table_reader.h"
#include "anxfsi/fluid/viscosity_law_input.h"
#include <utility>
#include <vector>

namespace anxfsi::fluid
{
namespace
{
const std::vector<std::pair<std::string, FluidScheme>> schemes{
    {"newton", FluidScheme::newton},
    {"semi_implicit", FluidScheme::semi_implicit}};
const std::vector<std::pair<std::string, SchurPreconditioner>> schurs{
    {"cahouet_chabard", SchurPreconditioner::cahouet_chabard},
    {"selfp", SchurPreconditioner::selfp},
    {"pcd", SchurPreconditioner::pcd}};
const std::vector<std::pair<std::string, WssRecovery>> wss_recoveries{
    {"projection", WssRecovery::projection},
    {"boundary_flux", WssRecovery::boundary_flux}};
} // namespace

const char* to_string(FluidScheme scheme)
{
  return config::name_of(schemes, scheme);
}
const char* to_string(SchurPreconditioner schur)
{
  return config::name_of(schurs, schur);
}
const char* to_string(WssRecovery recovery)
{
  return config::name_of(wss_recoveries, recovery);
}

FluidParameters FluidParameters::read(config::TableReader& r)
{
  FluidParameters p;
  p.rho = r.number("density", p.rho);
  read_viscosity_law(r, p);
  p.bdf_order = r.integer("bdf_order", p.bdf_order);
  p.velocity_degree = r.integer("velocity_degree", p.velocity_degree);
  p.scheme = r.choice("scheme", p.scheme, schemes);
  p.schur_preconditioner =
      r.choice("schur_preconditioner", p.schur_preconditioner, schurs);
  p.wss_recovery = r.choice("wss_recovery", p.wss_recovery, wss_recoveries);
  p.mass_balance_rtol = r.number("mass_balance_rtol", p.mass_balance_rtol);
  r.check(p);
  return p;
}

void FluidParameters::validate() const
{
  const ParameterChecks check("fluid");
  check.positive("density", rho);
  validate_viscosity_law(check, *this);
  check.one_or_two("bdf_order", bdf_order);
  check.one_or_two("velocity_degree", velocity_degree);
  check.require(velocity_degree == 1 || scheme == FluidScheme::semi_implicit,
                "velocity_degree",
                "2 (Taylor-Hood) needs scheme = \"semi_implicit\" (there "
                "are no P2 Newton forms)");
  check.non_negative("stabilisation_dt", stabilisation_dt);
  check.non_negative("mass_balance_rtol", mass_balance_rtol);
  outlet.validate(); // [boundary.outlet]'s keys
  for (const OutletLaw& law : further_outlets)
    law.validate();
}

void FluidParameters::set_viscosity_law(const std::string& law,
                                        std::map<std::string, double> constants)
{
  viscosity_model = law;
  viscosity_constants = std::move(constants);
}

const ViscosityLaw& FluidParameters::viscosity_law() const
{
  const ViscosityLaw* law = find_viscosity_law(viscosity_model);
  if (!law)
    throw ParameterError("fluid", "viscosity_model",
                         "no law is named \"" + viscosity_model + "\"");
  return *law;
}

double FluidParameters::viscosity_constant(const std::string& key) const
{
  if (auto it = viscosity_constants.find(key); it != viscosity_constants.end())
    return it->second;
  const LawConstant* c = viscosity_law().constant(key);
  if (!c || !c->default_value)
    throw ParameterError("fluid", viscosity_model + "." + key,
                         "not a constant with a value of the law \"" +
                             viscosity_model + "\"");
  return *c->default_value;
}

std::vector<OutletLaw> FluidParameters::outlet_laws() const
{
  std::vector<OutletLaw> laws{outlet};
  laws.insert(laws.end(), further_outlets.begin(), further_outlets.end());
  return laws;
}
} // namespace anxfsi::fluid
