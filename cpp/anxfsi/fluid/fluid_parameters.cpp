// The [fluid] section of a case file and the range checks of the fluid
// solver's parameters.
#include "anxfsi/fluid/fluid_parameters.h"
#include "anxfsi/core/parameter_error.h"
#include "anxfsi/core/table_reader.h"
#include <utility>
#include <vector>

namespace anxfsi::fluid
{
namespace
{
const std::vector<std::pair<std::string, ViscosityModel>> viscosity_models{
    {"carreau_yasuda", ViscosityModel::carreau_yasuda},
    {"newtonian", ViscosityModel::newtonian}};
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

const char* to_string(ViscosityModel model)
{
  return config::name_of(viscosity_models, model);
}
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
  p.viscosity_model =
      r.choice("viscosity_model", p.viscosity_model, viscosity_models);
  p.mu = r.number("viscosity", p.mu);
  config::TableReader cy = r.table("carreau_yasuda");
  CarreauYasuda& c = p.carreau_yasuda;
  c.mu_0 = cy.number("mu_0", c.mu_0);
  c.mu_inf = cy.number("mu_inf", c.mu_inf);
  c.lambda = cy.number("lambda", c.lambda);
  c.n = cy.number("n", c.n);
  c.a = cy.number("a", c.a);
  cy.finish();
  p.bdf_order = r.integer("bdf_order", p.bdf_order);
  p.velocity_degree = r.integer("velocity_degree", p.velocity_degree);
  p.scheme = r.choice("scheme", p.scheme, schemes);
  p.schur_preconditioner =
      r.choice("schur_preconditioner", p.schur_preconditioner, schurs);
  p.wss_recovery = r.choice("wss_recovery", p.wss_recovery, wss_recoveries);
  r.check(p);
  return p;
}

void FluidParameters::validate() const
{
  const ParameterChecks check("fluid");
  check.positive("density", rho);
  check.positive("viscosity", mu);
  const CarreauYasuda& c = carreau_yasuda;
  check.positive("carreau_yasuda.mu_0", c.mu_0);
  check.positive("carreau_yasuda.mu_inf", c.mu_inf);
  check.positive("carreau_yasuda.lambda", c.lambda);
  check.positive("carreau_yasuda.n", c.n);
  check.positive("carreau_yasuda.a", c.a);
  check.require(c.mu_inf <= c.mu_0, "carreau_yasuda.mu_inf",
                "must not exceed mu_0 (shear thinning)");
  check.positive("carreau_yasuda.shear_rate_floor", c.shear_rate_floor);
  check.one_or_two("bdf_order", bdf_order);
  check.one_or_two("velocity_degree", velocity_degree);
  check.require(velocity_degree == 1 || scheme == FluidScheme::semi_implicit,
                "velocity_degree",
                "2 (Taylor-Hood) needs scheme = \"semi_implicit\" (there "
                "are no P2 Newton forms)");
  check.non_negative("stabilisation_dt", stabilisation_dt);
  outlet.validate(); // [boundary.outlet]'s keys
  for (const OutletLaw& law : further_outlets)
    law.validate();
}

std::vector<OutletLaw> FluidParameters::outlet_laws() const
{
  std::vector<OutletLaw> laws{outlet};
  laws.insert(laws.end(), further_outlets.begin(), further_outlets.end());
  return laws;
}
} // namespace anxfsi::fluid
