// The interface fixed-point driver.
#include "anxfsi/coupling/coupling_loop.h"
#include "anxfsi/checkpoint/checkpoint.h"
#include "anxfsi/coupling/coupling_errors.h"
#include "anxfsi/coupling/utils.h"
#include <algorithm>
#include <cmath>
#include <dolfinx/common/log.h>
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
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  const std::string method = parameters.method;
  _monitor = [rank, method](int step, const IterationRecord& record)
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

CouplingSummary CouplingLoop::solve(int step, std::vector<double>& x,
                                    const Operator& fluid_then_solid)
{
  CouplingSummary summary;
  summary.step = step;
  _accelerator->start_step();
  std::vector<double> y(x.size()), r(x.size());
  for (int k = 1; k <= _parameters.max_iterations; ++k)
  {
    try
    {
      fluid_then_solid(x, y);
    }
    catch (const std::runtime_error& e)
    {
      // A solver failing on an iterate the loop drove away from the
      // solution is the coupling's divergence, not the solver's fault.
      const std::vector<double> residuals = summary.residuals();
      if (residuals.size() < 2 || !(residuals.back() > residuals.front()))
        throw;
      std::ostringstream message;
      message << "coupling step " << step << " diverged: the interface "
              << "residual |r|/sqrt(N) grew from " << residuals.front()
              << " to " << residuals.back() << " in " << residuals.size()
              << " sub-iterations, then sub-iteration " << k
              << " failed: " << e.what();
      throw CouplingNotConverged(message.str(), step, residuals);
    }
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
      _committed = _accelerator->state();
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
    _monitor(step, summary.history.back());
  }
  std::ostringstream message;
  message << "coupling step " << step << ": not converged in "
          << _parameters.max_iterations
          << " sub-iterations, |r|/sqrt(N) = " << summary.residual
          << " > tolerance " << _parameters.tolerance << " (first "
          << summary.history.front().residual << ")";
  throw CouplingNotConverged(message.str(), step, summary.residuals());
}

namespace
{
const std::vector<std::string> method_names{"constant", "aitken", "iqn_ils"};

/// Interface vectors (3 values per node) side by side: row i holds the
/// values of node i of each vector.
std::vector<double> pack(const std::vector<std::vector<double>>& columns,
                         std::size_t nodes)
{
  std::vector<double> rows(3 * nodes * columns.size());
  for (std::size_t i = 0; i < nodes; ++i)
    for (std::size_t c = 0; c < columns.size(); ++c)
      for (int k = 0; k < 3; ++k)
        rows[(i * columns.size() + c) * 3 + k] = columns[c][3 * i + k];
  return rows;
}

std::vector<std::vector<double>> unpack(std::span<const double> rows,
                                        std::size_t nodes, std::size_t count)
{
  std::vector<std::vector<double>> columns(count,
                                           std::vector<double>(3 * nodes));
  for (std::size_t i = 0; i < nodes; ++i)
    for (std::size_t c = 0; c < count; ++c)
      for (int k = 0; k < 3; ++k)
        columns[c][3 * i + k] = rows[(i * count + c) * 3 + k];
  return columns;
}
} // namespace

void CouplingLoop::write_checkpoint(checkpoint::Writer& out,
                                    const std::string& prefix,
                                    std::span<const std::int64_t> nodes) const
{
  const AcceleratorState& s = _committed;
  const auto method =
      std::find(method_names.begin(), method_names.end(), _accelerator->name());
  out.add_integer(prefix + "method", method - method_names.begin());
  out.add_integer(prefix + "iteration", s.iteration);
  out.add_scalar(prefix + "omega", s.omega);
  // (An empty dataset cannot be written: only IQN-ILS has columns.)
  out.add_integer(prefix + "steps_kept", s.columns_per_step.size());
  if (!s.columns_per_step.empty())
    out.add_vector(prefix + "columns_per_step",
                   std::vector<double>(s.columns_per_step.begin(),
                                       s.columns_per_step.end()));
  // Sizes agree on all ranks (a rank without interface nodes has empty
  // vectors but the same number of columns).
  std::int64_t columns = s.residual_differences.size();
  out.add_integer(prefix + "columns", columns);
  if (columns > 0)
  {
    out.add_rows(prefix + "residual_differences", nodes,
                 pack(s.residual_differences, nodes.size()), 3 * columns);
    out.add_rows(prefix + "output_differences", nodes,
                 pack(s.output_differences, nodes.size()), 3 * columns);
  }
}

bool CouplingLoop::read_checkpoint(const checkpoint::Reader& in,
                                   const std::string& prefix,
                                   std::span<const std::int64_t> nodes)
{
  const std::int64_t method = in.integer(prefix + "method");
  if (method < 0 || method >= std::int64_t(method_names.size()) ||
      method_names[method] != _accelerator->name())
    return false;
  AcceleratorState s;
  s.method = _accelerator->name();
  s.iteration = static_cast<int>(in.integer(prefix + "iteration"));
  s.omega = in.scalar(prefix + "omega");
  if (in.integer(prefix + "steps_kept") > 0)
    for (double c : in.vector(prefix + "columns_per_step"))
      s.columns_per_step.push_back(static_cast<int>(c));
  const std::int64_t columns = in.integer(prefix + "columns");
  if (columns > 0)
  {
    s.residual_differences = unpack(
        in.rows(prefix + "residual_differences", nodes), nodes.size(), columns);
    s.output_differences = unpack(in.rows(prefix + "output_differences", nodes),
                                  nodes.size(), columns);
  }
  _accelerator->restore(s);
  _committed = s;
  return true;
}
} // namespace anxfsi::coupling
