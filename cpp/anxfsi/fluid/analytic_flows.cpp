// Poiseuille, Womersley (complex Bessel series) and the 1D Carreau-Yasuda
// tube reference.
#include "anxfsi/fluid/analytic_flows.h"
#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

namespace anxfsi::fluid
{
namespace
{
using complex = std::complex<double>;
constexpr double pi = std::numbers::pi;

/// J_n(z) for n = 0, 1 by its power series: exact to round-off for the
/// |z| <~ 20 of physiological Womersley numbers.
complex bessel_j(int n, complex z)
{
  const complex q = -0.25 * z * z;
  complex term = n == 0 ? complex(1.0) : 0.5 * z;
  complex sum = term;
  for (int k = 1; k < 200; ++k)
  {
    term *= q / (double(k) * double(k + n));
    sum += term;
    if (std::abs(term) < 1e-17 * std::abs(sum))
      break;
  }
  return sum;
}

double carreau_viscosity(const CarreauYasuda& law, double g)
{
  const double gr =
      std::sqrt(g * g + law.shear_rate_floor * law.shear_rate_floor);
  return law.mu_inf + (law.mu_0 - law.mu_inf) *
                          std::pow(1 + std::pow(law.lambda * gr, law.a),
                                   (law.n - 1) / law.a);
}
} // namespace

CarreauYasuda CarreauYasuda::of(const FluidParameters& p)
{
  if (p.viscosity_model != "carreau_yasuda")
    throw std::invalid_argument("CarreauYasuda::of: the law is \"" +
                                p.viscosity_model + "\"");
  auto c = [&](const char* key) { return p.viscosity_constant(key); };
  return {c("mu_0"), c("mu_inf"), c("lambda"),
          c("n"),    c("a"),      c("shear_rate_floor")};
}

double PoiseuilleFlow::velocity(double r) const
{
  return 2 * flow_rate / (pi * radius * radius) *
         (1 - (r * r) / (radius * radius));
}
double PoiseuilleFlow::wall_shear_stress() const
{
  return 4 * mu * flow_rate / (pi * std::pow(radius, 3));
}
double PoiseuilleFlow::pressure_drop(double length) const
{
  return 8 * mu * length * flow_rate / (pi * std::pow(radius, 4));
}

WomersleyFlow::WomersleyFlow(double radius, double rho, double mu,
                             double period, double amplitude)
    : _radius(radius), _rho(rho), _mu(mu), _omega(2 * pi / period),
      _amplitude(amplitude), _alpha(radius * std::sqrt(_omega * rho / mu))
{
}

double WomersleyFlow::velocity(double r, double t) const
{
  const complex i(0, 1);
  const complex beta = std::pow(i, 1.5) * _alpha;
  const complex shape =
      1.0 - bessel_j(0, beta * r / _radius) / bessel_j(0, beta);
  return std::real(_amplitude / (i * _omega * _rho) * shape *
                   std::exp(i * _omega * t));
}

double WomersleyFlow::flow_rate(double t) const
{
  const complex i(0, 1);
  const complex beta = std::pow(i, 1.5) * _alpha;
  const complex shape =
      1.0 - 2.0 * bessel_j(1, beta) / (beta * bessel_j(0, beta));
  return std::real(_amplitude * pi * _radius * _radius / (i * _omega * _rho) *
                   shape * std::exp(i * _omega * t));
}

double WomersleyFlow::wall_shear_stress(double t) const
{
  // d/dr [1 - J0(beta r/R)/J0(beta)] = (beta/R) J1(beta r/R)/J0(beta).
  const complex i(0, 1);
  const complex beta = std::pow(i, 1.5) * _alpha;
  const complex dudr = _amplitude / (i * _omega * _rho) * beta / _radius *
                       bessel_j(1, beta) / bessel_j(0, beta);
  return -_mu * std::real(dudr * std::exp(i * _omega * t));
}

double WomersleyFlow::pressure_gradient(double t) const
{
  return _amplitude * std::cos(_omega * t);
}

CarreauTubeFlow::CarreauTubeFlow(const CarreauYasuda& law, double radius,
                                 double flow_rate, int num_points)
    : _radius(radius)
{
  if (num_points < 3 || flow_rate <= 0)
    throw std::runtime_error("CarreauTubeFlow: need Q > 0 and >= 3 points");
  const double dr = radius / (num_points - 1);
  // Shear rate from the stress balance mu(g) g = tau; mu(g) g grows with g
  // for n > 0, so bisection is safe.
  auto shear_rate = [&](double tau)
  {
    double lo = 0, hi = tau / law.mu_inf + 1;
    for (int k = 0; k < 200 && hi - lo > 1e-15 * hi; ++k)
    {
      const double mid = 0.5 * (lo + hi);
      (carreau_viscosity(law, mid) * mid < tau ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  auto profile = [&](double G)
  {
    std::vector<double> g(num_points), u(num_points, 0.0);
    for (int k = 0; k < num_points; ++k)
      g[k] = shear_rate(0.5 * G * k * dr);
    for (int k = num_points - 2; k >= 0; --k)
      u[k] = u[k + 1] + 0.5 * dr * (g[k] + g[k + 1]);
    return u;
  };
  auto rate = [&](const std::vector<double>& u)
  {
    double q = 0; // trapezoid of 2 pi r u
    for (int k = 0; k + 1 < num_points; ++k)
      q += 0.5 * dr * 2 * pi * (k * dr * u[k] + (k + 1) * dr * u[k + 1]);
    return q;
  };
  double lo = 0, hi = 1;
  while (rate(profile(hi)) < flow_rate)
    hi *= 2;
  for (int k = 0; k < 100 && hi - lo > 1e-13 * hi; ++k)
  {
    const double mid = 0.5 * (lo + hi);
    (rate(profile(mid)) < flow_rate ? lo : hi) = mid;
  }
  _gradient = 0.5 * (lo + hi);
  _u = profile(_gradient);
}

double CarreauTubeFlow::velocity(double r) const
{
  const double s = std::clamp(r / _radius, 0.0, 1.0) * (_u.size() - 1);
  const std::size_t k = std::min<std::size_t>(s, _u.size() - 2);
  const double f = s - k;
  return (1 - f) * _u[k] + f * _u[k + 1];
}
} // namespace anxfsi::fluid
