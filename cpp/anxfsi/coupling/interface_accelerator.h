// The common face of the interface fixed-point accelerators (constant
// relaxation, Aitken, IQN-ILS) and the plain state they checkpoint.
#pragma once

#include <limits>
#include <span>
#include <string>
#include <vector>

namespace anxfsi::coupling
{
/// Everything an accelerator needs to continue exactly after a restart. All
/// vectors are local parts of interface vectors (the layout of
/// InterfaceMap::owned_solid_dofs), so a restart must use the same
/// partition, or permute them through InterfaceMap::owned_solid_nodes.
/// Unused fields stay empty.
struct AcceleratorState
{
  std::string method;                    ///< "constant", "aitken" or "iqn_ils"
  int iteration = 0;                     ///< next() calls in the current step
  double omega = 0;                      ///< last relaxation factor used
  std::vector<double> previous_residual; ///< r^(k-1), this step only
  std::vector<double> previous_output;   ///< S(F(x^(k-1))) (IQN-ILS)
  /// IQN-ILS columns, newest first: residual differences V and output
  /// differences W, r^(j+1) - r^j and S(F(x^(j+1))) - S(F(x^j)).
  std::vector<std::vector<double>> residual_differences;
  std::vector<std::vector<double>> output_differences;
  /// How many of those columns each step contributed, current step first.
  std::vector<int> columns_per_step;
};

/// What an accelerator did at its last next(), for the iteration log.
struct AcceleratorInfo
{
  /// Relaxation factor applied (NaN for a quasi-Newton update).
  double omega = std::numeric_limits<double>::quiet_NaN();
  /// Least-squares columns used (-1 for relaxation methods).
  int columns = -1;
};

/// Maps the current iterate x^k and residual r^k = S(F(x^k)) - x^k of the
/// interface fixed point to the next iterate x^(k+1). Implementations hold a
/// communicator and reduce over it, so next() is collective.
class InterfaceAccelerator
{
public:
  virtual ~InterfaceAccelerator() = default;

  /// The method's case-file name.
  virtual std::string name() const = 0;

  /// Begin a time step: forget this step's history (and, for IQN-ILS,
  /// steps older than the reuse window).
  virtual void start_step() = 0;

  /// x^(k+1) from x^k and r^k (local parts, equal lengths). Collective.
  virtual std::vector<double> next(std::span<const double> x,
                                   std::span<const double> r) = 0;

  /// What the last next() did.
  virtual AcceleratorInfo info() const = 0;

  /// A copy of the state, for checkpoints.
  virtual AcceleratorState state() const = 0;

  /// Continue from a checkpointed state.
  /// @throws std::runtime_error if it was written by another method
  virtual void restore(const AcceleratorState& state) = 0;
};
} // namespace anxfsi::coupling
