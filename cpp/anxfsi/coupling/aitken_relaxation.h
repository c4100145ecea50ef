// Dynamic relaxation by Aitken's Delta^2 rule, the paper's accelerator.
#pragma once

#include "anxfsi/coupling/interface_accelerator.h"
#include <mpi.h>

namespace anxfsi::coupling
{
/// Aitken relaxation (Irons–Tuck form, as Küttler and Wall 2008):
/// omega^0 = omega_0 at the first sub-iteration of every step, then
///   omega^k = -omega^(k-1) r^(k-1).(r^k - r^(k-1)) / |r^k - r^(k-1)|^2,
/// optionally clipped to |omega^k| <= bound. The step starts from omega_0
/// rather than the last value of the previous step, as the benchmark does.
class AitkenRelaxation : public InterfaceAccelerator
{
public:
  /// @param[in] comm communicator of the interface vector
  /// @param[in] omega_0 relaxation of each step's first sub-iteration
  /// @param[in] bound largest |omega| allowed (0: unbounded)
  AitkenRelaxation(MPI_Comm comm, double omega_0, double bound = 0);

  CouplingMethod method() const override { return CouplingMethod::aitken; }
  void start_step() override;
  std::vector<double> next(std::span<const double> x,
                           std::span<const double> r) override;
  /// The relaxation applied becomes factor * omega: Aitken's next omega
  /// is computed from it.
  void scale_last_update(double factor) override { _state.omega *= factor; }
  AcceleratorInfo info() const override { return {_state.omega, -1, {}}; }
  void commit() override { _committed = _state; }
  void write_checkpoint(checkpoint::Writer& out, const std::string& prefix,
                        std::span<const std::int64_t> nodes) const override;
  void read_checkpoint(const checkpoint::Reader& in, const std::string& prefix,
                       std::span<const std::int64_t> nodes) override;

private:
  /// What a step iterates on; a new step keeps none of it (start_step), so
  /// checkpoints hold only the counters.
  struct State
  {
    int iteration = 0;                     ///< next() calls in this step
    double omega = 0;                      ///< last relaxation factor
    std::vector<double> previous_residual; ///< r^(k-1)
  };

  MPI_Comm _comm;
  double _omega_0, _bound;
  State _state, _committed;
};
} // namespace anxfsi::coupling
