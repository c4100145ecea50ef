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

  std::string name() const override { return "aitken"; }
  void start_step() override;
  std::vector<double> next(std::span<const double> x,
                           std::span<const double> r) override;
  AcceleratorInfo info() const override { return {_omega, -1}; }
  AcceleratorState state() const override;
  void restore(const AcceleratorState& state) override;

private:
  MPI_Comm _comm;
  double _omega_0, _bound, _omega;
  int _iteration = 0;
  std::vector<double> _previous_residual;
};
} // namespace anxfsi::coupling
