// Interface quasi-Newton with an inverse Jacobian from a least-squares model
// (IQN-ILS, Degroote, Bathe and Vierendeels 2009).
#pragma once

#include "anxfsi/coupling/interface_accelerator.h"
#include <mpi.h>

namespace anxfsi::coupling
{
/// IQN-ILS. With x~^k = S(F(x^k)) and r^k = x~^k - x^k, the columns
/// V = [r^(j+1) - r^j] and W = [x~^(j+1) - x~^j] (newest first) give
///   c = argmin |V c + r^k|,   x^(k+1) = x~^k + W c.
/// The least-squares problem is solved through an economy QR of V built by
/// classical Gram–Schmidt with re-orthogonalisation (two global reductions
/// per column, independent of the partition up to round-off). A column
/// whose part orthogonal to the newer ones is below `filter` times its norm
/// is deleted for good (the QR2 filter of Haelterman et al. 2016), so old
/// and near-dependent information goes first.
///
/// Columns of the last `reuse` steps are kept (Degroote et al. 2010): the
/// first sub-iteration of a step then already uses them. Without any column
/// (the first sub-iteration when reuse = 0) the update is x^k + omega_0 r^k.
/// On a linear map of dimension n, r^(n+1) = 0 in exact arithmetic: at
/// most n + 1 updates (n + 2 evaluations of S(F(.))).
class IqnIls : public InterfaceAccelerator
{
public:
  /// @param[in] comm communicator of the interface vector
  /// @param[in] omega_0 relaxation when no column is available
  /// @param[in] reuse number of past steps whose columns are kept
  /// @param[in] filter relative QR filtering threshold (0: none)
  IqnIls(MPI_Comm comm, double omega_0, int reuse, double filter);

  std::string name() const override { return "iqn_ils"; }
  void start_step() override;
  std::vector<double> next(std::span<const double> x,
                           std::span<const double> r) override;
  AcceleratorInfo info() const override { return _info; }
  AcceleratorState state() const override { return _state; }
  void restore(const AcceleratorState& state) override;

private:
  /// Orthogonalise V (filtering it and W) and return c for residual r.
  std::vector<double> least_squares(std::span<const double> r);

  MPI_Comm _comm;
  double _omega_0, _filter;
  int _reuse;
  AcceleratorState _state;
  AcceleratorInfo _info;
};
} // namespace anxfsi::coupling
