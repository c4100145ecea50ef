// The rigid-wall time loop: NavierStokes plus the QoIs and output of a
// benchmark run (the rigid twin of each FSI case).
#pragma once

#include "anxfsi/checkpoint/schedule.h"
#include "anxfsi/core/tagged_mesh.h"
#include "anxfsi/fluid/flow_qoi_recorder.h"
#include "anxfsi/fluid/fluid_parameters.h"
#include "anxfsi/fluid/navier_stokes.h"
#include "anxfsi/run/run_loop.h"
#include <filesystem>
#include <functional>
#include <memory>
#include <vector>

namespace anxfsi::fluid
{
/// What a rigid run does besides stepping (the QoIs: FlowQoiSettings).
/// Times in s, lengths in m.
struct FluidRunSettings : FlowQoiSettings
{
  double t_end = 1.8; ///< final time [s] (spec §6: 360 steps of 5 ms)
  double dt = 5e-3;   ///< time step [s]
  std::filesystem::path output_folder = "results/rigid";
  /// Steps between XDMF writes of velocity/pressure (and WSS if
  /// write_wss and wss_snapshots); 0 writes no fields.
  int output_interval = 10;
  bool write_velocity = true, write_pressure = true; ///< into fluid.xdmf
  bool write_time_series = true;                     ///< time_series.csv
  /// One line per step on rank 0 (step k/N, t, Newton iterations, P_out,
  /// wall time, ETA); with RunFlags::verbose also its residuals,
  /// Krylov iterations and phase times.
  bool log_steps = true;
  /// Checkpoints every `interval` steps and at the last; restart from one.
  checkpoint::Schedule checkpoints;

  /// @throws std::runtime_error naming the setting if one is out of range
  /// (the QoI settings included)
  void validate() const;
};

/// Runs NavierStokes from rest to t_end with a given inflow Q(t) and
/// writes, into output_folder: fluid.xdmf (velocity, pressure), wall.xdmf
/// (WSS snapshots, WSS at systole, TAWSS, OSI), time_series.csv (t, Q_in,
/// Q_out, P_out, mean inlet pressure, iterations, timings; with several
/// outlets each one's Q_out_k, P_out_k after them) and
/// probe_t<time>.csv (v along the probe line); the last two through
/// FlowQoiRecorder, as the coupled run does.
class RigidFlowRun
{
public:
  /// @param[in] fluid tagged fluid mesh [m]
  /// @param[in] parameters fluid solver parameters
  /// @param[in] settings run settings (validated here)
  /// @param[in] inflow Q(t) [m^3/s], e.g. an InflowWaveform
  /// @param[in] flags the checkpoint to restart from; verbose sets the
  /// solver's monitor (parameters.verbose)
  /// @throws std::runtime_error for invalid settings
  RigidFlowRun(const TaggedMesh& fluid, const FluidParameters& parameters,
               const FluidRunSettings& settings,
               std::function<double(double)> inflow,
               const RunFlags& flags = {});

  /// Run the time loop to t_end (collective, RunLoop): from rest, or
  /// from the checkpoint flags.restart, continuing the output files after
  /// its time.
  void run();

  NavierStokes& solver() { return *_solver; }

private:
  FluidRunSettings _settings;
  RunFlags _flags;
  std::unique_ptr<NavierStokes> _solver;
};
} // namespace anxfsi::fluid
