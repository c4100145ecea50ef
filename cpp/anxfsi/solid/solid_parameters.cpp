// The [solid] section of a case file and the range checks of the wall
// solver's settings.
#include "anxfsi/solid/solid_parameters.h"
#include "anxfsi/core/parameter_error.h"
#include "anxfsi/core/table_reader.h"
#include <stdexcept>

namespace anxfsi::solid
{
namespace
{
std::string tag_name(std::int32_t tag)
{
  return std::string(tags::name_of(tags::cell_names, tag));
}
} // namespace

double SolidParameters::shear_modulus(std::int32_t tag) const
{
  auto it = youngs_modulus.find(tag);
  if (it == youngs_modulus.end())
    throw std::runtime_error("solid parameter youngs_modulus: no value for "
                             "cell tag " +
                             std::to_string(tag));
  return it->second / (2 * (1 + poisson_ratio));
}

SolidParameters SolidParameters::read(config::TableReader& r)
{
  SolidParameters p;
  p.density = r.number("density", p.density);
  p.poisson_ratio = r.number("poisson_ratio", p.poisson_ratio);
  config::TableReader e = r.table("youngs_modulus");
  for (std::int32_t tag : {tags::artery, tags::aneurysm})
    e.declare(tag_name(tag));
  if (e.present())
  {
    p.youngs_modulus.clear();
    for (const std::string& k : e.keys())
    {
      auto tag = tags::lookup(tags::cell_names, k);
      if (!tag || tags::is_fluid_cell(*tag))
        e.fail(k, "not a solid cell tag (known: artery, aneurysm)");
      p.youngs_modulus[*tag] = e.number(k);
    }
  }
  else
    for (auto& [tag, value] : p.youngs_modulus)
      e.number(tag_name(tag), value); // the defaults, into the effective case
  e.finish();
  p.displacement_degree =
      r.integer("displacement_degree", p.displacement_degree);
  p.bdf_order = r.integer("bdf_order", p.bdf_order);
  r.check(p);
  return p;
}

void SolidParameters::validate() const
{
  const ParameterChecks check("solid");
  check.require(!youngs_modulus.empty(), "youngs_modulus",
                "needs at least one modulus");
  for (auto [tag, E] : youngs_modulus)
    check.positive("youngs_modulus." + tag_name(tag), E);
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
