// A solid-only run (quasi-static ramp and a short dynamic run on the coarse
// shell octant) writes its history and XDMF output, and the ramp's end
// point equals a direct static solve.
// ctest-libs: anxfsi_solid anxfsi_meshing
#include "anxfsi/core/tagged_mesh.h"
#include "anxfsi/solid/hyperelasticity.h"
#include "anxfsi/solid/solid_run.h"
#include "anxfsi/solid/wall_quantities.h"
#include "meshing/spherical_shell.h"
#include <cmath>
#include <gtest/gtest.h>
#include <iostream>

using namespace anxfsi;

namespace
{
TaggedMesh coarse_shell()
{
  TetMesh serial;
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0)
  {
    meshing::SphericalShellOptions options;
    options.mesh_size = 0.2;
    serial = meshing::spherical_shell(options);
  }
  return distribute(MPI_COMM_WORLD, serial, 1e-3);
}

solid::SolidRunSettings settings(const std::string& analysis)
{
  solid::SolidRunSettings s;
  s.solid.material_constants["youngs_modulus"] = {{tags::aneurysm, 0.69e6}};
  s.solid.clamped_facets = {};
  s.solid.newton_monitor = false;
  s.analysis = analysis;
  s.symmetry_planes = {0, 1, 2};
  s.output_directory = std::filesystem::path(ANXFSI_BINARY_DIR) / "tests" /
                       "solid_run" / analysis;
  return s;
}
} // namespace

TEST(SolidRun, QuasiStaticRampMatchesDirectSolve)
{
  TaggedMesh mesh = coarse_shell();
  solid::SolidRunSettings s = settings("quasi_static");
  s.load_steps = 3;
  const auto history = solid::SolidRun(mesh, s).run();
  ASSERT_EQ(history.size(), 3u);
  for (std::size_t k = 1; k < history.size(); ++k)
  {
    EXPECT_GT(history[k].max_displacement, history[k - 1].max_displacement);
    EXPECT_GT(history[k].lumen_volume, history[k - 1].lumen_volume);
  }
  EXPECT_DOUBLE_EQ(history.back().pressure, 5332.9);

  solid::SolidParameters p = s.solid;
  p.quasi_static = true;
  solid::Hyperelasticity wall(mesh, p);
  for (int axis = 0; axis < 3; ++axis)
    wall.add_symmetry_plane(axis);
  solid::WallQuantities quantities(wall);
  const double V0 = quantities.lumen_volume();
  wall.set_pressure(5332.9);
  wall.solve_static(1.0);
  const double direct = quantities.max_displacement();
  // The octant's Γ_FSI slides in the symmetry planes, so the volume it
  // sweeps is exactly the change of the enclosed lumen volume.
  const double swept = quantities.fsi_swept_volume();
  const double change = quantities.lumen_volume() - V0;
  std::cout << "swept volume " << swept << " m^3, lumen volume change "
            << change << " m^3 (" << 100 * change / V0 << " %)\n";
  EXPECT_NEAR(swept, change, 1e-12 * std::abs(change));
  EXPECT_GT(change, 0);
  std::cout << "ramp end max |u| = " << history.back().max_displacement
            << " m, direct solve " << direct << " m\n";
  EXPECT_NEAR(history.back().max_displacement, direct, 1e-8 * direct);
  EXPECT_TRUE(std::filesystem::exists(s.output_directory / "history.csv"));
  EXPECT_TRUE(
      std::filesystem::exists(s.output_directory / "displacement.xdmf"));
  EXPECT_TRUE(std::filesystem::exists(s.output_directory / "displacement.h5"));
}

TEST(SolidRun, DynamicRunAndSettingChecks)
{
  solid::SolidRunSettings s = settings("dynamic");
  s.dt = 1e-5;
  s.t_end = 5e-5;
  s.pressure_ramp_time = 2e-5;
  s.output_interval = 2;
  RunFlags verbose; // the log shows Newton's convergence
  verbose.verbose = true;
  const auto history = solid::SolidRun(coarse_shell(), s, verbose).run();
  ASSERT_EQ(history.size(), 5u);
  EXPECT_DOUBLE_EQ(history[0].pressure, 0.5 * 5332.9);
  EXPECT_DOUBLE_EQ(history[4].pressure, 5332.9);
  EXPECT_NEAR(history[4].time, 5e-5, 1e-15);

  s.analysis = "static";
  EXPECT_THROW(solid::SolidRun(coarse_shell(), s), std::runtime_error);
  s.analysis = "dynamic";
  s.dt = -1;
  EXPECT_THROW(solid::SolidRun(coarse_shell(), s), std::runtime_error);
}
