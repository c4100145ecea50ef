// The common face of the interface fixed-point accelerators (constant
// relaxation, Aitken, IQN-ILS): each owns the state it iterates on and
// checkpoints it itself.
#pragma once

#include "anxfsi/coupling/coupling_parameters.h"
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace anxfsi::checkpoint
{
class Writer;
class Reader;
} // namespace anxfsi::checkpoint

namespace anxfsi::coupling
{
/// What an accelerator did at its last next(), for the iteration log.
struct AcceleratorInfo
{
  /// Relaxation factor applied (NaN for a quasi-Newton update).
  double omega = std::numeric_limits<double>::quiet_NaN();
  /// Least-squares columns used (-1 for relaxation methods).
  int columns = -1;
  /// A warning on the update (IQN-ILS: columns near the interface size or
  /// an ill-conditioned least-squares system), at most once per step;
  /// empty if none.
  std::string warning;
};

/// Maps the current iterate x^k and residual r^k = S(F(x^k)) - x^k of the
/// interface fixed point to the next iterate x^(k+1). Implementations hold a
/// communicator and reduce over it, so next() is collective.
///
/// Checkpoints hold the state commit() saved (that of the last converged
/// step), interface vectors as rows keyed by interface node (`nodes`:
/// InterfaceMap::owned_solid_nodes(), 3 values each), so any partition
/// reads them back.
class InterfaceAccelerator
{
public:
  virtual ~InterfaceAccelerator() = default;

  virtual CouplingMethod method() const = 0;
  /// The method's case-file name.
  std::string name() const { return to_string(method()); }

  /// Begin a time step: forget this step's history (and, for IQN-ILS,
  /// steps older than the reuse window).
  virtual void start_step() = 0;

  /// x^(k+1) from x^k and r^k (local parts, equal lengths). Collective.
  virtual std::vector<double> next(std::span<const double> x,
                                   std::span<const double> r) = 0;

  /// The last next()'s update x^(k+1) - x^k was scaled by `factor` (in
  /// (0, 1)) before it was evaluated, because a solver failed on the full
  /// one (CouplingLoop::solve). The state a later next() uses must
  /// describe the iterate evaluated; the default keeps it as it is (the
  /// methods that store only evaluated iterates and their residuals).
  virtual void scale_last_update(double factor) { (void)factor; }

  /// What the last next() did.
  virtual AcceleratorInfo info() const = 0;

  /// Keep the current state as the one checkpoints write (called when a
  /// step has converged).
  virtual void commit() = 0;

  /// The committed state under `prefix`. Collective.
  virtual void write_checkpoint(checkpoint::Writer& out,
                                const std::string& prefix,
                                std::span<const std::int64_t> nodes) const = 0;

  /// Continue from a checkpoint written by the same method (the caller
  /// checks the method); the read state is also the committed one.
  /// Collective.
  virtual void read_checkpoint(const checkpoint::Reader& in,
                               const std::string& prefix,
                               std::span<const std::int64_t> nodes) = 0;
};
} // namespace anxfsi::coupling
