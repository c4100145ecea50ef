// IQN-ILS: least-squares inverse Jacobian on residual differences.
#include "anxfsi/coupling/iqn_ils.h"
#include "anxfsi/coupling/utils.h"
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace anxfsi::coupling
{
IqnIls::IqnIls(MPI_Comm comm, double omega_0, int reuse, double filter)
    : _comm(comm), _omega_0(omega_0), _filter(filter), _reuse(reuse)
{
  _state.method = name();
  _state.omega = omega_0;
}

void IqnIls::start_step()
{
  AcceleratorState& s = _state;
  s.iteration = 0;
  s.previous_residual.clear();
  s.previous_output.clear();
  // The step just finished becomes a past step; keep `reuse` of those.
  s.columns_per_step.insert(s.columns_per_step.begin(), 0);
  while (static_cast<int>(s.columns_per_step.size()) > _reuse + 1)
  {
    const int drop = s.columns_per_step.back();
    s.columns_per_step.pop_back();
    s.residual_differences.resize(s.residual_differences.size() - drop);
    s.output_differences.resize(s.output_differences.size() - drop);
  }
}

std::vector<double> IqnIls::next(std::span<const double> x,
                                 std::span<const double> r)
{
  AcceleratorState& s = _state;
  if (s.columns_per_step.empty())
    start_step();
  std::vector<double> output(x.size());
  for (std::size_t j = 0; j < x.size(); ++j)
    output[j] = x[j] + r[j];
  // By the counter, not by the stored vector: a rank without interface
  // dofs has empty vectors but must add (empty) columns like the others.
  if (s.iteration > 0)
  {
    std::vector<double> dr(r.size()), dx(r.size());
    for (std::size_t j = 0; j < r.size(); ++j)
    {
      dr[j] = r[j] - s.previous_residual[j];
      dx[j] = output[j] - s.previous_output[j];
    }
    s.residual_differences.insert(s.residual_differences.begin(),
                                  std::move(dr));
    s.output_differences.insert(s.output_differences.begin(), std::move(dx));
    ++s.columns_per_step.front();
  }
  s.previous_residual.assign(r.begin(), r.end());
  s.previous_output = output;
  ++s.iteration;

  std::vector<double> c = least_squares(r);
  _info = {std::numeric_limits<double>::quiet_NaN(), int(c.size())};
  if (c.empty())
  {
    _info.omega = _omega_0;
    s.omega = _omega_0;
    for (std::size_t j = 0; j < x.size(); ++j)
      output[j] = x[j] + _omega_0 * r[j];
    return output;
  }
  for (std::size_t i = 0; i < c.size(); ++i)
  {
    const std::vector<double>& w = s.output_differences[i];
    for (std::size_t j = 0; j < output.size(); ++j)
      output[j] += c[i] * w[j];
  }
  return output;
}

std::vector<double> IqnIls::least_squares(std::span<const double> r)
{
  AcceleratorState& s = _state;
  const std::size_t n = r.size();
  // Which step each column came from, to keep columns_per_step right when
  // the filter deletes columns.
  std::vector<int> step_of;
  for (std::size_t k = 0; k < s.columns_per_step.size(); ++k)
    step_of.insert(step_of.end(), s.columns_per_step[k], int(k));

  std::vector<std::vector<double>> q;        // orthonormal columns
  std::vector<std::vector<double>> r_matrix; // R column by column
  std::vector<std::size_t> kept;
  for (std::size_t i = 0; i < s.residual_differences.size(); ++i)
  {
    std::vector<double> v = s.residual_differences[i];
    const double norm_0 = std::sqrt(interface_dot(_comm, v, v));
    std::vector<double> h(q.size() + 1, 0.0);
    // Two classical Gram–Schmidt passes: as accurate as modified GS, but
    // one reduction of all coefficients per pass.
    for (int pass = 0; pass < 2 && !q.empty(); ++pass)
    {
      std::vector<double> local(q.size()), global(q.size());
      for (std::size_t m = 0; m < q.size(); ++m)
        local[m] = std::inner_product(v.begin(), v.end(), q[m].begin(), 0.0);
      MPI_Allreduce(local.data(), global.data(), global.size(), MPI_DOUBLE,
                    MPI_SUM, _comm);
      for (std::size_t m = 0; m < q.size(); ++m)
      {
        h[m] += global[m];
        for (std::size_t j = 0; j < n; ++j)
          v[j] -= global[m] * q[m][j];
      }
    }
    const double norm = std::sqrt(interface_dot(_comm, v, v));
    if (!(norm_0 > 0) || norm <= _filter * norm_0)
      continue;
    for (double& vj : v)
      vj /= norm;
    h.back() = norm;
    q.push_back(std::move(v));
    r_matrix.push_back(std::move(h));
    kept.push_back(i);
  }

  if (kept.size() != s.residual_differences.size())
  {
    std::vector<std::vector<double>> V, W;
    std::fill(s.columns_per_step.begin(), s.columns_per_step.end(), 0);
    for (std::size_t i : kept)
    {
      V.push_back(std::move(s.residual_differences[i]));
      W.push_back(std::move(s.output_differences[i]));
      ++s.columns_per_step[step_of[i]];
    }
    s.residual_differences = std::move(V);
    s.output_differences = std::move(W);
  }

  // R c = -Q^T r, by back substitution (R upper triangular).
  const std::size_t m = q.size();
  std::vector<double> local(m), c(m);
  for (std::size_t i = 0; i < m; ++i)
    local[i] = -std::inner_product(r.begin(), r.end(), q[i].begin(), 0.0);
  MPI_Allreduce(local.data(), c.data(), m, MPI_DOUBLE, MPI_SUM, _comm);
  for (std::size_t i = m; i-- > 0;)
  {
    for (std::size_t k = i + 1; k < m; ++k)
      c[i] -= r_matrix[k][i] * c[k];
    c[i] /= r_matrix[i][i];
  }
  return c;
}

void IqnIls::restore(const AcceleratorState& state)
{
  if (state.method != name())
    throw std::runtime_error("IqnIls: cannot restore a \"" + state.method +
                             "\" state");
  const int columns = std::accumulate(state.columns_per_step.begin(),
                                      state.columns_per_step.end(), 0);
  if (columns != int(state.residual_differences.size()) ||
      columns != int(state.output_differences.size()))
    throw std::runtime_error("IqnIls: inconsistent checkpointed columns");
  _state = state;
}
} // namespace anxfsi::coupling
