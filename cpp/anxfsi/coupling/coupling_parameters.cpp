// The [coupling] section of a case file and the range checks of the
// coupling settings.
#include "anxfsi/coupling/coupling_parameters.h"
#include "anxfsi/core/parameter_error.h"
#include "anxfsi/core/table_reader.h"

namespace anxfsi::coupling
{
CouplingParameters CouplingParameters::read(config::TableReader& r)
{
  CouplingParameters p;
  p.method = r.choice("method", p.method, {"aitken", "iqn_ils", "constant"});
  p.omega = r.number("omega", p.omega);
  p.tolerance = r.number("tolerance", p.tolerance);
  p.max_iterations = r.integer("max_iterations", p.max_iterations);
  p.iqn_reuse = r.integer("iqn_reuse", p.iqn_reuse);
  p.iqn_filter = r.number("iqn_filter", p.iqn_filter);
  p.predictor = r.choice("predictor", p.predictor, {"linear", "constant"});
  r.check(p);
  return p;
}

void CouplingParameters::validate() const
{
  const ParameterChecks check("coupling");
  check.require(
      method == "aitken" || method == "iqn_ils" || method == "constant",
      "method", "\"" + method + "\" is not aitken, iqn_ils or constant");
  check.require(std::isfinite(omega) && omega > 0 && omega <= 1, "omega",
                "must lie in (0, 1] (got " + ParameterChecks::str(omega) + ")");
  check.positive("tolerance", tolerance);
  check.at_least("max_iterations", max_iterations, 1);
  check.at_least("iqn_reuse", iqn_reuse, 0);
  check.require(iqn_filter >= 0 && iqn_filter < 1, "iqn_filter",
                "must lie in [0, 1) (got " + ParameterChecks::str(iqn_filter) +
                    ")");
  check.require(predictor == "linear" || predictor == "constant", "predictor",
                "\"" + predictor + "\" is not linear or constant");
  check.non_negative("aitken_bound", aitken_bound);
}
} // namespace anxfsi::coupling
