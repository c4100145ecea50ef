// Failures of the interface fixed point, carrying what the run loop needs
// to write the last state and stop cleanly.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace anxfsi::coupling
{
/// Base of the coupling failures: the step and the residual history
/// |r| / sqrt(N) of that step, one entry per evaluation of S(F(x)).
class CouplingError : public std::runtime_error
{
public:
  CouplingError(const std::string& message, int step,
                std::vector<double> residuals)
      : std::runtime_error(message), _step(step),
        _residuals(std::move(residuals))
  {
  }
  /// Time step at which the fixed point failed.
  int step() const { return _step; }
  /// Residual norms of that step, in order.
  const std::vector<double>& residuals() const { return _residuals; }

private:
  int _step;
  std::vector<double> _residuals;
};

/// max_iterations evaluations without reaching the tolerance. Message:
/// "coupling step <n>: not converged in <m> sub-iterations, |r|/sqrt(N) =
/// <last> > tolerance <tol> (first <first>)".
class CouplingNotConverged : public CouplingError
{
public:
  using CouplingError::CouplingError;
};

/// A NaN or Inf in a residual (a solver blew up). Thrown at once, on every
/// rank, with the message "coupling step <n>, sub-iteration <k>: interface
/// residual |r|/sqrt(N) is <nan|inf> (S(F(x)) returned non-finite values)".
class CouplingResidualNotFinite : public CouplingError
{
public:
  using CouplingError::CouplingError;
};
} // namespace anxfsi::coupling
