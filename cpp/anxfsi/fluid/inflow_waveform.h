// Inlet flow rate Q(t): the benchmark's default (spec §4) or a user table.
#pragma once

#include <filesystem>
#include <vector>

namespace anxfsi::config
{
class TableReader;
}

namespace anxfsi::fluid
{
/// A flow-rate history Q(t) [m^3/s], t [s].
///
/// The benchmark default is the normalised ICA waveform of Hoi et al. 2010
/// (10-harmonic Fourier series q(s), s the phase in [0, 1)), mapped affinely
/// so that min q -> q_min and max q -> q_max, phase-shifted so that its
/// peak is at t_peak, periodic with `period`, and ramped linearly from 0 at
/// t = 0 to its value at t = ramp.
class InflowWaveform
{
public:
  /// Parameters of the default waveform; defaults are the benchmark's.
  /// The case keys of a waveform of kind "ica_fourier"
  /// ([boundary.inlet.waveform]) are named in the comments.
  struct Fourier
  {
    double q_min = 1.6398e-6; ///< [m^3/s] (3.683 kPa / R_d); key q_min
    double q_max = 4.0142e-6; ///< [m^3/s] (40 mmHg at the outlet); key q_max
    double period = 0.8;      ///< [s]; key period
    double t_peak = 1.08;     ///< time of the peak (systole) [s]; key peak_time
    double ramp = 0.2;        ///< linear ramp duration [s]; key ramp_time
    /// Shape coefficients a_k, b_k (k = 1..n) of q(s) = 1 + sum a_k
    /// cos(2 pi k s) + b_k sin(2 pi k s); empty: Hoi et al.'s ICA shape.
    /// Keys cos_coefficients, sin_coefficients.
    std::vector<double> cos_coefficients, sin_coefficients;

    /// The keys above of a waveform table with these defaults, validated:
    /// a bad value fails at its source (FILE:LINE:COL or the --set
    /// override). Finishing the table (unknown keys) is the caller's.
    static Fourier read(config::TableReader& waveform);

    /// @throws ParameterError naming the case key of the first invalid
    /// value (q_min < 0, q_max <= q_min, period <= 0, a constant shape, ...)
    void validate() const;
  };

  /// The benchmark default.
  /// @throws ParameterError if `parameters` are invalid (Fourier::validate)
  static InflowWaveform benchmark(const Fourier& parameters);
  static InflowWaveform benchmark() { return benchmark(Fourier{}); }

  /// A table read from CSV lines "t,Q" (a header line and '#' comments are
  /// skipped), linearly interpolated; Q is multiplied by `q_to_si` (1e-6
  /// for mL/s). If `periodic`, t wraps over [t_first, t_last), otherwise
  /// Q is held constant outside the table.
  /// @throws std::runtime_error naming the file if it cannot be parsed or
  /// has fewer than two rows or non-increasing times
  static InflowWaveform from_csv(const std::filesystem::path& file,
                                 double q_to_si, bool periodic);

  /// Q(t) [m^3/s].
  double operator()(double t) const;

  /// Extremes of the normalised Fourier shape (for reports and tests).
  static std::pair<double, double> fourier_shape_extremes(double* s_peak);
  static std::pair<double, double>
  fourier_shape_extremes(const Fourier& parameters, double* s_peak);

private:
  InflowWaveform() = default;
  double fourier_value(double t) const;

  bool _fourier = false;
  Fourier _parameters;
  double _q_lo = 0, _q_hi = 1, _s_peak = 0; // shape extremes, peak phase
  std::vector<double> _t, _q;               // table
  bool _periodic = false;
};
} // namespace anxfsi::fluid
