// Settings of the partitioned Dirichlet–Neumann coupling and the case
// file's [coupling] section that sets them (docs/case-files.md): read,
// defaults and checks in this one place.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace anxfsi::config
{
class TableReader;
}

namespace anxfsi::coupling
{
/// The interface fixed-point accelerator (InterfaceAccelerator).
enum class CouplingMethod
{
  aitken,   ///< Aitken dynamic relaxation, the paper's (AitkenRelaxation)
  iqn_ils,  ///< interface quasi-Newton, least squares (IqnIls)
  constant, ///< constant under-relaxation (ConstantRelaxation)
};

/// First guess of a step's interface displacement (predict_displacement).
enum class Predictor
{
  linear,   ///< 2 d^n - d^(n-1)
  constant, ///< d^n
};

/// The case-file names of the choices, in the order messages list them.
const std::vector<std::pair<std::string, CouplingMethod>>& coupling_methods();
const std::vector<std::pair<std::string, Predictor>>& predictors();
const char* to_string(CouplingMethod method);
const char* to_string(Predictor predictor);
/// The method of a case-file name.
/// @throws std::runtime_error for a name that is none
CouplingMethod coupling_method(const std::string& name);

/// The interface fixed-point settings. Every member but `aitken_bound` is
/// the case key of its name in [coupling], with these defaults.
struct CouplingParameters
{
  /// "aitken", "iqn_ils" or "constant".
  CouplingMethod method = CouplingMethod::aitken;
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
  /// IQN-ILS: most columns kept (>= 1); beyond it the oldest go first
  /// (preCICE's max-used-iterations). Above the most any documented run
  /// keeps (127: the tiny pressure-wave tube with reuse 16; 89 with the
  /// defaults), so it changes none of them: it bounds the QR's cost
  /// (~ columns^2 N) and memory when many long steps are reused.
  int iqn_max_columns = 200;
  /// First guess of a step: "linear" (2 d^n - d^(n-1)) or "constant" (d^n).
  Predictor predictor = Predictor::linear;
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
