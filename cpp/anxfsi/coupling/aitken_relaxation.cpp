// Aitken dynamic relaxation.
#include "anxfsi/coupling/aitken_relaxation.h"
#include "anxfsi/coupling/utils.h"
#include <algorithm>
#include <stdexcept>

namespace anxfsi::coupling
{
AitkenRelaxation::AitkenRelaxation(MPI_Comm comm, double omega_0, double bound)
    : _comm(comm), _omega_0(omega_0), _bound(bound), _omega(omega_0)
{
}

void AitkenRelaxation::start_step()
{
  _iteration = 0;
  _omega = _omega_0;
  _previous_residual.clear();
}

std::vector<double> AitkenRelaxation::next(std::span<const double> x,
                                           std::span<const double> r)
{
  // By the counter, not by the stored vector: a rank without interface
  // dofs has empty vectors but must take part in the reductions.
  if (_iteration > 0)
  {
    std::vector<double> dr(r.size());
    for (std::size_t j = 0; j < r.size(); ++j)
      dr[j] = r[j] - _previous_residual[j];
    const double dr_dr = interface_dot(_comm, dr, dr);
    // An unchanged residual carries no curvature information: keep omega.
    if (dr_dr > 0)
      _omega *= -interface_dot(_comm, _previous_residual, dr) / dr_dr;
    if (_bound > 0)
      _omega = std::clamp(_omega, -_bound, _bound);
  }
  _previous_residual.assign(r.begin(), r.end());
  std::vector<double> out(x.size());
  for (std::size_t j = 0; j < x.size(); ++j)
    out[j] = x[j] + _omega * r[j];
  ++_iteration;
  return out;
}

AcceleratorState AitkenRelaxation::state() const
{
  AcceleratorState s;
  s.method = name();
  s.iteration = _iteration;
  s.omega = _omega;
  s.previous_residual = _previous_residual;
  return s;
}

void AitkenRelaxation::restore(const AcceleratorState& state)
{
  if (state.method != name())
    throw std::runtime_error("AitkenRelaxation: cannot restore a \"" +
                             state.method + "\" state");
  _iteration = state.iteration;
  _omega = state.omega;
  _previous_residual = state.previous_residual;
}
} // namespace anxfsi::coupling
