// The [coupling] section of a case file and the range checks of the
// coupling settings.
#include "anxfsi/coupling/coupling_parameters.h"
#include "anxfsi/core/parameter_error.h"
#include "anxfsi/core/table_reader.h"
#include <stdexcept>

namespace anxfsi::coupling
{
const std::vector<std::pair<std::string, CouplingMethod>>& coupling_methods()
{
  static const std::vector<std::pair<std::string, CouplingMethod>> names{
      {"aitken", CouplingMethod::aitken},
      {"iqn_ils", CouplingMethod::iqn_ils},
      {"constant", CouplingMethod::constant}};
  return names;
}

const std::vector<std::pair<std::string, Predictor>>& predictors()
{
  static const std::vector<std::pair<std::string, Predictor>> names{
      {"linear", Predictor::linear}, {"constant", Predictor::constant}};
  return names;
}

const char* to_string(CouplingMethod method)
{
  return config::name_of(coupling_methods(), method);
}

const char* to_string(Predictor predictor)
{
  return config::name_of(predictors(), predictor);
}

CouplingMethod coupling_method(const std::string& name)
{
  for (const auto& [n, method] : coupling_methods())
    if (n == name)
      return method;
  throw std::runtime_error("\"" + name +
                           "\" is not aitken, iqn_ils or constant");
}

CouplingParameters CouplingParameters::read(config::TableReader& r)
{
  CouplingParameters p;
  p.method = r.choice("method", p.method, coupling_methods());
  p.omega = r.number("omega", p.omega);
  p.tolerance = r.number("tolerance", p.tolerance);
  p.max_iterations = r.integer("max_iterations", p.max_iterations);
  p.iqn_reuse = r.integer("iqn_reuse", p.iqn_reuse);
  p.iqn_filter = r.number("iqn_filter", p.iqn_filter);
  p.iqn_max_columns = r.integer("iqn_max_columns", p.iqn_max_columns);
  p.predictor = r.choice("predictor", p.predictor, predictors());
  r.check(p);
  return p;
}

void CouplingParameters::validate() const
{
  const ParameterChecks check("coupling");
  check.require(to_string(method) != std::string("?"), "method",
                "is not aitken, iqn_ils or constant");
  check.require(std::isfinite(omega) && omega > 0 && omega <= 1, "omega",
                "must lie in (0, 1] (got " + ParameterChecks::str(omega) + ")");
  check.positive("tolerance", tolerance);
  check.at_least("max_iterations", max_iterations, 1);
  check.at_least("iqn_reuse", iqn_reuse, 0);
  check.require(iqn_filter >= 0 && iqn_filter < 1, "iqn_filter",
                "must lie in [0, 1) (got " + ParameterChecks::str(iqn_filter) +
                    ")");
  check.at_least("iqn_max_columns", iqn_max_columns, 1);
  check.require(to_string(predictor) != std::string("?"), "predictor",
                "is not linear or constant");
  check.non_negative("aitken_bound", aitken_bound);
}
} // namespace anxfsi::coupling
