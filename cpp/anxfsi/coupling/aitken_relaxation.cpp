// Aitken dynamic relaxation.
#include "anxfsi/coupling/aitken_relaxation.h"
#include "anxfsi/checkpoint/checkpoint.h"
#include "anxfsi/coupling/utils.h"
#include <algorithm>

namespace anxfsi::coupling
{
AitkenRelaxation::AitkenRelaxation(MPI_Comm comm, double omega_0, double bound)
    : _comm(comm), _omega_0(omega_0), _bound(bound)
{
  _state.omega = omega_0;
  _committed = _state;
}

void AitkenRelaxation::start_step()
{
  _state.iteration = 0;
  _state.omega = _omega_0;
  _state.previous_residual.clear();
}

std::vector<double> AitkenRelaxation::next(std::span<const double> x,
                                           std::span<const double> r)
{
  State& s = _state;
  // By the counter, not by the stored vector: a rank without interface
  // dofs has empty vectors but must take part in the reductions.
  if (s.iteration > 0)
  {
    std::vector<double> dr(r.size());
    for (std::size_t j = 0; j < r.size(); ++j)
      dr[j] = r[j] - s.previous_residual[j];
    const double dr_dr = interface_dot(_comm, dr, dr);
    // An unchanged residual carries no curvature information: keep omega.
    if (dr_dr > 0)
      s.omega *= -interface_dot(_comm, s.previous_residual, dr) / dr_dr;
    if (_bound > 0)
      s.omega = std::clamp(s.omega, -_bound, _bound);
  }
  s.previous_residual.assign(r.begin(), r.end());
  std::vector<double> out(x.size());
  for (std::size_t j = 0; j < x.size(); ++j)
    out[j] = x[j] + s.omega * r[j];
  ++s.iteration;
  return out;
}

void AitkenRelaxation::write_checkpoint(checkpoint::Writer& out,
                                        const std::string& prefix,
                                        std::span<const std::int64_t>) const
{
  out.add_integer(prefix + "iteration", _committed.iteration);
  out.add_scalar(prefix + "omega", _committed.omega);
}

void AitkenRelaxation::read_checkpoint(const checkpoint::Reader& in,
                                       const std::string& prefix,
                                       std::span<const std::int64_t>)
{
  _state = {};
  _state.iteration = static_cast<int>(in.integer(prefix + "iteration"));
  _state.omega = in.scalar(prefix + "omega");
  _committed = _state;
}
} // namespace anxfsi::coupling
