// ctest-ranks: 1 2
// ctest-timeout: 300
// ctest-libs: anxfsi_fluid anxfsi_core anxfsi_meshing
//
// Womersley flow in a straight tube (exact inlet profile, zero outlet
// pressure): centreline velocity against the Bessel solution over a period,
// and the observed time orders of BDF1 and BDF2 (Newton) and of the
// semi-implicit BDF2 scheme against a temporal reference on a fixed mesh.
#include "anxfsi/fluid/analytic_flows.h"
#include "anxfsi/fluid/navier_stokes.h"
#include "anxfsi/fluid/point_probe.h"
#include "test_fluid_tube.h"
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>

using namespace anxfsi;
using namespace anxfsi::fluid;

namespace
{
constexpr double radius = 1e-3, length = 3e-3, rho = 1000, mu = 0.004;
constexpr double period = 0.25, amplitude = 2500; // [s], [Pa/m]; alpha ~ 2.5
const WomersleyFlow exact(radius, rho, mu, period, amplitude);

void fill_exact(double t, NavierStokes::Function& g)
{
  g.interpolate(
      [t](auto&& x) -> xt::xarray<PetscScalar>
      {
        xt::xarray<PetscScalar> v = xt::zeros_like(x);
        for (std::size_t i = 0; i < x.shape(1); ++i)
          v(2, i) = exact.velocity(std::hypot(x(0, i), x(1, i)), t);
        return v;
      });
}

FluidParameters parameters(int bdf_order,
                           FluidScheme scheme = FluidScheme::newton)
{
  FluidParameters p;
  p.scheme = scheme;
  p.set_viscosity_law("newtonian", {{"viscosity", mu}});
  p.rho = rho;
  p.bdf_order = bdf_order;
  // The exact solution reverses at the outlet: backflow stabilisation
  // would make it inexact, and u.grad u = 0 needs none.
  p.outlet.backflow_beta = 0;
  p.newton_rtol = 1e-10;
  return p;
}

/// Start from the exact field at t = 0 and run to t_end; the velocity.
std::vector<double> run(const TaggedMesh& tube, FluidParameters p, double dt,
                        double t_end)
{
  NavierStokes solver(tube, p);
  solver.set_inlet_velocity(fill_exact);
  NavierStokes::Function u0(solver.velocity_space());
  fill_exact(0.0, u0);
  solver.set_velocity(u0);
  const int steps = std::lround(t_end / dt);
  for (int k = 1; k <= steps; ++k)
    solver.step(k * dt, dt);
  auto a = solver.velocity()->x()->array();
  return {a.begin(), a.end()};
}

/// Relative l2 difference of two nodal vectors over the owned dofs.
double difference(const std::vector<double>& a, const std::vector<double>& b,
                  std::size_t owned)
{
  double s[2] = {0, 0};
  for (std::size_t i = 0; i < owned; ++i)
  {
    s[0] += (a[i] - b[i]) * (a[i] - b[i]);
    s[1] += b[i] * b[i];
  }
  MPI_Allreduce(MPI_IN_PLACE, s, 2, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  return std::sqrt(s[0] / s[1]);
}

const char* scheme_name(FluidScheme s)
{
  return s == FluidScheme::newton ? "newton" : "semi_implicit";
}

class FluidWomersleyScheme : public testing::TestWithParam<FluidScheme>
{
};

/// The temporal reference of the order tests: Newton BDF2 at dt = T/640
/// with a fixed stabilisation time scale (computed once).
const std::vector<double>& temporal_reference(const TaggedMesh& tube,
                                              FluidParameters p, double t_end)
{
  static std::vector<double> reference;
  if (reference.empty())
    reference = run(tube, p, period / 640, t_end);
  return reference;
}

FluidParameters fixed_stabilisation(int order, FluidScheme scheme)
{
  FluidParameters p = parameters(order, scheme);
  p.stabilisation_dt = period / 100; // same discrete space problem for all dt
  return p;
}
} // namespace

INSTANTIATE_TEST_SUITE_P(Schemes, FluidWomersleyScheme,
                         testing::Values(FluidScheme::newton,
                                         FluidScheme::semi_implicit),
                         [](const auto& info)
                         { return std::string(scheme_name(info.param)); });

TEST_P(FluidWomersleyScheme, CentrelineVelocityOverAPeriod)
{
  TaggedMesh tube = fluid_tube(radius, length, radius / 4);
  NavierStokes solver(tube, parameters(2, GetParam()));
  solver.set_inlet_velocity(fill_exact);
  NavierStokes::Function u0(solver.velocity_space());
  fill_exact(0.0, u0);
  solver.set_velocity(u0);
  PointProbe centre(tube.mesh, {{0.0, 0.0, 0.5 * length}});
  const int steps = 40;
  const double dt = period / steps;
  double u_amplitude = 0, max_error = 0, q_amplitude = 0, q_error = 0;
  int newton = 0, krylov = 0;
  for (int k = 1; k <= steps; ++k)
  {
    const double t = k * dt;
    const StepReport r = solver.step(t, dt);
    newton += r.newton_iterations;
    krylov += r.krylov_iterations;
    const double u_h = centre.evaluate(*solver.velocity())[2];
    const double u_ex = exact.velocity(0.0, t);
    u_amplitude = std::max(u_amplitude, std::abs(u_ex));
    max_error = std::max(max_error, std::abs(u_h - u_ex));
    q_amplitude = std::max(q_amplitude, std::abs(exact.flow_rate(t)));
    q_error = std::max(q_error, std::abs(r.q_out - exact.flow_rate(t)));
    if (root() && k % 5 == 0)
      std::printf("t = %.4f  u_c = %+.5f (exact %+.5f) m/s  Q_out = %+.4e "
                  "(exact %+.4e) m^3/s\n",
                  t, u_h, u_ex, r.q_out, exact.flow_rate(t));
  }
  if (root())
    std::printf("%s: alpha = %.2f dofs = %ld: max |u_c error| / max |u_c| = "
                "%.3e, max |Q error| / max |Q| = %.3e; linear solves/step "
                "%.1f, Krylov/solve %.1f\n",
                scheme_name(GetParam()), exact.womersley_number(),
                static_cast<long>(solver.num_dofs()), max_error / u_amplitude,
                q_error / q_amplitude, double(newton) / steps,
                double(krylov) / newton);
  // h = R/4 gives 3.4% L2 velocity error in steady Poiseuille (same mesh
  // family); the centreline is smoother than the mean.
  EXPECT_LT(max_error / u_amplitude, 0.03);
  EXPECT_LT(q_error / q_amplitude, 0.03);
}

TEST(FluidWomersley, TimeOrdersOfBdf1AndBdf2)
{
  TaggedMesh tube = fluid_tube(radius, length, radius / 2);
  const double t_end = period / 4;
  auto fixed = [](int order)
  { return fixed_stabilisation(order, FluidScheme::newton); };
  const std::vector<double>& reference =
      temporal_reference(tube, fixed(2), t_end);
  NavierStokes probe(tube, fixed(1));
  const std::size_t owned =
      probe.velocity_space()->dofmap()->index_map->size_local() * 3;
  double order[3] = {0, 0, 0};
  for (int bdf : {1, 2})
  {
    std::vector<double> e;
    for (int n : {20, 40, 80})
      e.push_back(difference(run(tube, fixed(bdf), period / n, t_end),
                             reference, owned));
    for (std::size_t k = 0; k < e.size(); ++k)
      if (root())
        std::printf("BDF%d dt = T/%d: |u - u_ref|/|u_ref| = %.3e  order %.2f\n",
                    bdf, 20 << k, e[k], k ? std::log2(e[k - 1] / e[k]) : 0.0);
    order[bdf] = std::log2(e[1] / e[2]);
  }
  EXPECT_NEAR(order[1], 1.0, 0.15);
  EXPECT_NEAR(order[2], 2.0, 0.2);
}

TEST(FluidWomersley, TimeOrderOfSemiImplicitBdf2)
{
  // Against the Newton reference: the extrapolated scheme converges to the
  // same time-continuous solution, at second order.
  TaggedMesh tube = fluid_tube(radius, length, radius / 2);
  const double t_end = period / 4;
  const std::vector<double>& reference = temporal_reference(
      tube, fixed_stabilisation(2, FluidScheme::newton), t_end);
  NavierStokes probe(tube, parameters(2));
  const std::size_t owned =
      probe.velocity_space()->dofmap()->index_map->size_local() * 3;
  std::vector<double> e;
  for (int n : {20, 40, 80})
    e.push_back(
        difference(run(tube, fixed_stabilisation(2, FluidScheme::semi_implicit),
                       period / n, t_end),
                   reference, owned));
  for (std::size_t k = 0; k < e.size(); ++k)
    if (root())
      std::printf("semi-implicit BDF2 dt = T/%d: |u - u_ref|/|u_ref| = %.3e  "
                  "order %.2f\n",
                  20 << k, e[k], k ? std::log2(e[k - 1] / e[k]) : 0.0);
  const double order = std::log2(e[1] / e[2]);
  if (root())
    std::printf("observed order of semi-implicit BDF2 (T/40 -> T/80): %.2f\n",
                order);
  EXPECT_GE(order, 1.8);
}
