// Breathing oscillation of the thick spherical shell (octant) after a
// sudden small internal pressure: period against the linearised radial
// mode of a thick elastic sphere, and the numerical damping of BDF2 per
// period (amplitude and energy) against its discrete prediction.
// ctest-libs: anxfsi_solid anxfsi_meshing
// ctest-timeout: 300
#include "anxfsi/core/tagged_mesh.h"
#include "anxfsi/solid/hyperelasticity.h"
#include "anxfsi/solid/wall_quantities.h"
#include "meshing/spherical_shell.h"
#include <cmath>
#include <complex>
#include <gtest/gtest.h>
#include <iomanip>
#include <iostream>

using namespace anxfsi;

namespace
{
constexpr double a = 2.2e-3, b = 2.4e-3; // inner, outer radius [m]
constexpr double E = 0.69e6, nu = 0.45, rho = 1200;
constexpr double load = 10.0; // Pa: small, so the linear mode applies
const double pi = std::acos(-1.0);

/// Lowest radial (breathing) frequency [rad/s] of a linear elastic thick
/// spherical shell with free surfaces: u(r) = A j1(kr) + B y1(kr),
/// k = omega / c_p, c_p^2 = (lambda + 2 mu) / rho, and
/// sigma_rr = (lambda + 2 mu) u' + 2 lambda u / r = 0 at r = a and r = b,
/// i.e. det [[s_j(a), s_y(a)], [s_j(b), s_y(b)]] = 0. lambda, mu are the
/// tangent moduli of the hyperelastic law at J = 1 (U''(1) = kappa).
double breathing_frequency()
{
  const double mu = E / (2 * (1 + nu));
  const double lambda = E * nu / ((1 + nu) * (1 - 2 * nu));
  const double M = lambda + 2 * mu;
  const double c = std::sqrt(M / rho);
  auto stress = [&](double k, double r, bool second)
  {
    const double x = k * r;
    const double f0 = second ? -std::cos(x) / x : std::sin(x) / x;
    const double f1 = second ? -std::cos(x) / (x * x) - std::sin(x) / x
                             : std::sin(x) / (x * x) - std::cos(x) / x;
    return M * k * (f0 - 2 * f1 / x) + 2 * lambda * f1 / r;
  };
  auto det = [&](double omega)
  {
    const double k = omega / c;
    return stress(k, a, false) * stress(k, b, true) -
           stress(k, a, true) * stress(k, b, false);
  };
  // Bracket the first root above a tenth of the thin-shell estimate
  // omega^2 = 2 E / (rho R^2 (1 - nu)), R the mid-surface radius.
  const double R = (a + b) / 2;
  const double thin = std::sqrt(2 * E / (rho * R * R * (1 - nu)));
  double lo = 0.1 * thin, hi = lo;
  while (det(lo) * det(hi + 0.01 * thin) > 0)
    hi += 0.01 * thin;
  hi += 0.01 * thin;
  lo = hi - 0.01 * thin;
  for (int k = 0; k < 200; ++k)
  {
    const double mid = (lo + hi) / 2;
    (det(lo) * det(mid) <= 0 ? hi : lo) = mid;
  }
  std::cout << "thin-shell estimate omega = " << thin
            << " rad/s; thick-shell breathing mode omega = " << lo
            << " rad/s\n";
  return lo;
}

/// BDF2 on du/dt = v, dv/dt = -omega^2 u: the principal root z of
/// (3/2 - i theta) z^2 - 2 z + 1/2 = 0, theta = omega dt. Returns (|z|^n,
/// period ratio) per period of n = 2 pi / arg(z) steps.
std::pair<double, double> bdf2_prediction(double theta)
{
  const std::complex<double> A(1.5, -theta);
  const std::complex<double> root =
      (2.0 + std::sqrt(std::complex<double>(4.0) - 2.0 * A)) / (2.0 * A);
  const double steps_per_period = 2 * pi / std::arg(root);
  return {std::pow(std::abs(root), steps_per_period),
          steps_per_period * theta / (2 * pi)};
}

TaggedMesh shell(double mesh_size_mm)
{
  TetMesh serial;
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0)
  {
    meshing::SphericalShellOptions options;
    options.mesh_size = mesh_size_mm;
    serial = meshing::spherical_shell(options);
  }
  return distribute(MPI_COMM_WORLD, serial, 1e-3);
}

solid::SolidParameters parameters()
{
  solid::SolidParameters p;
  p.material_constants["youngs_modulus"] = {{tags::aneurysm, E}};
  p.poisson_ratio = nu;
  p.density = rho;
  p.clamped_facets = {};
  p.newton_monitor = false;
  p.newton_rtol = 1e-10;
  return p;
}

struct Oscillation
{
  double period = 0;          ///< mean over the periods observed [s]
  double amplitude_ratio = 0; ///< successive maxima of u - u_static
  double energy_ratio = 0;    ///< (E - E_static) one period apart
  int newton_iterations = 0;
};

Oscillation oscillate(const TaggedMesh& mesh, double dt, int steps)
{
  // Equilibrium under the load: the centre of the oscillation.
  solid::Hyperelasticity statics(mesh, parameters());
  solid::Hyperelasticity dynamics(mesh, parameters());
  for (auto* wall : {&statics, &dynamics})
  {
    for (int axis = 0; axis < 3; ++axis)
      wall->add_symmetry_plane(axis);
    wall->set_pressure(load);
  }
  statics.solve_static();
  solid::WallQuantities qs(statics), qd(dynamics);
  const double u_static = qs.mean_radial_displacement();
  const double V0 = qd.lumen_volume();
  // Total energy with the pressure's potential -p (V - V0), constant for
  // the exact dynamics.
  auto energy = [&](solid::WallQuantities& q)
  {
    return q.kinetic_energy() + q.strain_energy() -
           load * (q.lumen_volume() - V0);
  };
  const double energy_static = energy(qs);

  Oscillation result;
  std::vector<double> u{0.0}, e{energy(qd) - energy_static};
  for (int n = 0; n < steps; ++n)
  {
    result.newton_iterations += dynamics.step(n * dt, dt).iterations;
    u.push_back(qd.mean_radial_displacement() - u_static);
    e.push_back(energy(qd) - energy_static);
  }
  // Upward crossings of the static value (linear interpolation) and maxima.
  std::vector<double> crossings, maxima, maxima_energy;
  for (std::size_t n = 1; n < u.size(); ++n)
  {
    if (u[n - 1] < 0 && u[n] >= 0)
      crossings.push_back(dt * (n - 1 + u[n - 1] / (u[n - 1] - u[n])));
    if (n + 1 < u.size() && u[n] > u[n - 1] && u[n] >= u[n + 1] && u[n] > 0)
    {
      // Peak of the parabola through the three samples: sampling the
      // maximum at a step would bias the decay by O(dt^2).
      const double curvature = u[n - 1] - 2 * u[n] + u[n + 1];
      const double shift = 0.5 * (u[n - 1] - u[n + 1]) / curvature;
      maxima.push_back(u[n] - 0.25 * (u[n - 1] - u[n + 1]) * shift);
      maxima_energy.push_back(
          e[n] + shift * (0.5 * (e[n + 1] - e[n - 1]) +
                          0.5 * shift * (e[n + 1] - 2 * e[n] + e[n - 1])));
    }
  }
  EXPECT_GE(crossings.size(), 3u);
  EXPECT_GE(maxima.size(), 3u);
  if (crossings.size() < 3 || maxima.size() < 3)
    return result;
  result.period =
      (crossings.back() - crossings.front()) / (crossings.size() - 1);
  result.amplitude_ratio =
      std::pow(maxima.back() / maxima.front(), 1.0 / (maxima.size() - 1));
  result.energy_ratio = std::pow(maxima_energy.back() / maxima_energy.front(),
                                 1.0 / (maxima.size() - 1));
  return result;
}
} // namespace

TEST(SolidDynamics, BreathingPeriodAndBdf2Damping)
{
  const double omega = breathing_frequency();
  const double period = 2 * pi / omega;
  TaggedMesh mesh = shell(0.2);
  std::cout << "reference period T = " << period * 1e3 << " ms\n"
            << "steps/T, period [ms], rel. error, BDF2 period factor, "
               "spatial error, amplitude ratio/T, BDF2 predicted, energy "
               "ratio/T, Newton its/step\n";
  std::vector<double> errors;
  for (int steps_per_period : {20, 40})
  {
    const double dt = period / steps_per_period;
    const Oscillation o = oscillate(mesh, dt, 4 * steps_per_period);
    errors.push_back(std::abs(o.period - period) / period);
    // BDF2 lengthens the period by a known factor; what is left is the
    // spatial error of the mesh (its own omega_h), the same for both dt.
    const double period_ratio = bdf2_prediction(omega * dt).second;
    const double spatial = o.period / (period * period_ratio) - 1;
    const double omega_h = omega / (1 + spatial);
    const double decay = bdf2_prediction(omega_h * dt).first;
    std::cout << std::setw(4) << steps_per_period << std::setw(11)
              << o.period * 1e3 << std::setw(11) << errors.back()
              << std::setw(11) << period_ratio << std::setw(13) << spatial
              << std::setw(11) << o.amplitude_ratio << std::setw(11) << decay
              << std::setw(11) << o.energy_ratio << std::setw(8)
              << double(o.newton_iterations) / (4 * steps_per_period) << "\n";
    EXPECT_LT(std::abs(spatial), 5e-3);
    // BDF2's damping per period, measured against its discrete prediction.
    EXPECT_NEAR(o.amplitude_ratio, decay, 0.02 * (1 - decay));
    // The energy also holds the (faster damped) thickness modes the step
    // load excites, so it follows amplitude^2 less closely; it must never
    // grow.
    EXPECT_LT(o.energy_ratio, 1.0);
    EXPECT_NEAR(o.energy_ratio, decay * decay, 0.1 * (1 - decay * decay));
  }
  EXPECT_LT(errors[1], errors[0]);
  EXPECT_LT(errors[1], 0.01);
}
