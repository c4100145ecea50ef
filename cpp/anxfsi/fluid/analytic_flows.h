// Exact and reference solutions of fully developed flow in a straight tube
// of radius R along z, used by the fluid verification tests and benchmark.
#pragma once

#include "anxfsi/fluid/fluid_parameters.h"
#include <vector>

namespace anxfsi::fluid
{
/// The constants of the Carreau-Yasuda law (forms/laws/fluid/
/// carreau_yasuda.py): mu(g) = mu_inf + (mu_0 - mu_inf) (1 + (lambda
/// g)^a)^((n - 1)/a), g = sqrt(2 D:D + shear_rate_floor^2).
struct CarreauYasuda
{
  double mu_0;             ///< zero-shear viscosity [Pa s]
  double mu_inf;           ///< infinite-shear viscosity [Pa s]
  double lambda;           ///< relaxation time [s]
  double n;                ///< power-law index [-]
  double a;                ///< Yasuda exponent [-]
  double shear_rate_floor; ///< regularisation at rest [1/s]
  /// The constants of p's law, which must be "carreau_yasuda".
  static CarreauYasuda of(const FluidParameters& p);
};

/// Steady Newtonian Poiseuille flow carrying flow rate Q [m^3/s].
struct PoiseuilleFlow
{
  double radius;    ///< R [m]
  double mu;        ///< viscosity [Pa s]
  double flow_rate; ///< Q [m^3/s]

  /// Axial velocity [m/s] at distance r from the axis.
  double velocity(double r) const;
  /// |WSS| = 4 mu Q / (pi R^3) [Pa].
  double wall_shear_stress() const;
  /// Pressure drop over a length L [Pa]: 8 mu L Q / (pi R^4).
  double pressure_drop(double length) const;
};

/// Womersley flow driven by the axial pressure gradient
/// -dp/dz = A cos(omega t) (fluid started infinitely long ago).
class WomersleyFlow
{
public:
  /// @param[in] radius R [m]
  /// @param[in] rho density [kg/m^3]
  /// @param[in] mu viscosity [Pa s]
  /// @param[in] period T = 2 pi / omega [s]
  /// @param[in] amplitude A [Pa/m]
  WomersleyFlow(double radius, double rho, double mu, double period,
                double amplitude);
  /// Axial velocity [m/s] at distance r from the axis and time t.
  double velocity(double r, double t) const;
  /// Flow rate [m^3/s] at time t.
  double flow_rate(double t) const;
  /// Womersley number alpha = R sqrt(omega rho / mu).
  double womersley_number() const { return _alpha; }
  /// -dp/dz [Pa/m] at time t.
  double pressure_gradient(double t) const;
  /// Axial WSS [Pa] at time t, -mu du/dr at r = R (the fluid's shear on
  /// the wall, positive along +z).
  double wall_shear_stress(double t) const;

private:
  double _radius, _rho, _mu, _omega, _amplitude, _alpha;
};

/// Fully developed Carreau-Yasuda tube flow carrying flow rate Q, solved in
/// 1D to high accuracy: mu(g) g = G r / 2 gives the shear rate g(r) for the
/// pressure gradient G, u(r) integrates g from the wall, and G is found by
/// bisection on Q(G). The regularised shear rate sqrt(g^2 + floor^2) is
/// used as in the finite element forms.
class CarreauTubeFlow
{
public:
  /// @param[in] law Carreau-Yasuda parameters
  /// @param[in] radius R [m]
  /// @param[in] flow_rate Q [m^3/s]
  /// @param[in] num_points radial resolution of the reference
  CarreauTubeFlow(const CarreauYasuda& law, double radius, double flow_rate,
                  int num_points = 20001);
  /// Axial velocity [m/s] at distance r from the axis.
  double velocity(double r) const;
  double centreline_velocity() const { return _u.front(); }
  /// |WSS| = G R / 2 [Pa].
  double wall_shear_stress() const { return 0.5 * _gradient * _radius; }
  /// G = -dp/dz [Pa/m].
  double pressure_gradient() const { return _gradient; }

private:
  double _radius, _gradient = 0;
  std::vector<double> _u; // on the uniform radial grid
};
} // namespace anxfsi::fluid
