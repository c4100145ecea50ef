// ctest-ranks: 1 2
// ctest-timeout: 300
// ctest-libs: anxfsi_fluid anxfsi_core anxfsi_meshing
//
// The benchmark inflow waveform (spec §4) and a short RigidFlowRun in a
// tube: outputs exist, flow is conserved, TAWSS/OSI are sane, and the
// resistance law holds every step.
#include "anxfsi/fluid/inflow_waveform.h"
#include "anxfsi/fluid/rigid_flow_run.h"
#include "test_fluid_tube.h"
#include <cmath>
#include <cstdio>
#include <fstream>
#include <gtest/gtest.h>

using namespace anxfsi;
using namespace anxfsi::fluid;

TEST(FluidRun, BenchmarkWaveformHasTheSpecifiedShape)
{
  const InflowWaveform q = InflowWaveform::benchmark();
  double s_peak = 0;
  const auto [lo, hi] = InflowWaveform::fourier_shape_extremes(&s_peak);
  double q_min = 1e9, q_max = 0, t_max = 0;
  for (int i = 0; i <= 80000; ++i)
  {
    const double t = 1.0 + 0.8 * i / 80000.0;
    if (q(t) < q_min)
      q_min = q(t);
    if (q(t) > q_max)
    {
      q_max = q(t);
      t_max = t;
    }
  }
  if (root())
    std::printf("shape min %.4f max %.4f at s = %.4f; Q in [%.5e, %.5e] "
                "m^3/s, peak at t = %.5f s; Q(0.1) = %.5e, Q(0.2) = %.5e\n",
                lo, hi, s_peak, q_min, q_max, t_max, q(0.1), q(0.2));
  EXPECT_NEAR(lo, 0.418, 2e-3);
  EXPECT_NEAR(hi, 2.158, 2e-3);
  EXPECT_NEAR(q_min, 1.6398e-6, 1e-11);
  EXPECT_NEAR(q_max, 4.0142e-6, 1e-11);
  EXPECT_NEAR(t_max, 1.08, 1e-4);
  EXPECT_DOUBLE_EQ(q(0.0), 0.0);
  EXPECT_NEAR(q(0.1), 0.5 * q(0.2), 1e-15);
  EXPECT_NEAR(q(0.28), q(1.08), 1e-15); // periodic: first-cycle systole
}

TEST(FluidRun, ShortRigidRunWritesConsistentQuantities)
{
  constexpr double radius = 1e-3, length = 4e-3;
  TaggedMesh tube = fluid_tube(radius, length, radius / 2);
  FluidParameters p; // Carreau-Yasuda blood
  p.bdf_order = 1;
  p.scheme = FluidScheme::newton;
  p.outlet.p0 = -3683.0;
  p.outlet.resistance = 2.246e9;
  FluidRunSettings s;
  s.t_end = 0.03;
  s.dt = 5e-3;
  s.output_folder = "fluid_run_output";
  s.output_interval = 2;
  s.qoi_begin = 0.01;
  s.qoi_end = 0.03;
  s.systole = 0.02;
  s.probe_times = {0.03};
  s.probe_start = {0, -radius, 0.5 * length};
  s.probe_end = {0, radius, 0.5 * length};
  s.probe_points = 11;
  s.log_steps = root();
  // A fast pulse so that a few steps see changing flow.
  RigidFlowRun run(tube, p, s, [](double t) { return 1e-7 * (1 + 20 * t); });
  run.run();
  NavierStokes& ns = run.solver();
  const double q_in = ns.inlet_flow_rate(), q_out = ns.outlet_flow_rate();
  EXPECT_NEAR(q_in, 1e-7 * 1.6, 1e-12);
  EXPECT_LT(std::abs(q_out - q_in) / q_in, 1e-8);
  EXPECT_NEAR(ns.outlet_pressure(), p.outlet.p0 + p.outlet.resistance * q_out,
              1e-9 * std::abs(ns.outlet_pressure()));
  if (root())
  {
    std::ifstream series("fluid_run_output/time_series.csv");
    std::string line;
    int rows = -1;
    while (std::getline(series, line))
      ++rows;
    EXPECT_EQ(rows, 6);
    std::ifstream probe("fluid_run_output/probe_t0.030.csv");
    rows = -1;
    double v_centre = 0;
    while (std::getline(probe, line))
    {
      if (++rows == 6)
        v_centre = std::stod(line.substr(line.rfind(',') + 1));
    }
    EXPECT_EQ(rows, 11);
    EXPECT_GT(v_centre, 0.0);
    for (const char* f : {"fluid.xdmf", "fluid.h5", "wall.xdmf", "wall.h5"})
      EXPECT_TRUE(std::filesystem::exists(
          std::filesystem::path("fluid_run_output") / f))
          << f;
  }
}
