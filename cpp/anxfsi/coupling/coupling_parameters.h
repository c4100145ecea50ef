// Settings of the partitioned Dirichlet–Neumann coupling, mirroring the case
// file's [coupling] section (docs/case-files.md).
#pragma once

#include <string>

namespace anxfsi::coupling
{
/// The interface fixed-point settings. Field names and defaults follow the
/// [coupling] section of a case file; `aitken_bound` is not (yet) a case key.
struct CouplingParameters
{
  /// "aitken", "iqn_ils" or "constant".
  std::string method = "aitken";
  /// Relaxation of the first sub-iteration of a step (all of them for
  /// "constant"), in (0, 1].
  double omega = 0.1;
  /// Convergence threshold on the RMS interface residual |r| / sqrt(N)
  /// (N interface nodes), in the unit of the interface vector (m).
  double tolerance = 1e-7;
  /// Most evaluations of S(F(x)) per time step (>= 1).
  int max_iterations = 50;
  /// IQN-ILS: number of past time steps whose columns are kept (>= 0).
  /// Reuse 8 with filter 1e-3 took the tiny pressure-wave tube from 16 to
  /// 7.8 sub-iterations per step (reuse 0 / 2 / 4: 16.1 / 11.0 / 9.2; with
  /// reuse, filter 1e-8 kept near-dependent old columns: 9.7).
  int iqn_reuse = 8;
  /// IQN-ILS: a column is dropped when its part orthogonal to the newer
  /// columns is smaller than iqn_filter times its norm (in [0, 1)).
  double iqn_filter = 1e-3;
  /// First guess of a step: "linear" (2 d^n - d^(n-1)) or "constant" (d^n).
  std::string predictor = "linear";
  /// Aitken: |omega| is clipped to this value (0: unbounded, as the paper).
  double aitken_bound = 0;

  /// @throws std::runtime_error naming the key of the first invalid value
  void validate() const;
};
} // namespace anxfsi::coupling
