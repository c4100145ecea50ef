// ctest-ranks: 2
// ctest-timeout: 900
// ctest-libs: anxfsi
//
// The coupled tube of the pressure wave (cases/pressure_wave_C.toml at the
// tiny mesh level), one step each:
// - the same run on 2 ranks and on one rank alone (MPI_COMM_SELF, the same
//   cached mesh file) gives the same step records;
// - with a 100x stiffer wall and one step of 1 ms (the wall stiffness
//   times dt^2 then outweighs the fluid's added mass; with the benchmark's
//   wall and 0.05 ms, constant relaxation at omega = 0.7 diverged, also
//   with a 100x heavier wall), Aitken and IQN-ILS reach the fixed point of
//   a tightly converged constant relaxation (omega = 0.7, to 1e-14 m;
//   docs/reproducing.md, "Test runs"), each with its residual below its
//   tolerance;
// - a run out of sub-iterations throws CouplingNotConverged with the step
//   and its residual history and leaves closed, readable files.
#include "anxfsi/app/domain_source.h"
#include "anxfsi/app/run_case.h"
#include "anxfsi/coupling/coupling_errors.h"
#include "anxfsi/fsi/fsi_run.h"
#include <cmath>
#include <cstdio>
#include <fstream>
#include <gtest/gtest.h>

using namespace anxfsi;

namespace
{
int rank()
{
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

config::Case tube_case(const std::string& name,
                       std::vector<std::string> overrides)
{
  // The test's own overrides come last, so they win.
  overrides.insert(
      overrides.begin(),
      // The P1 wall: the coupling's fixed points below were measured with it
      // (the P2 wall's coupling: test_fsi_pressure_wave_p2).
      {"mesh.level=tiny", "time.t_end=5e-5", "solid.displacement_degree=1",
       "output.fields=[]",
       "output.directory=\"" ANXFSI_BINARY_DIR "/tests/fsi_tube_" + name + "\"",
       // One cache for the whole test: every run reads the same file.
       "mesh.cache_dir=\"" ANXFSI_BINARY_DIR "/tests/mesh-cache-fsi-tube\""});
  return config::parse_case(ANXFSI_SOURCE_DIR "/cases/pressure_wave_C.toml",
                            overrides);
}

std::vector<fsi::FsiStepRecord> run(MPI_Comm comm, const config::Case& c)
{
  Domain d = app::load_domain(comm, c);
  return app::run_coupled(d, c);
}
} // namespace

TEST(FsiTube, SerialAndTwoRanksAgree)
{
  const std::vector<std::string> iqn{"coupling.method=iqn_ils",
                                     "coupling.iqn_reuse=2"};
  // The 2-rank run first: it writes the mesh cache the serial run reads.
  const auto parallel = run(MPI_COMM_WORLD, tube_case("np2", iqn));
  std::vector<double> serial_values;
  if (rank() == 0)
  {
    const auto serial = run(MPI_COMM_SELF, tube_case("np1", iqn));
    for (const auto& r : serial)
      serial_values.insert(serial_values.end(),
                           {double(r.sub_iterations), r.max_displacement,
                            r.probe_values.at(0), r.probe_values.at(2), r.q_in,
                            r.q_out});
  }
  int n = serial_values.size();
  MPI_Bcast(&n, 1, MPI_INT, 0, MPI_COMM_WORLD);
  serial_values.resize(n);
  MPI_Bcast(serial_values.data(), n, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  ASSERT_EQ(parallel.size(), 1u);
  ASSERT_EQ(serial_values.size(), 6 * parallel.size());
  for (std::size_t k = 0; k < parallel.size(); ++k)
  {
    const fsi::FsiStepRecord& p = parallel[k];
    const double* s = &serial_values[6 * k];
    if (rank() == 0)
      std::printf("step %zu: sub-iterations %d / %.0f, max|u| %.12e / "
                  "%.12e m, u_x(A) %.12e / %.12e m, Q_in %.12e / %.12e\n",
                  k + 1, p.sub_iterations, s[0], p.max_displacement, s[1],
                  p.probe_values[0], s[2], p.q_in, s[4]);
    // The same sub-iteration path, so the two differ by linear-solver
    // round-off only (MUMPS, AMG and the fluid's Krylov tolerance 1e-8 on
    // another partition): 1e-12 and 1e-9 relative were measured for max|u|
    // and u_x(A). Should round-off move the stopping sub-iteration by one,
    // both are still within the interface tolerance 1e-12 m of the fixed
    // point.
    EXPECT_LE(std::abs(p.sub_iterations - s[0]), 1);
    const bool same_path = p.sub_iterations == s[0];
    // Relative to the displacement scale: u_z(A) is orders of magnitude
    // below max|u| early on, so its own size is no yardstick for round-off
    // (1e-7 of u_z(A) failed in one of four clean-clone runs).
    const double scale = std::abs(s[1]);
    // The wall moves (about 1.2e-6 m): equal zeros would prove nothing.
    EXPECT_GT(scale, 1e-7);
    auto near = [same_path, scale](double a, double b)
    { return std::abs(a - b) <= (same_path ? 1e-7 * scale : 5e-12); };
    EXPECT_TRUE(near(p.max_displacement, s[1]));
    EXPECT_TRUE(near(p.probe_values[0], s[2]));
    EXPECT_TRUE(near(p.probe_values[2], s[3]));
    EXPECT_NEAR(p.q_in, s[4], 1e-6 * std::abs(s[4]));
    EXPECT_NEAR(p.q_out, s[5], 1e-6 * std::abs(s[4]));
  }
}

TEST(FsiTube, AcceleratorsReachTheConstantRelaxationFixedPoint)
{
  const std::vector<std::string> stiff{"solid.youngs_modulus.artery=30e6",
                                       "time.dt=1e-3", "time.t_end=1e-3"};
  auto with = [&](std::vector<std::string> more)
  {
    more.insert(more.end(), stiff.begin(), stiff.end());
    return more;
  };
  // The reference: constant relaxation converged 100x tighter.
  const auto reference =
      run(MPI_COMM_WORLD,
          tube_case("constant",
                    with({"coupling.method=constant", "coupling.omega=0.7",
                          "coupling.tolerance=1e-14",
                          "coupling.max_iterations=100"})));
  const auto aitken = run(
      MPI_COMM_WORLD, tube_case("aitken", with({"coupling.method=aitken"})));
  const auto iqn =
      run(MPI_COMM_WORLD, tube_case("iqn", with({"coupling.method=iqn_ils",
                                                 "coupling.iqn_reuse=2"})));
  ASSERT_EQ(reference.size(), 1u);
  ASSERT_EQ(aitken.size(), 1u);
  ASSERT_EQ(iqn.size(), 1u);
  for (std::size_t k = 0; k < 1; ++k)
  {
    const auto &c = reference[k], &a = aitken[k], &q = iqn[k];
    if (rank() == 0)
      std::printf("step %zu: sub-iterations constant %d, Aitken %d, IQN-ILS "
                  "%d; max|u| %.12e / %.12e / %.12e m\n",
                  k + 1, c.sub_iterations, a.sub_iterations, q.sub_iterations,
                  c.max_displacement, a.max_displacement, q.max_displacement);
    EXPECT_LT(c.residual, 1e-14);
    // The wall moves (about 1.1e-6 m), far more than the 5e-12 m below.
    EXPECT_GT(c.max_displacement, 1e-7);
    EXPECT_LT(a.residual, 1e-12);
    EXPECT_LT(q.residual, 1e-12);
    // Within a few tolerances (1e-12 m RMS) of the reference.
    for (const fsi::FsiStepRecord* r : {&a, &q})
    {
      EXPECT_NEAR(r->max_displacement, c.max_displacement, 5e-12);
      for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(r->probe_values[i], c.probe_values[i], 5e-12);
    }
  }
}

TEST(FsiTube, SubIterationLimitStopsCleanly)
{
  // Three sub-iterations are far too few for step 1 (docs/reproducing.md,
  // "Test runs").
  const config::Case c = tube_case("limit", {"coupling.method=iqn_ils",
                                             "coupling.max_iterations=3",
                                             "output.fields=[\"velocity\"]"});
  Domain d = app::load_domain(MPI_COMM_WORLD, c);
  try
  {
    app::run_coupled(d, c);
    FAIL() << "the run should have stopped at step 1";
  }
  catch (const coupling::CouplingNotConverged& e)
  {
    EXPECT_EQ(e.step(), 1);
    ASSERT_EQ(e.residuals().size(), 3u);
    for (double r : e.residuals())
      EXPECT_TRUE(std::isfinite(r) && r > 1e-12);
  }
  // The files were closed: the XDMF holds the last converged state (the
  // initial one) and the time series its header.
  MPI_Barrier(MPI_COMM_WORLD);
  const std::string folder = c.output.directory.string();
  std::ifstream xdmf(folder + "/fluid.xdmf");
  const std::string text((std::istreambuf_iterator<char>(xdmf)),
                         std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("</Xdmf>"), std::string::npos);
  EXPECT_NE(text.find("Value=\"0\""), std::string::npos);
  std::ifstream series(folder + "/time_series.csv");
  std::string header, row;
  std::getline(series, header);
  EXPECT_EQ(header.rfind("step,t,sub_iterations,residual", 0), 0u);
  EXPECT_FALSE(std::getline(series, row));
}
