// IQN-ILS: least-squares inverse Jacobian on residual differences.
#include "anxfsi/coupling/iqn_ils.h"
#include "anxfsi/checkpoint/checkpoint.h"
#include "anxfsi/coupling/utils.h"
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace anxfsi::coupling
{
IqnIls::IqnIls(MPI_Comm comm, double omega_0, int reuse, double filter,
               int max_columns)
    : _comm(comm), _omega_0(omega_0), _filter(filter), _reuse(reuse),
      _max_columns(max_columns)
{
  if (max_columns < 1)
    throw std::runtime_error("IqnIls: max_columns must be >= 1");
  _state.omega = omega_0;
  _committed = _state;
}

void IqnIls::start_step()
{
  State& s = _state;
  s.iteration = 0;
  s.previous_residual.clear();
  s.previous_output.clear();
  _warned = false;
  // The step just finished becomes a past step; keep `reuse` of those.
  s.columns_per_step.insert(s.columns_per_step.begin(), 0);
  while (static_cast<int>(s.columns_per_step.size()) > _reuse + 1)
  {
    const int drop = s.columns_per_step.back();
    s.columns_per_step.pop_back();
    s.residual_differences.resize(s.residual_differences.size() - drop);
    s.output_differences.resize(s.output_differences.size() - drop);
  }
  // A restart may lower the cap.
  cap_columns();
}

void IqnIls::add_columns(std::span<const double> r,
                         std::span<const double> output)
{
  State& s = _state;
  std::vector<double> dr(r.size()), dx(r.size());
  for (std::size_t j = 0; j < r.size(); ++j)
  {
    dr[j] = r[j] - s.previous_residual[j];
    dx[j] = output[j] - s.previous_output[j];
  }
  s.residual_differences.insert(s.residual_differences.begin(), std::move(dr));
  s.output_differences.insert(s.output_differences.begin(), std::move(dx));
  ++s.columns_per_step.front();
}

void IqnIls::cap_columns()
{
  State& s = _state;
  while (columns() > _max_columns)
  {
    s.residual_differences.pop_back();
    s.output_differences.pop_back();
    // The oldest column belongs to the oldest step that still has one.
    for (std::size_t k = s.columns_per_step.size(); k-- > 0;)
      if (s.columns_per_step[k] > 0)
      {
        --s.columns_per_step[k];
        break;
      }
  }
}

std::vector<double> IqnIls::next(std::span<const double> x,
                                 std::span<const double> r)
{
  State& s = _state;
  if (s.columns_per_step.empty())
    start_step();
  std::vector<double> output(x.size());
  for (std::size_t j = 0; j < x.size(); ++j)
    output[j] = x[j] + r[j];
  // By the counter, not by the stored vector: a rank without interface
  // dofs has empty vectors but must add (empty) columns like the others.
  if (s.iteration > 0)
  {
    add_columns(r, output);
    cap_columns();
  }
  s.previous_residual.assign(r.begin(), r.end());
  s.previous_output = output;
  ++s.iteration;

  const Factorisation qr = factorise();
  std::vector<double> c = solve(qr, r);
  std::int64_t local = r.size(), unknowns = 0;
  MPI_Allreduce(&local, &unknowns, 1, MPI_INT64_T, MPI_SUM, _comm);
  _info = {std::numeric_limits<double>::quiet_NaN(), int(c.size()),
           warning(qr, unknowns)};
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

IqnIls::Factorisation IqnIls::factorise()
{
  State& s = _state;
  const std::size_t n = s.previous_residual.size();
  // Which step each column came from, to keep columns_per_step right when
  // the filter deletes columns.
  std::vector<int> step_of;
  for (std::size_t k = 0; k < s.columns_per_step.size(); ++k)
    step_of.insert(step_of.end(), s.columns_per_step[k], int(k));

  Factorisation qr;
  std::vector<std::vector<double>>& q = qr.q;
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
    qr.smallest_part = std::min(qr.smallest_part, norm / norm_0);
    q.push_back(std::move(v));
    qr.r.push_back(std::move(h));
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
  return qr;
}

std::vector<double> IqnIls::solve(const Factorisation& qr,
                                  std::span<const double> r) const
{
  // R c = -Q^T r, by back substitution (R upper triangular).
  const std::size_t m = qr.q.size();
  std::vector<double> local(m), c(m);
  for (std::size_t i = 0; i < m; ++i)
    local[i] = -std::inner_product(r.begin(), r.end(), qr.q[i].begin(), 0.0);
  MPI_Allreduce(local.data(), c.data(), m, MPI_DOUBLE, MPI_SUM, _comm);
  for (std::size_t i = m; i-- > 0;)
  {
    for (std::size_t k = i + 1; k < m; ++k)
      c[i] -= qr.r[k][i] * c[k];
    c[i] /= qr.r[i][i];
  }
  return c;
}

std::string IqnIls::warning(const Factorisation& qr, std::int64_t unknowns)
{
  if (_warned)
    return "";
  const std::int64_t m = qr.q.size();
  std::ostringstream message;
  if (2 * m >= unknowns && m > 0)
    message << "IQN-ILS uses " << m << " least-squares columns for " << unknowns
            << " interface unknowns (half or more): the system is probably "
               "ill-conditioned and the update may not converge; limit "
               "coupling.iqn_max_columns (now "
            << _max_columns << ") or coupling.iqn_reuse";
  else if (qr.smallest_part < ill_conditioned_part)
    message << "IQN-ILS least-squares system is ill-conditioned (condition "
               "number of V with unit columns >= "
            << 1 / qr.smallest_part
            << "): a column is nearly dependent on newer ones; raise "
               "coupling.iqn_filter (now "
            << _filter << ") or lower coupling.iqn_max_columns";
  _warned = !message.str().empty();
  return message.str();
}

namespace
{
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

void IqnIls::write_checkpoint(checkpoint::Writer& out,
                              const std::string& prefix,
                              std::span<const std::int64_t> nodes) const
{
  const State& s = _committed;
  out.add_integer(prefix + "iteration", s.iteration);
  out.add_scalar(prefix + "omega", s.omega);
  // (An empty dataset cannot be written.)
  out.add_integer(prefix + "steps_kept", s.columns_per_step.size());
  if (!s.columns_per_step.empty())
    out.add_vector(prefix + "columns_per_step",
                   std::vector<double>(s.columns_per_step.begin(),
                                       s.columns_per_step.end()));
  // Sizes agree on all ranks (a rank without interface nodes has empty
  // vectors but the same number of columns).
  const std::int64_t columns = s.residual_differences.size();
  out.add_integer(prefix + "columns", columns);
  if (columns > 0)
  {
    out.add_rows(prefix + "residual_differences", nodes,
                 pack(s.residual_differences, nodes.size()), 3 * columns);
    out.add_rows(prefix + "output_differences", nodes,
                 pack(s.output_differences, nodes.size()), 3 * columns);
  }
}

void IqnIls::read_checkpoint(const checkpoint::Reader& in,
                             const std::string& prefix,
                             std::span<const std::int64_t> nodes)
{
  State s;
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
  if (columns != std::accumulate(s.columns_per_step.begin(),
                                 s.columns_per_step.end(), std::int64_t(0)))
    throw std::runtime_error("IqnIls: inconsistent checkpointed columns");
  _state = std::move(s);
  _committed = _state;
}
} // namespace anxfsi::coupling
