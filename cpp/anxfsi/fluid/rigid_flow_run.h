// The rigid-wall time loop: NavierStokes plus the QoIs and output of a
// benchmark run (the rigid twin of each FSI case).
#pragma once

#include "anxfsi/core/tagged_mesh.h"
#include "anxfsi/fluid/fluid_parameters.h"
#include "anxfsi/fluid/navier_stokes.h"
#include <array>
#include <filesystem>
#include <functional>
#include <memory>
#include <vector>

namespace anxfsi::fluid
{
/// What a rigid run does besides stepping. Times in s, lengths in m.
struct FluidRunSettings
{
  double t_end = 1.8; ///< final time [s] (spec §6: 360 steps of 5 ms)
  double dt = 5e-3;   ///< time step [s]
  std::filesystem::path output_folder = "results/rigid";
  /// Steps between XDMF writes of velocity/pressure (and WSS if
  /// write_wss); 0 writes no fields.
  int output_interval = 10;
  double qoi_begin = 1.0; ///< TAWSS/OSI window start [s] (second cycle)
  double qoi_end = 1.8;   ///< TAWSS/OSI window end [s]
  double systole = 1.08;  ///< time of the systolic WSS snapshot [s]
  /// Times [s] at which the line probe is written (the step nearest each).
  std::vector<double> probe_times = {1.08};
  /// Line probe end points [m] (default: the y axis x = z = 0 through the
  /// R geometry's tube and bulge, 0 to 9.4 mm).
  std::array<double, 3> probe_start = {0.0, 0.0, 0.0};
  std::array<double, 3> probe_end = {0.0, 9.4e-3, 0.0};
  int probe_points = 189;        ///< points along the probe line
  bool write_wss = true;         ///< WSS snapshots, systolic WSS, TAWSS and OSI
  bool write_time_series = true; ///< time_series.csv
  bool log_steps = true;         ///< one line per step on rank 0
};

/// Runs NavierStokes from rest to t_end with a given inflow Q(t) and
/// writes, into output_folder: fluid.xdmf (velocity, pressure), wall.xdmf
/// (WSS snapshots, WSS at systole, TAWSS, OSI), time_series.csv (t, Q_in,
/// Q_out, P_out, mean inlet pressure, iterations, timings) and
/// probe_t<time>.csv (v along the probe line).
class RigidFlowRun
{
public:
  /// @param[in] fluid tagged fluid mesh [m]
  /// @param[in] parameters fluid solver parameters
  /// @param[in] settings run settings (validated here)
  /// @param[in] inflow Q(t) [m^3/s], e.g. an InflowWaveform
  /// @throws std::runtime_error for invalid settings
  RigidFlowRun(const TaggedMesh& fluid, const FluidParameters& parameters,
               const FluidRunSettings& settings,
               std::function<double(double)> inflow);

  /// Run the whole time loop (collective).
  void run();

  NavierStokes& solver() { return *_solver; }

private:
  void write_probe(double t) const;

  FluidRunSettings _settings;
  std::unique_ptr<NavierStokes> _solver;
};
} // namespace anxfsi::fluid
