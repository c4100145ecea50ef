// The model interface map.
#include "anxfsi/coupling/model_fixed_point.h"
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace anxfsi::coupling
{
ModelFixedPoint::ModelFixedPoint(MPI_Comm comm, std::vector<double> eigenvalues,
                                 double beta, int seed)
    : _comm(comm), _n(eigenvalues.size()), _lambda(std::move(eigenvalues)),
      _beta(beta)
{
  if (_n == 0 || _n % 3 != 0)
    throw std::runtime_error("ModelFixedPoint: size must be a multiple of 3");
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  _local_begin = _n * rank / size;
  _local_end = _n * (rank + 1) / size;
  _v.resize(_n);
  for (std::int64_t i = 0; i < _n; ++i)
    _v[i] = std::sin(1.0 + i + 0.37 * seed) + 0.5;
  const double norm =
      std::sqrt(std::inner_product(_v.begin(), _v.end(), _v.begin(), 0.0));
  for (double& vi : _v)
    vi /= norm;
  set_load(seed);
}

std::vector<std::int64_t> ModelFixedPoint::local_nodes() const
{
  if (_local_begin % 3 != 0 || _local_end % 3 != 0)
    throw std::runtime_error("ModelFixedPoint: the local part splits a node");
  std::vector<std::int64_t> nodes;
  for (std::int64_t i = _local_begin / 3; i < _local_end / 3; ++i)
    nodes.push_back(i);
  return nodes;
}

std::vector<double> ModelFixedPoint::spread(int n, double lo, double hi)
{
  std::vector<double> lambda(n);
  for (int i = 0; i < n; ++i)
    lambda[i] = n == 1 ? lo : lo + (hi - lo) * i / (n - 1);
  return lambda;
}

std::vector<double> ModelFixedPoint::added_mass(int n, double rho)
{
  return spread(n, -rho, -rho / 20);
}

void ModelFixedPoint::set_load(int seed)
{
  _b.resize(_n);
  for (std::int64_t i = 0; i < _n; ++i)
    _b[i] = std::cos(0.3 * i + seed);
}

std::vector<double> ModelFixedPoint::gather(std::span<const double> x) const
{
  int size = 1;
  MPI_Comm_size(_comm, &size);
  std::vector<int> counts(size), offsets(size);
  for (int r = 0; r < size; ++r)
  {
    offsets[r] = _n * r / size;
    counts[r] = _n * (r + 1) / size - offsets[r];
  }
  std::vector<double> global(_n);
  MPI_Allgatherv(x.data(), x.size(), MPI_DOUBLE, global.data(), counts.data(),
                 offsets.data(), MPI_DOUBLE, _comm);
  return global;
}

std::vector<double> ModelFixedPoint::reflect(std::span<const double> y) const
{
  const double vy = std::inner_product(_v.begin(), _v.end(), y.begin(), 0.0);
  std::vector<double> out(y.begin(), y.end());
  for (std::int64_t i = 0; i < _n; ++i)
    out[i] -= 2 * vy * _v[i];
  return out;
}

void ModelFixedPoint::apply(std::span<const double> x,
                            std::span<double> y) const
{
  std::vector<double> g = reflect(gather(x));
  for (std::int64_t i = 0; i < _n; ++i)
    g[i] *= _lambda[i];
  g = reflect(g);
  for (std::int64_t i = _local_begin; i < _local_end; ++i)
  {
    const double xi = x[i - _local_begin];
    y[i - _local_begin] = g[i] + _b[i] + _beta * std::tanh(xi);
  }
}

std::vector<double> ModelFixedPoint::affine_fixed_point() const
{
  // x = H diag(1 / (1 - lambda)) H b.
  std::vector<double> g = reflect(_b);
  for (std::int64_t i = 0; i < _n; ++i)
    g[i] /= 1 - _lambda[i];
  g = reflect(g);
  return {g.begin() + _local_begin, g.begin() + _local_end};
}
} // namespace anxfsi::coupling
