// The [solid] section of a case file and the range checks of the wall
// solver's settings.
#include "anxfsi/solid/solid_parameters.h"
#include "anxfsi/core/parameter_error.h"
#include "anxfsi/core/table_reader.h"
#include "anxfsi/solid/wall_law_input.h"
#include <stdexcept>

namespace anxfsi::solid
{
const WallLaw& SolidParameters::wall_law() const
{
  const WallLaw* law = find_wall_law(material);
  if (!law)
    throw ParameterError("solid", "material",
                         "no wall law is named \"" + material + "\"");
  return *law;
}

SolidParameters SolidParameters::read(config::TableReader& r)
{
  SolidParameters p;
  p.density = r.number("density", p.density);
  p.poisson_ratio = r.number("poisson_ratio", p.poisson_ratio);
  read_wall_law(r, p);
  p.displacement_degree =
      r.integer("displacement_degree", p.displacement_degree);
  p.bdf_order = r.integer("bdf_order", p.bdf_order);
  r.check(p);
  return p;
}

void SolidParameters::validate() const
{
  const ParameterChecks check("solid");
  validate_wall_law(check, *this);
  check.in_open("poisson_ratio", poisson_ratio, -1, 0.5);
  check.positive("density", density);
  check.require(displacement_degree == 1 || displacement_degree == 2,
                "displacement_degree",
                "must be 1 (P1-P1 stabilised) or 2 (P2-P1 Taylor-Hood), got " +
                    std::to_string(displacement_degree));
  check.one_or_two("bdf_order", bdf_order);
  check.positive("stabilisation_alpha", stabilisation_alpha);
  check.positive("newton_rtol", newton_rtol);
  check.non_negative("newton_atol", newton_atol);
  check.non_negative("newton_stol", newton_stol);
  check.non_negative("newton_increment_atol", newton_increment_atol);
  check.at_least("newton_max_iterations", newton_max_iterations, 1);
  check.at_least("newton_max_backtracks", newton_max_backtracks, 0);
  check.at_least("newton_stall_iterations", newton_stall_iterations, 0);
  check.in_open("reuse_contraction", reuse_contraction, 0, 1);
}
} // namespace anxfsi::solid
