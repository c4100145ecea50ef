// Exact fully developed tube flows of the power-law and Casson fluids
// (forms/laws/fluid/power_law.py, casson.py) carrying a flow rate Q: the
// references of tests/test_fluid_laws_tube.cpp. The shear stress is
// tau(r) = tau_w r / R; each law's mu(g) g = tau gives g(r) and u(r) by
// integration from the wall.
#pragma once

#include <cmath>
#include <numbers>

namespace anxfsi::fluid
{
/// mu = K g^(n - 1): u(r) = U (3n + 1)/(n + 1) (1 - (r/R)^((n + 1)/n)),
/// U = Q / (pi R^2).
struct PowerLawTubeFlow
{
  double K, n, radius, flow_rate;

  double mean_velocity() const
  {
    return flow_rate / (std::numbers::pi * radius * radius);
  }
  double velocity(double r) const
  {
    return mean_velocity() * (3 * n + 1) / (n + 1) *
           (1 - std::pow(r / radius, (n + 1) / n));
  }
};

/// Casson, sqrt(tau) = sqrt(tau_y) + sqrt(mu_c g) where tau > tau_y, a
/// plug of radius r_p = R tau_y / tau_w inside. With k = tau_w / R:
/// u(r) = ((k/2)(R^2 - r^2) - (4/3) sqrt(tau_y k)(R^1.5 - r^1.5)
///         + tau_y (R - r)) / mu_c for r >= r_p, u(r_p) in the plug;
/// tau_w from Q by bisection on Q(tau_w).
class CassonTubeFlow
{
public:
  CassonTubeFlow(double tau_y, double mu_c, double radius, double flow_rate)
      : _tau_y(tau_y), _mu_c(mu_c), _radius(radius)
  {
    // Q grows with tau_w; it is 0 at tau_w = tau_y.
    double lo = tau_y, hi = tau_y + 1.0;
    while (rate(hi) < flow_rate)
      hi *= 2;
    for (int i = 0; i < 200; ++i)
    {
      _k = 0.5 * (lo + hi) / radius;
      (rate(_k * radius) < flow_rate ? lo : hi) = _k * radius;
    }
  }
  double wall_shear_stress() const { return _k * _radius; }
  double plug_radius() const { return _tau_y / _k; }
  double velocity(double r) const
  {
    return profile(_k, std::max(r, _tau_y / _k));
  }

private:
  double profile(double k, double r) const
  {
    const double R = _radius;
    return (0.5 * k * (R * R - r * r) -
            4.0 / 3.0 * std::sqrt(_tau_y * k) *
                (std::pow(R, 1.5) - std::pow(r, 1.5)) +
            _tau_y * (R - r)) /
           _mu_c;
  }
  /// Q(tau_w) = 2 pi int_0^R u r dr (Simpson, 2000 intervals).
  double rate(double tau_w) const
  {
    const double k = tau_w / _radius, r_p = _tau_y / k;
    const int n = 2000;
    const double dr = _radius / n;
    double sum = 0;
    for (int i = 0; i <= n; ++i)
    {
      const double r = i * dr;
      const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
      sum += w * profile(k, std::max(r, r_p)) * r;
    }
    return 2 * std::numbers::pi * sum * dr / 3;
  }

  double _tau_y, _mu_c, _radius, _k = 0;
};
} // namespace anxfsi::fluid
