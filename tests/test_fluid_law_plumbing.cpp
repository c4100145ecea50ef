// ctest-ranks: 1
// ctest-timeout: 120
// ctest-libs: anxfsi_fluid anxfsi_core anxfsi_meshing
//
// A law file that only a build with tests has, tests/laws/fluid/
// newtonian_copy.py (forms/laws/fluid/newtonian.py under another name),
// is compiled, registered with its constants and selectable by name, and
// gives the Newtonian numbers to the last bit in every scheme: adding a
// law needs no C++ (forms/CMakeLists.txt, forms/laws/generate_laws.py).
#include "anxfsi/fluid/navier_stokes.h"
#include "anxfsi/fluid/viscosity_laws.h"
#include "test_fluid_tube.h"
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>

using namespace anxfsi;
using namespace anxfsi::fluid;

namespace
{
/// Three time steps of an accelerating inflow: the solution's values.
std::vector<PetscScalar> three_steps(const TaggedMesh& tube,
                                     const std::string& law, FluidScheme scheme,
                                     int velocity_degree)
{
  FluidParameters p;
  p.scheme = scheme;
  p.velocity_degree = velocity_degree;
  p.set_viscosity_law(law, {{"viscosity", 0.004}});
  NavierStokes solver(tube, p);
  solver.set_inflow_rate([](double t) { return 1e-7 * (1 + 100 * t); });
  const double dt = 1e-3;
  for (int n = 1; n <= 3; ++n)
  {
    EXPECT_TRUE(solver.step(n * dt, dt).converged);
  }
  auto x = solver.solution()->x()->array();
  return {x.begin(), x.end()};
}
} // namespace

TEST(FluidLawPlumbing, TestOnlyLawIsRegisteredWithItsConstants)
{
  const ViscosityLaw* copy = find_viscosity_law("newtonian_copy");
  ASSERT_NE(copy, nullptr) << "tests/laws/fluid/newtonian_copy.py was not "
                              "compiled into this build";
  EXPECT_EQ(copy->table, "fluid.newtonian_copy");
  EXPECT_EQ(copy->source, "tests/laws/fluid/newtonian_copy.py");
  ASSERT_EQ(copy->constants.size(), 1u);
  EXPECT_EQ(copy->constants[0].key, "viscosity");
  EXPECT_EQ(copy->constants[0].unit, "Pa s");
  EXPECT_EQ(copy->constants[0].default_value, 0.00345);
}

TEST(FluidLawPlumbing, TestOnlyLawGivesTheNewtonianNumbers)
{
  TaggedMesh tube = fluid_tube(1e-3, 2e-3, 0.5e-3);
  struct Scheme
  {
    FluidScheme scheme;
    int degree;
    const char* name;
  };
  for (const Scheme& s : {Scheme{FluidScheme::newton, 1, "newton"},
                          Scheme{FluidScheme::semi_implicit, 1, "semi"},
                          Scheme{FluidScheme::semi_implicit, 2, "p2_semi"}})
  {
    const auto a = three_steps(tube, "newtonian", s.scheme, s.degree);
    const auto b = three_steps(tube, "newtonian_copy", s.scheme, s.degree);
    ASSERT_EQ(a.size(), b.size());
    double norm = 0, diff = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
    {
      norm = std::max(norm, std::abs(a[i]));
      diff = std::max(diff, std::abs(a[i] - b[i]));
    }
    if (root())
      std::printf("%s: %zu values, max |up| %.6e, max difference %.3e\n",
                  s.name, a.size(), norm, diff);
    EXPECT_GT(norm, 0) << s.name;
    EXPECT_EQ(diff, 0.0) << s.name;
  }
}
