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
/// At most `max_columns` are kept, the oldest dropped first (preCICE's
/// max-used-iterations). On a linear map of dimension n, r^(n+1) = 0 in
/// exact arithmetic: at most n + 1 updates (n + 2 evaluations of S(F(.))).
///
/// As preCICE's BaseQNAcceleration, info() warns (once per step) when the
/// columns used exceed half the interface unknowns, and when the
/// least-squares system is ill-conditioned: a kept column whose part
/// orthogonal to the newer ones is below ill_conditioned_part of its norm
/// (1 / that part bounds the condition number of V with unit columns from
/// below).
class IqnIls : public InterfaceAccelerator
{
public:
  /// Relative orthogonal part of a column below which the system counts
  /// as ill-conditioned: c then has at most ~8 correct digits.
  static constexpr double ill_conditioned_part = 1e-8;

  /// @param[in] comm communicator of the interface vector
  /// @param[in] omega_0 relaxation when no column is available
  /// @param[in] reuse number of past steps whose columns are kept
  /// @param[in] filter relative QR filtering threshold (0: none)
  /// @param[in] max_columns most columns kept (>= 1)
  IqnIls(MPI_Comm comm, double omega_0, int reuse, double filter,
         int max_columns);

  CouplingMethod method() const override { return CouplingMethod::iqn_ils; }
  void start_step() override;
  std::vector<double> next(std::span<const double> x,
                           std::span<const double> r) override;
  AcceleratorInfo info() const override { return _info; }
  void commit() override { _committed = _state; }
  void write_checkpoint(checkpoint::Writer& out, const std::string& prefix,
                        std::span<const std::int64_t> nodes) const override;
  void read_checkpoint(const checkpoint::Reader& in, const std::string& prefix,
                       std::span<const std::int64_t> nodes) override;

  /// Columns kept now (after the last next()'s filter), newest first.
  int columns() const { return int(_state.residual_differences.size()); }
  /// How many of those each kept step contributed, current step first.
  const std::vector<int>& columns_per_step() const
  {
    return _state.columns_per_step;
  }

private:
  /// All vectors are local parts of interface vectors.
  struct State
  {
    int iteration = 0;                     ///< next() calls in this step
    double omega = 0;                      ///< last relaxation used
    std::vector<double> previous_residual; ///< r^(k-1), this step only
    std::vector<double> previous_output;   ///< S(F(x^(k-1))), this step only
    /// The columns, newest first: residual differences V and output
    /// differences W, r^(j+1) - r^j and S(F(x^(j+1))) - S(F(x^j)).
    std::vector<std::vector<double>> residual_differences;
    std::vector<std::vector<double>> output_differences;
    /// How many of those columns each step contributed, current step first.
    std::vector<int> columns_per_step;
  };

  /// The economy QR of V: orthonormal columns, R column by column, and the
  /// smallest relative orthogonal part |R_ii| / |v_i| of a kept column.
  struct Factorisation
  {
    std::vector<std::vector<double>> q;
    std::vector<std::vector<double>> r;
    double smallest_part = 1;
  };

  /// Add this sub-iteration's column pair from r^k and S(F(x^k)).
  void add_columns(std::span<const double> r, std::span<const double> output);
  /// Drop the oldest columns beyond max_columns.
  void cap_columns();
  /// Orthogonalise V, deleting the columns the filter rejects (and their W).
  Factorisation factorise();
  /// c from R c = -Q^T r.
  std::vector<double> solve(const Factorisation& qr,
                            std::span<const double> r) const;
  /// The warning of this update, if any (once per step).
  std::string warning(const Factorisation& qr, std::int64_t unknowns);

  MPI_Comm _comm;
  double _omega_0, _filter;
  int _reuse, _max_columns;
  State _state, _committed;
  AcceleratorInfo _info;
  bool _warned = false; ///< this step's warning was given
};
} // namespace anxfsi::coupling
