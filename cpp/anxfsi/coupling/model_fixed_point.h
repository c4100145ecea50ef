// A model of the interface map S(F(.)) with a chosen spectrum, for testing
// and benchmarking the accelerators without fluid or solid solvers.
#pragma once

#include <cstdint>
#include <mpi.h>
#include <span>
#include <vector>

namespace anxfsi::coupling
{
/// y = G x + b + beta tanh(x) (componentwise) on a vector of n = 3 N
/// entries (N "nodes") split in contiguous blocks over the ranks. G = H
/// diag(lambda) H with H a Householder reflection, so its eigenvalues are
/// exactly lambda. Dirichlet–Neumann coupling with strong added mass has
/// eigenvalues of S(F) that are negative and can exceed 1 in modulus;
/// `added_mass(n, rho)` spreads them over [-rho, -rho / 20].
class ModelFixedPoint
{
public:
  /// @param[in] comm communicator over which the vector is split
  /// @param[in] eigenvalues lambda (size n, a multiple of 3)
  /// @param[in] beta strength of the nonlinear term (0: affine map)
  /// @param[in] seed varies H and b deterministically
  ModelFixedPoint(MPI_Comm comm, std::vector<double> eigenvalues,
                  double beta = 0, int seed = 0);

  /// Eigenvalues evenly spread over [lo, hi].
  static std::vector<double> spread(int n, double lo, double hi);
  /// The added-mass-like spectrum with spectral radius rho.
  static std::vector<double> added_mass(int n, double rho);

  /// y = G x + b + beta tanh(x), local parts. Collective.
  void apply(std::span<const double> x, std::span<double> y) const;

  /// The fixed point of the affine map (beta = 0), local part.
  std::vector<double> affine_fixed_point() const;

  /// Change b (a new "time step" with the same operator).
  void set_load(int seed);

  std::size_t local_size() const { return _local_end - _local_begin; }
  std::int64_t num_nodes() const { return _n / 3; }
  /// The global indices of the local nodes (3 values each), as
  /// InterfaceMap::owned_solid_nodes for checkpoints.
  /// @throws std::runtime_error if the local part splits a node
  std::vector<std::int64_t> local_nodes() const;

private:
  std::vector<double> gather(std::span<const double> x) const;
  /// H y for a global vector.
  std::vector<double> reflect(std::span<const double> y) const;

  MPI_Comm _comm;
  std::int64_t _n, _local_begin, _local_end;
  std::vector<double> _lambda, _v, _b; // global (n is small)
  double _beta;
};
} // namespace anxfsi::coupling
