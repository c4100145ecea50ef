// The interface fixed-point driver.
#include "anxfsi/coupling/coupling_loop.h"
#include "anxfsi/checkpoint/checkpoint.h"
#include "anxfsi/core/errors.h"
#include "anxfsi/coupling/coupling_errors.h"
#include "anxfsi/coupling/utils.h"
#include <algorithm>
#include <cmath>
#include <dolfinx/common/log.h>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace anxfsi::coupling
{
std::vector<double> CouplingSummary::residuals() const
{
  std::vector<double> out;
  for (const IterationRecord& record : history)
    out.push_back(record.residual);
  return out;
}

CouplingLoop::CouplingLoop(MPI_Comm comm, const CouplingParameters& parameters,
                           std::int64_t num_interface_nodes)
    : _comm(comm), _parameters(parameters),
      _num_interface_nodes(num_interface_nodes),
      _accelerator(create_accelerator(comm, parameters))
{
  MPI_Comm_rank(comm, &_rank);
  _monitor = [rank = _rank](int step, const IterationRecord& record)
  {
    if (rank != 0)
      return;
    std::ostringstream line;
    line << "coupling step " << step << " k " << record.iteration << " |r| "
         << record.residual;
    if (record.columns >= 0)
      line << " columns " << record.columns;
    else if (!std::isnan(record.omega))
      line << " omega " << record.omega;
    LOG(INFO) << line.str();
  };
}

std::vector<double> CouplingLoop::predict(std::span<const double> d_n,
                                          std::span<const double> d_nm1) const
{
  return predict_displacement(_parameters.predictor, d_n, d_nm1);
}

namespace
{
/// Most halvings of one accelerator update after solver failures (down to
/// 1/64 of it) before the failure ends the step.
constexpr int max_update_halvings = 6;
} // namespace

bool CouplingLoop::evaluate(int step, int k, std::vector<double>& x,
                            std::span<double> y, Retreat& retreat,
                            CouplingSummary& summary,
                            const Operator& fluid_then_solid)
{
  try
  {
    fluid_then_solid(x, y);
  }
  catch (const InputError&)
  {
    throw;
  }
  catch (const std::runtime_error& e)
  {
    // The accelerator's update can ask more of a solver than the fixed
    // point does (a light wall: the first relaxed iterate carries an
    // added-mass load many times the step's). Halve it towards the last
    // iterate the solvers took, as a line search on the coupling: the
    // fixed point is the same, only the path to it changes.
    if (retreat.have_last && retreat.halvings < max_update_halvings)
    {
      ++retreat.halvings;
      ++summary.halvings;
      for (std::size_t j = 0; j < x.size(); ++j)
        x[j] = retreat.last[j] + 0.5 * (x[j] - retreat.last[j]);
      _accelerator->scale_last_update(0.5);
      if (_rank == 0)
        std::cerr << "anxfsi: warning: coupling step " << step
                  << ", sub-iteration " << k << " failed (" << e.what()
                  << "): update halved to 1/" << (1 << retreat.halvings)
                  << "\n";
      return false;
    }
    // A solver failing on an iterate the loop drove away from the
    // solution is the coupling's divergence, not the solver's fault.
    const std::vector<double> residuals = summary.residuals();
    if (residuals.size() < 2 || !(residuals.back() > residuals.front()))
      throw;
    std::ostringstream message;
    message << "coupling step " << step << " diverged: the interface "
            << "residual |r|/sqrt(N) grew from " << residuals.front() << " to "
            << residuals.back() << " in " << residuals.size()
            << " sub-iterations, then sub-iteration " << k << " failed";
    if (retreat.halvings > 0)
      message << " (also with its update halved " << retreat.halvings
              << " times)";
    message << ": " << e.what();
    throw CouplingNotConverged(message.str(), step, residuals);
  }
  retreat.halvings = 0;
  retreat.have_last = true;
  retreat.last = x;
  return true;
}

CouplingSummary CouplingLoop::solve(int step, std::vector<double>& x,
                                    const Operator& fluid_then_solid)
{
  CouplingSummary summary;
  summary.step = step;
  _accelerator->start_step();
  std::vector<double> y(x.size()), r(x.size());
  Retreat retreat;
  for (int k = 1; k <= _parameters.max_iterations; ++k)
  {
    // A failed evaluation counts as a sub-iteration: it cost the solves.
    if (!evaluate(step, k, x, y, retreat, summary, fluid_then_solid))
      continue;
    for (std::size_t j = 0; j < x.size(); ++j)
      r[j] = y[j] - x[j];
    IterationRecord record;
    record.iteration = k;
    // Reduced over all ranks, so every rank sees the same value and takes
    // the same branch below.
    record.residual = interface_rms_norm(_comm, r, _num_interface_nodes);
    summary.history.push_back(record);
    summary.iterations = k;
    summary.residual = record.residual;
    if (!std::isfinite(record.residual))
    {
      std::ostringstream message;
      message << "coupling step " << step << ", sub-iteration " << k
              << ": interface residual |r|/sqrt(N) is "
              << (std::isnan(record.residual) ? "nan" : "inf")
              << " (S(F(x)) returned non-finite values)";
      throw CouplingResidualNotFinite(message.str(), step, summary.residuals());
    }
    if (record.residual < _parameters.tolerance)
    {
      summary.history.back().omega = std::nan("");
      _monitor(step, summary.history.back());
      x = y;
      _accelerator->commit();
      return summary;
    }
    if (k == _parameters.max_iterations)
    {
      _monitor(step, summary.history.back());
      break;
    }
    x = _accelerator->next(x, r);
    const AcceleratorInfo info = _accelerator->info();
    summary.history.back().omega = info.omega;
    summary.history.back().columns = info.columns;
    if (!info.warning.empty() && _rank == 0)
      std::cerr << "anxfsi: warning: coupling step " << step << ": "
                << info.warning << "\n";
    _monitor(step, summary.history.back());
  }
  std::ostringstream message;
  message << "coupling step " << step << ": not converged in "
          << _parameters.max_iterations
          << " sub-iterations, |r|/sqrt(N) = " << summary.residual
          << " > tolerance " << _parameters.tolerance << " (first "
          << (summary.history.empty() ? summary.residual
                                      : summary.history.front().residual)
          << ")";
  throw CouplingNotConverged(message.str(), step, summary.residuals());
}

namespace
{
/// The checkpoint's numbering of the methods (its "method" entry).
const std::vector<CouplingMethod> checkpoint_methods{
    CouplingMethod::constant, CouplingMethod::aitken, CouplingMethod::iqn_ils};
} // namespace

void CouplingLoop::write_checkpoint(checkpoint::Writer& out,
                                    const std::string& prefix,
                                    std::span<const std::int64_t> nodes) const
{
  const auto method = std::find(checkpoint_methods.begin(),
                                checkpoint_methods.end(), _parameters.method);
  out.add_integer(prefix + "method", method - checkpoint_methods.begin());
  _accelerator->write_checkpoint(out, prefix, nodes);
}

bool CouplingLoop::read_checkpoint(const checkpoint::Reader& in,
                                   const std::string& prefix,
                                   std::span<const std::int64_t> nodes)
{
  const std::int64_t method = in.integer(prefix + "method");
  if (method < 0 || method >= std::int64_t(checkpoint_methods.size()) ||
      checkpoint_methods[method] != _parameters.method)
    return false;
  _accelerator->read_checkpoint(in, prefix, nodes);
  return true;
}
} // namespace anxfsi::coupling
