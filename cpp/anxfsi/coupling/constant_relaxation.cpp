// Constant relaxation.
#include "anxfsi/coupling/constant_relaxation.h"
#include "anxfsi/checkpoint/checkpoint.h"

namespace anxfsi::coupling
{
ConstantRelaxation::ConstantRelaxation(double omega)
    : _state{0, omega}, _committed(_state)
{
}

std::vector<double> ConstantRelaxation::next(std::span<const double> x,
                                             std::span<const double> r)
{
  std::vector<double> out(x.size());
  for (std::size_t j = 0; j < x.size(); ++j)
    out[j] = x[j] + _state.omega * r[j];
  ++_state.iteration;
  return out;
}

void ConstantRelaxation::write_checkpoint(checkpoint::Writer& out,
                                          const std::string& prefix,
                                          std::span<const std::int64_t>) const
{
  out.add_integer(prefix + "iteration", _committed.iteration);
  out.add_scalar(prefix + "omega", _committed.omega);
}

void ConstantRelaxation::read_checkpoint(const checkpoint::Reader& in,
                                         const std::string& prefix,
                                         std::span<const std::int64_t>)
{
  // The checkpoint's omega, not the case's: the restart continues the run.
  _state.iteration = static_cast<int>(in.integer(prefix + "iteration"));
  _state.omega = in.scalar(prefix + "omega");
  _committed = _state;
}
} // namespace anxfsi::coupling
