// Range checks of the wall solver's settings.
#include "anxfsi/solid/solid_parameters.h"
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace anxfsi::solid
{
namespace
{
[[noreturn]] void reject(const std::string& name, double value,
                         const std::string& rule)
{
  std::ostringstream message;
  message << "solid parameter " << name << " = " << value
          << " is invalid: " << rule;
  throw std::runtime_error(message.str());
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

void SolidParameters::validate() const
{
  if (youngs_modulus.empty())
    throw std::runtime_error("solid parameter youngs_modulus: no cell tag "
                             "has a Young's modulus");
  for (auto [tag, E] : youngs_modulus)
  {
    if (!(E > 0) || !std::isfinite(E))
      reject("youngs_modulus[" +
                 std::string(tags::name_of(tags::cell_names, tag)) + "]",
             E, "Young's modulus must be positive");
  }
  if (!(poisson_ratio > -1 && poisson_ratio < 0.5))
    reject("poisson_ratio", poisson_ratio,
           "Poisson's ratio must lie in (-1, 0.5)");
  if (!(density >= 0) || !std::isfinite(density))
    reject("density", density, "density must be non-negative");
  if (displacement_degree != 1 && displacement_degree != 2)
    reject("displacement_degree", displacement_degree,
           "the displacement degree must be 1 (P1-P1 stabilised) or 2 "
           "(P2-P1 Taylor-Hood)");
  if (bdf_order != 1 && bdf_order != 2)
    reject("bdf_order", bdf_order, "BDF order must be 1 or 2");
  if (!(stabilisation_alpha > 0))
    reject("stabilisation_alpha", stabilisation_alpha,
           "the pressure stabilisation must be positive (P1-P1 is unstable "
           "without it)");
  if (!(newton_rtol > 0) || !(newton_atol >= 0) || !(newton_stol >= 0) ||
      !(newton_increment_atol >= 0))
    reject("newton_rtol/atol/stol", newton_rtol,
           "tolerances must be positive (rtol) or non-negative");
  if (newton_max_iterations < 1)
    reject("newton_max_iterations", newton_max_iterations, "must be >= 1");
  if (!(reuse_contraction > 0 && reuse_contraction < 1))
    reject("reuse_contraction", reuse_contraction, "must lie in (0, 1)");
  if (newton_max_backtracks < 0)
    reject("newton_max_backtracks", newton_max_backtracks, "must be >= 0");
}
} // namespace anxfsi::solid
