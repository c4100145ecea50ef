// Bad input to the wall solver fails early with a message naming the
// parameter, and an inverted element stops the solve with a message naming
// the step.
// ctest-libs: anxfsi_solid
#include "anxfsi/core/tags.h"
#include "anxfsi/solid/hyperelasticity.h"
#include "test_solid_box.h"
#include <dolfinx/mesh/generation.h>
#include <dolfinx/mesh/utils.h>
#include <gtest/gtest.h>
#include <iostream>
#include <numeric>
#include <xtensor/xview.hpp>

using namespace anxfsi;

namespace
{
/// The message of the std::runtime_error `f` throws ("" if none).
template <typename F>
std::string error_of(F&& f)
{
  try
  {
    f();
  }
  catch (const std::runtime_error& e)
  {
    std::cout << "  rejected: " << e.what() << "\n";
    return e.what();
  }
  return "";
}
} // namespace

TEST(SolidInput, RejectsOutOfRangeParameters)
{
  auto with = [](auto change)
  {
    solid::SolidParameters p;
    change(p);
    return error_of([&] { p.validate(); });
  };
  EXPECT_EQ(with([](auto&) {}), ""); // the defaults are valid
  EXPECT_NE(
      with([](auto& p)
           { p.material_constants["youngs_modulus"][tags::aneurysm] = -1e5; })
          .find("youngs_modulus.aneurysm"),
      std::string::npos);
  EXPECT_NE(with([](auto& p)
                 { p.material_constants["youngs_modulus"][tags::artery] = 0; })
                .find("youngs_modulus.artery"),
            std::string::npos);
  for (double nu : {0.5, 0.7, -1.0, -1.5})
    EXPECT_NE(
        with([nu](auto& p) { p.poisson_ratio = nu; }).find("poisson_ratio"),
        std::string::npos)
        << "nu = " << nu;
  EXPECT_EQ(with([](auto& p) { p.poisson_ratio = 0.4999; }), "");
  EXPECT_EQ(with([](auto& p) { p.poisson_ratio = -0.99; }), "");
  EXPECT_NE(with([](auto& p) { p.density = -1; }).find("density"),
            std::string::npos);
  EXPECT_NE(with([](auto& p) { p.bdf_order = 3; }).find("bdf_order"),
            std::string::npos);
}

TEST(SolidInput, ConstructorValidatesAndNeedsModulusPerTag)
{
  solid::SolidParameters p;
  p.poisson_ratio = 0.5;
  EXPECT_NE(
      error_of([&]
               { solid::Hyperelasticity(artery_box(MPI_COMM_WORLD, 2), p); })
          .find("poisson_ratio"),
      std::string::npos);
  p.poisson_ratio = 0.45;
  p.material_constants["youngs_modulus"] = {
      {tags::aneurysm, 1e6}}; // the box cells are `artery`
  EXPECT_NE(
      error_of([&]
               { solid::Hyperelasticity(artery_box(MPI_COMM_WORLD, 2), p); })
          .find("cell tag 3 (artery)"),
      std::string::npos);
}

TEST(SolidInput, InvertedElementStopsTheStep)
{
  solid::SolidParameters p;
  p.material_constants["youngs_modulus"] = {{tags::artery, 1e6}};
  p.clamped_facets = {};
  p.newton_monitor = false;
  solid::Hyperelasticity wall(artery_box(MPI_COMM_WORLD, 3), p);
  // u_x = -2 X turns x into -x on the boundary: the boundary cells invert.
  wall.prescribe_displacement(
      tags::exterior,
      [](const xt::xtensor<double, 2>& X)
      {
        xt::xarray<double> u = xt::zeros<double>({std::size_t(3), X.shape(1)});
        xt::row(u, 0) = -2.0 * xt::row(X, 0);
        return u;
      });
  const std::string message = error_of([&] { wall.step(0.0, 1e-4); });
  EXPECT_NE(message.find("solid step 1"), std::string::npos) << message;
  EXPECT_NE(message.find("inverted element"), std::string::npos) << message;
  EXPECT_NE(message.find("det F"), std::string::npos) << message;
}
