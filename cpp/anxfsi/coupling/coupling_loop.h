// The driver of one time step's interface fixed point: evaluate S(F(x)),
// measure, accelerate, until converged or out of sub-iterations.
#pragma once

#include "anxfsi/coupling/coupling_parameters.h"
#include "anxfsi/coupling/interface_accelerator.h"
#include <cstdint>
#include <functional>
#include <memory>
#include <mpi.h>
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
/// One sub-iteration as logged.
struct IterationRecord
{
  int iteration = 0;   ///< 1 for the first evaluation of S(F(x)) in a step
  double residual = 0; ///< |r| / sqrt(N)
  /// Relaxation applied to this residual (NaN for IQN-ILS updates and for
  /// the converged sub-iteration).
  double omega = 0;
  int columns = -1; ///< IQN-ILS columns used (-1 otherwise)
};

/// Outcome of a converged step.
struct CouplingSummary
{
  int step = 0;
  int iterations = 0;  ///< evaluations of S(F(x)), the converged one included
  double residual = 0; ///< last |r| / sqrt(N)
  /// Accelerator updates halved because a solver failed on them (each
  /// failed evaluation is one of `iterations` without a record).
  int halvings = 0;
  std::vector<IterationRecord> history;
  /// |r| / sqrt(N) of each sub-iteration.
  std::vector<double> residuals() const;
};

/// Solves x = S(F(x)) on the interface vector (Dirichlet–Neumann: F takes
/// the interface displacement to the fluid traction, S the traction to the
/// solid's interface displacement). Converged when |r| / sqrt(N) <
/// tolerance, r = S(F(x)) - x. One CouplingLoop lives for the whole run:
/// its accelerator keeps the history that IQN-ILS reuses across steps.
class CouplingLoop
{
public:
  /// y = S(F(x)): solve the fluid with the interface displacement x, then
  /// the solid with the fluid's traction; write the solid's interface
  /// displacement into y (same layout as x). Collective.
  using Operator =
      std::function<void(std::span<const double> x, std::span<double> y)>;
  /// Called on every rank after each sub-iteration. (An accelerator's
  /// warning goes to stderr on rank 0 whatever the monitor.)
  using Monitor = std::function<void(int step, const IterationRecord&)>;

  /// @param[in] comm communicator of the interface vector
  /// @param[in] parameters validated here
  /// @param[in] num_interface_nodes N of the RMS norm
  /// @throws std::runtime_error naming the first invalid parameter
  CouplingLoop(MPI_Comm comm, const CouplingParameters& parameters,
               std::int64_t num_interface_nodes);

  /// Run the fixed point of time step `step` from the guess `x` (e.g.
  /// predict()). On return x is S(F(x^k)) of the converged sub-iteration:
  /// the displacement the solid holds. When a solver fails (a
  /// std::runtime_error other than InputError) on an accelerator's
  /// iterate, the update is halved towards the last iterate evaluated and
  /// tried again, up to 6 times; the operator must then start its solves
  /// afresh (the wall restores its iterate on failure).
  /// @throws CouplingNotConverged after max_iterations evaluations
  /// @throws CouplingResidualNotFinite as soon as a residual is NaN or Inf
  CouplingSummary solve(int step, std::vector<double>& x,
                        const Operator& fluid_then_solid);

  /// First guess of a step (parameters().predictor) from the converged
  /// interface displacements of steps n and n - 1 (empty: constant).
  std::vector<double> predict(std::span<const double> d_n,
                              std::span<const double> d_nm1) const;

  /// Replace the default monitor (an INFO log line on rank 0).
  void set_monitor(Monitor monitor) { _monitor = std::move(monitor); }

  /// The method and the accelerator's state after the last converged step
  /// under `prefix` (collective; InterfaceAccelerator::write_checkpoint).
  void write_checkpoint(checkpoint::Writer& out, const std::string& prefix,
                        std::span<const std::int64_t> nodes) const;
  /// Continue with a checkpointed accelerator state. A state of another
  /// method is not restored (the run switched methods): returns false.
  bool read_checkpoint(const checkpoint::Reader& in, const std::string& prefix,
                       std::span<const std::int64_t> nodes);

  /// The accelerator (its method, its columns).
  InterfaceAccelerator& accelerator() { return *_accelerator; }
  const CouplingParameters& parameters() const { return _parameters; }

private:
  /// Where a failed evaluation retreats to: the last iterate the solvers
  /// took (none before the step's first), and the halvings so far.
  struct Retreat
  {
    bool have_last = false;
    std::vector<double> last;
    int halvings = 0;
  };
  /// y = S(F(x)); on a solver failure halve the update (false) or throw
  /// the failure, as the coupling's divergence if the residual grew.
  bool evaluate(int step, int k, std::vector<double>& x, std::span<double> y,
                Retreat& retreat, CouplingSummary& summary,
                const Operator& fluid_then_solid);

  MPI_Comm _comm;
  CouplingParameters _parameters;
  std::int64_t _num_interface_nodes;
  std::unique_ptr<InterfaceAccelerator> _accelerator;
  int _rank = 0;
  Monitor _monitor;
};
} // namespace anxfsi::coupling
