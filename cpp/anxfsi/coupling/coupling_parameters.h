// Settings of the partitioned Dirichlet–Neumann coupling and the case
// file's [coupling] section that sets them (docs/case-files.md): read,
// defaults and checks in this one place.
#pragma once

#include <string>

namespace anxfsi::config
{
class TableReader;
}

namespace anxfsi::coupling
{
/// The interface fixed-point settings. Every member but `aitken_bound` is
/// the case key of its name in [coupling], with these defaults.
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
  /// Old columns save sub-iterations as long as the filter drops the
  /// near-dependent ones (docs/reproducing.md, "IQN-ILS: reuse and filter").
  int iqn_reuse = 8;
  /// IQN-ILS: a column is dropped when its part orthogonal to the newer
  /// columns is smaller than iqn_filter times its norm (in [0, 1)).
  double iqn_filter = 1e-3;
  /// First guess of a step: "linear" (2 d^n - d^(n-1)) or "constant" (d^n).
  std::string predictor = "linear";
  /// Aitken: |omega| is clipped to this value (0: unbounded, as the paper).
  /// Not a case key.
  double aitken_bound = 0;

  /// The keys of a case file's [coupling] section with the defaults above,
  /// validated: a bad value fails at its source (FILE:LINE:COL or the
  /// --set override). Finishing the section (unknown keys) is the
  /// caller's.
  static CouplingParameters read(config::TableReader& coupling);

  /// @throws ParameterError ("[coupling] KEY: ...") naming the key of the
  /// first invalid value
  void validate() const;
};
} // namespace anxfsi::coupling
