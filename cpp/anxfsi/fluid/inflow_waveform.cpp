// InflowWaveform: the Fourier default of spec §4 and CSV tables.
#include "anxfsi/fluid/inflow_waveform.h"
#include "anxfsi/core/parameter_error.h"
#include "anxfsi/core/table_reader.h"
#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace anxfsi::fluid
{
namespace
{
// Hoi et al. 2010 normalised ICA waveform (mean 1): a_k, b_k, k = 1..10.
constexpr std::array<double, 10> a_k{0.048055,  -0.185382, -0.197222, -0.047485,
                                     -0.147660, -0.065399, -0.004010, 0.002507,
                                     0.027813,  0.010782};
constexpr std::array<double, 10> b_k{0.575545,  0.250484,  0.042697,  0.035309,
                                     0.025986,  -0.079936, -0.040216, -0.033353,
                                     -0.012144, 0.014434};

/// The normalised shape q(s) = 1 + sum_k a_k cos(2 pi k s) + b_k sin(...),
/// with the user's coefficients or, when there are none, Hoi et al.'s.
class Shape
{
public:
  explicit Shape(const InflowWaveform::Fourier& p)
      : _a(p.cos_coefficients), _b(p.sin_coefficients)
  {
    if (_a.empty())
    {
      _a.assign(a_k.begin(), a_k.end());
      _b.assign(b_k.begin(), b_k.end());
    }
  }
  double operator()(double s) const
  {
    double q = 1.0;
    for (std::size_t k = 0; k < _a.size(); ++k)
    {
      const double arg = 2 * std::numbers::pi * double(k + 1) * s;
      q += _a[k] * std::cos(arg) + _b[k] * std::sin(arg);
    }
    return q;
  }

private:
  std::vector<double> _a, _b;
};
} // namespace

std::pair<double, double> InflowWaveform::fourier_shape_extremes(double* s_peak)
{
  return fourier_shape_extremes(Fourier{}, s_peak);
}

std::pair<double, double>
InflowWaveform::fourier_shape_extremes(const Fourier& parameters,
                                       double* s_peak)
{
  const Shape shape(parameters);
  // Dense sampling, then golden-section refinement of both extremes.
  constexpr int n = 20000;
  int i_min = 0, i_max = 0;
  for (int i = 1; i < n; ++i)
  {
    const double q = shape(double(i) / n);
    if (q < shape(double(i_min) / n))
      i_min = i;
    if (q > shape(double(i_max) / n))
      i_max = i;
  }
  auto refine = [&shape](double centre, double sign)
  {
    double a = centre - 1.0 / n, b = centre + 1.0 / n;
    const double g = (std::sqrt(5.0) - 1) / 2;
    for (int k = 0; k < 60; ++k)
    {
      const double c = b - g * (b - a), d = a + g * (b - a);
      if (sign * shape(c) > sign * shape(d))
        b = d;
      else
        a = c;
    }
    return 0.5 * (a + b);
  };
  const double s_min = refine(double(i_min) / n, -1.0);
  const double s_max = refine(double(i_max) / n, 1.0);
  if (s_peak)
    *s_peak = s_max;
  return {shape(s_min), shape(s_max)};
}

InflowWaveform::Fourier InflowWaveform::Fourier::read(config::TableReader& r)
{
  Fourier f;
  f.q_min = r.number("q_min", f.q_min);
  f.q_max = r.number("q_max", f.q_max);
  f.period = r.number("period", f.period);
  f.t_peak = r.number("peak_time", f.t_peak);
  f.ramp = r.number("ramp_time", f.ramp);
  f.cos_coefficients = r.numbers("cos_coefficients", {});
  f.sin_coefficients = r.numbers("sin_coefficients", {});
  r.check(f);
  return f;
}

void InflowWaveform::Fourier::validate() const
{
  const ParameterChecks check("boundary.inlet.waveform");
  check.non_negative("q_min", q_min);
  check.positive("q_max", q_max);
  check.require(q_max > q_min, "q_max", "must exceed q_min");
  check.positive("period", period);
  check.non_negative("peak_time", t_peak);
  check.non_negative("ramp_time", ramp);
  for (double c : cos_coefficients)
    check.require(std::isfinite(c), "cos_coefficients",
                  "every entry must be finite");
  for (double c : sin_coefficients)
    check.require(std::isfinite(c), "sin_coefficients",
                  "every entry must be finite");
  check.require(cos_coefficients.size() == sin_coefficients.size(),
                "sin_coefficients",
                "needs as many entries as cos_coefficients");
  const auto [lo, hi] = fourier_shape_extremes(*this, nullptr);
  check.require(hi > lo, "cos_coefficients", "the Fourier shape is constant");
}

InflowWaveform InflowWaveform::benchmark(const Fourier& parameters)
{
  parameters.validate();
  InflowWaveform w;
  w._fourier = true;
  w._parameters = parameters;
  std::tie(w._q_lo, w._q_hi) = fourier_shape_extremes(parameters, &w._s_peak);
  return w;
}

double InflowWaveform::fourier_value(double t) const
{
  const Fourier& p = _parameters;
  double s = _s_peak + (t - p.t_peak) / p.period;
  s -= std::floor(s);
  const double q = Shape(p)(s);
  return p.q_min + (q - _q_lo) / (_q_hi - _q_lo) * (p.q_max - p.q_min);
}

double InflowWaveform::operator()(double t) const
{
  if (_fourier)
  {
    const double ramp = _parameters.ramp;
    if (t < ramp)
      return std::max(t, 0.0) / ramp * fourier_value(ramp);
    return fourier_value(t);
  }
  double tt = t;
  if (_periodic)
  {
    const double span = _t.back() - _t.front();
    tt = _t.front() + std::fmod(std::fmod(t - _t.front(), span) + span, span);
  }
  if (tt <= _t.front())
    return _q.front();
  if (tt >= _t.back())
    return _q.back();
  const auto k = std::upper_bound(_t.begin(), _t.end(), tt) - _t.begin() - 1;
  const double f = (tt - _t[k]) / (_t[k + 1] - _t[k]);
  return (1 - f) * _q[k] + f * _q[k + 1];
}

InflowWaveform InflowWaveform::from_csv(const std::filesystem::path& file,
                                        double q_to_si, bool periodic)
{
  std::ifstream in(file);
  if (!in)
    throw std::runtime_error("InflowWaveform: cannot open " + file.string());
  InflowWaveform w;
  w._periodic = periodic;
  std::string line;
  int number = 0;
  while (std::getline(in, line))
  {
    ++number;
    if (line.empty() || line[0] == '#')
      continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream row(line);
    double t, q;
    if (!(row >> t >> q))
    {
      if (w._t.empty())
        continue; // header
      throw std::runtime_error("InflowWaveform: " + file.string() + ":" +
                               std::to_string(number) + ": expected t,Q");
    }
    if (!w._t.empty() && t <= w._t.back())
      throw std::runtime_error("InflowWaveform: " + file.string() + ":" +
                               std::to_string(number) +
                               ": times must increase");
    w._t.push_back(t);
    w._q.push_back(q * q_to_si);
  }
  if (w._t.size() < 2)
    throw std::runtime_error("InflowWaveform: " + file.string() +
                             " needs at least two rows");
  return w;
}
} // namespace anxfsi::fluid
