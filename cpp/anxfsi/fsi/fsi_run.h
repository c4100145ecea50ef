// The partitioned FSI time loop: ALE fluid, hyperelastic wall and mesh
// motion coupled Dirichlet–Neumann on Γ_FSI through a fixed point on the
// interface displacement (Aitken, IQN-ILS or constant relaxation).
#pragma once

#include "anxfsi/checkpoint/schedule.h"
#include "anxfsi/core/tagged_mesh.h"
#include "anxfsi/coupling/coupling_parameters.h"
#include "anxfsi/fluid/flow_qoi_recorder.h"
#include "anxfsi/fluid/fluid_parameters.h"
#include "anxfsi/motion/mesh_motion_parameters.h"
#include "anxfsi/run/run_loop.h"
#include "anxfsi/solid/solid_parameters.h"
#include <array>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace anxfsi::fsi
{
/// A named point whose solid displacement is recorded every step [m].
struct DisplacementProbe
{
  std::string name;
  std::array<double, 3> x;
};

/// Time loop and outputs of a coupled run. Times in s, lengths in m. The
/// wall and line-probe QoIs (FlowQoiSettings) are those of the rigid run.
struct FsiSettings : fluid::FlowQoiSettings
{
  double dt = 5e-3;
  double t_end = 1.8;
  std::filesystem::path output_folder = "results/fsi";
  int output_interval = 1; ///< steps between XDMF writes; 0: none
  /// Fields written every output_interval steps, as in the rigid run's
  /// FluidRunSettings: velocity, pressure and mesh displacement into
  /// fluid.xdmf, the wall displacement into solid.xdmf; a file with none of
  /// its fields is not created.
  bool write_velocity = true, write_pressure = true;
  bool write_mesh_displacement = true, write_displacement = true;
  std::vector<DisplacementProbe> probes;
  /// The inflow: a flow rate Q(t) [m^3/s] (parabolic inlet) or, if set,
  /// an inlet pressure P(t) [Pa] (fluid::FluidParameters::pressure_inlet).
  std::function<double(double)> inflow_rate;
  std::function<double(double)> inlet_pressure;
  /// Checkpoints: every `interval` steps, at the last step, when a step
  /// fails of the last converged step, and on a stop (RunLoop).
  checkpoint::Schedule checkpoints;
};

/// What one coupled step did.
struct FsiStepRecord
{
  int step = 0;
  double t = 0;
  int sub_iterations = 0;
  double residual = 0;          ///< final |r| / sqrt(N) [m]
  double max_displacement = 0;  ///< max |u| on Γ_FSI [m]
  double sac_volume_change = 0; ///< (V - V0) / V0 of the sac cells
  /// (V - V0) / V0 of the dome: the aneurysm wall's Γ_FSI patch closed
  /// across the neck (solid::DomeVolume)
  double dome_volume_change = 0;
  double q_in = 0, q_out = 0, p_out = 0;
  /// Each outlet's Q and P, outlet_1 first (several outlets only).
  std::vector<double> q_outlets, p_outlets;
  double min_volume_ratio = 1; ///< fluid cells, current over reference
  double min_shape = 1;        ///< fluid cells, min mean-ratio shape measure
  double time_fluid = 0, time_solid = 0, time_motion = 0; ///< wall time [s]
  std::vector<double> probe_values;                       ///< 3 per probe
  int fluid_newton = 0;         ///< fluid Newton iterations, all sub-its.
  int fluid_jacobians = 0;      ///< fluid Jacobians built, all sub-its.
  int solid_newton = 0;         ///< solid Newton iterations, all sub-its.
  int solid_factorisations = 0; ///< solid Jacobians factorised
  /// Solid time split [s]: Jacobian assembly, linear solves, residuals.
  double time_solid_jacobian = 0, time_solid_linear = 0,
         time_solid_residual = 0;
};

/// Couples the three solvers. Construction builds them, the interface maps
/// and the coupling loop; run() steps to t_end writing time_series.csv
/// (one FsiStepRecord per line, the columns of time_series_columns.h),
/// fluid.xdmf (velocity, pressure, mesh displacement on the reference fluid
/// mesh: warp by the mesh displacement in ParaView), solid.xdmf (displacement)
/// and, as the rigid run does, wall.xdmf and probe_t<time>.csv
/// (fluid::FlowQoiRecorder: WSS on the current wall, written on the reference
/// mesh).
class FsiRun
{
public:
  /// @param[in] num_interface_nodes the domain's interface size (the fluid
  /// and solid meshes number their Γ_FSI nodes identically)
  /// @param[in] flags the checkpoint to restart from (restored here);
  /// verbose sets every solver's monitor and adds each step's phase times
  /// and Newton counts to its line (step k/N, t, sub-iterations, |r|, wall
  /// motion, wall time, ETA)
  FsiRun(const TaggedMesh& fluid, const TaggedMesh& solid,
         std::int64_t num_interface_nodes,
         const fluid::FluidParameters& fluid_parameters,
         const solid::SolidParameters& solid_parameters,
         const motion::MeshMotionParameters& motion_parameters,
         const coupling::CouplingParameters& coupling_parameters,
         const FsiSettings& settings, const RunFlags& flags = {});
  ~FsiRun();

  /// Run to t_end (collective, RunLoop), from the start or from the
  /// checkpoint flags.restart (restored at construction; the output
  /// files are continued after its time). A coupling failure (no
  /// convergence, NaN) or an inverting mesh writes the last converged state
  /// into the XDMF files and, if checkpoints are on, a checkpoint of it,
  /// reports the step and its residual history on rank 0 (stderr) and
  /// rethrows.
  /// @return one record per step
  std::vector<FsiStepRecord> run();

  /// One coupled step from t to t + dt (collective).
  FsiStepRecord step(int n, double t);

  /// The state after the last completed step (all solvers, the coupling
  /// history, the predictor's levels and the QoI sums) into `out`, and back
  /// (collective).
  void write_state(checkpoint::Writer& out) const;
  void read_state(const checkpoint::Reader& in);

private:
  struct Impl;
  std::unique_ptr<Impl> _impl;
};
} // namespace anxfsi::fsi
