// Range checks of the coupling settings.
#include "anxfsi/coupling/coupling_parameters.h"
#include <cmath>
#include <stdexcept>

namespace anxfsi::coupling
{
namespace
{
void require(bool ok, const std::string& key, const std::string& what)
{
  if (!ok)
    throw std::runtime_error("[coupling] " + key + ": " + what);
}
} // namespace

void CouplingParameters::validate() const
{
  require(method == "aitken" || method == "iqn_ils" || method == "constant",
          "method", "\"" + method + "\" is not aitken, iqn_ils or constant");
  require(std::isfinite(omega) && omega > 0 && omega <= 1, "omega",
          "must be in (0, 1], got " + std::to_string(omega));
  require(std::isfinite(tolerance) && tolerance > 0, "tolerance",
          "must be > 0, got " + std::to_string(tolerance));
  require(max_iterations >= 1, "max_iterations",
          "must be >= 1, got " + std::to_string(max_iterations));
  require(iqn_reuse >= 0, "iqn_reuse",
          "must be >= 0, got " + std::to_string(iqn_reuse));
  require(iqn_filter >= 0 && iqn_filter < 1, "iqn_filter",
          "must be in [0, 1), got " + std::to_string(iqn_filter));
  require(predictor == "linear" || predictor == "constant", "predictor",
          "\"" + predictor + "\" is not linear or constant");
  require(std::isfinite(aitken_bound) && aitken_bound >= 0, "aitken_bound",
          "must be >= 0, got " + std::to_string(aitken_bound));
}
} // namespace anxfsi::coupling
