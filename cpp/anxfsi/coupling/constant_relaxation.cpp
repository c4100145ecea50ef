// Constant relaxation.
#include "anxfsi/coupling/constant_relaxation.h"
#include <stdexcept>

namespace anxfsi::coupling
{
ConstantRelaxation::ConstantRelaxation(double omega) : _omega(omega) {}

std::vector<double> ConstantRelaxation::next(std::span<const double> x,
                                             std::span<const double> r)
{
  std::vector<double> out(x.size());
  for (std::size_t j = 0; j < x.size(); ++j)
    out[j] = x[j] + _omega * r[j];
  ++_iteration;
  return out;
}

AcceleratorState ConstantRelaxation::state() const
{
  AcceleratorState s;
  s.method = name();
  s.iteration = _iteration;
  s.omega = _omega;
  return s;
}

void ConstantRelaxation::restore(const AcceleratorState& state)
{
  if (state.method != name())
    throw std::runtime_error("ConstantRelaxation: cannot restore a \"" +
                             state.method + "\" state");
  _iteration = state.iteration;
  _omega = state.omega;
}
} // namespace anxfsi::coupling
