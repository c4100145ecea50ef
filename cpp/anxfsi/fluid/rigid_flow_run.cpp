// RigidFlowRun: time loop, QoIs, CSV and XDMF output.
#include "anxfsi/fluid/rigid_flow_run.h"
#include "anxfsi/checkpoint/checkpoint.h"
#include "anxfsi/core/errors.h"
#include "anxfsi/core/mpi.h"
#include "anxfsi/core/step_progress.h"
#include "anxfsi/output/csv_series.h"
#include "anxfsi/output/field_series.h"
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace anxfsi::fluid
{
void FluidRunSettings::validate() const
{
  if (!(dt > 0) || !(t_end > 0))
    throw std::runtime_error("FluidRunSettings: dt and t_end must be > 0");
  if (output_interval < 0)
    throw std::runtime_error("FluidRunSettings: output_interval must be >= 0");
  FlowQoiSettings::validate();
}

RigidFlowRun::RigidFlowRun(const TaggedMesh& fluid,
                           const FluidParameters& parameters,
                           const FluidRunSettings& settings,
                           std::function<double(double)> inflow)
    : _settings(settings)
{
  settings.validate();
  _solver = std::make_unique<NavierStokes>(fluid, parameters);
  _solver->set_inflow_rate(std::move(inflow));
}

void RigidFlowRun::run()
{
  const auto& s = _settings;
  NavierStokes& ns = *_solver;
  const MPI_Comm comm = ns.domain().mesh->comm();
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  if (rank == 0)
    std::filesystem::create_directories(s.output_folder);
  MPI_Barrier(comm);

  // A restart continues the output files after the checkpoint's time.
  std::optional<checkpoint::RestartPoint> restart =
      checkpoint::open_restart(comm, s.checkpoints);
  std::optional<double> resume;
  std::optional<std::size_t> keep_rows;
  if (restart)
  {
    resume = restart->time;
    keep_rows = restart->step;
  }
  std::unique_ptr<output::FieldSeries> fields;
  if (s.output_interval > 0 && (s.write_velocity || s.write_pressure))
    fields = std::make_unique<output::FieldSeries>(
        comm, s.output_folder / "fluid.xdmf", *ns.domain().mesh, resume);
  FlowQoiRecorder qoi(ns, s, s.output_folder, resume);
  output::CsvSeries series(s.write_time_series && rank == 0,
                           s.output_folder / "time_series.csv",
                           "t,Q_in,Q_out,P_out,p_in_mean,newton,krylov,"
                           "time_assemble,time_solve,time_step",
                           keep_rows);
  auto write_state = [&](checkpoint::Writer& out)
  {
    ns.write_checkpoint(out, "fluid/");
    qoi.write_checkpoint(out, "qoi/");
  };
  int first = 1;
  if (restart)
  {
    ns.read_checkpoint(*restart->reader, "fluid/");
    qoi.read_checkpoint(*restart->reader, "qoi/");
    first = static_cast<int>(restart->step) + 1;
    restart.reset();
  }

  const int steps = std::lround(s.t_end / s.dt);
  StepProgress progress(steps);
  for (int k = first; k <= steps; ++k)
  {
    const double t = k * s.dt;
    StepReport r;
    progress.start(k);
    try
    {
      r = ns.solve_step(t, s.dt);
      if (!all_finite(comm, ns.solution()->x()->array()))
        throw NotFinite("rigid step " + std::to_string(k) +
                        " (t = " + std::to_string(t) +
                        " s): velocity or pressure has NaN or Inf values");
      ns.advance(s.dt);
    }
    catch (const std::exception&)
    {
      // The committed levels are still those of step k - 1.
      if (s.checkpoints.enabled() && k > first &&
          !s.checkpoints.due(k - 1, steps))
        checkpoint::write_checkpoint(comm, s.checkpoints, k - 1, t - s.dt, s.dt,
                                     write_state);
      throw;
    }
    const bool output = s.output_interval > 0 && k % s.output_interval == 0;
    qoi.record(t, s.dt, output);
    if (output && fields)
    {
      if (s.write_velocity)
        fields->write(*ns.velocity(), t);
      if (s.write_pressure)
        fields->write(*ns.pressure(), t);
      fields->flush();
    }
    const double p_in = ns.mean_inlet_pressure();
    if (rank == 0)
    {
      if (series.active())
      {
        std::ostringstream row;
        row << std::setprecision(10) << t << ',' << r.q_in << ',' << r.q_out
            << ',' << r.p_out << ',' << p_in << ',' << r.newton_iterations
            << ',' << r.krylov_iterations << ',' << r.time_assemble << ','
            << r.time_solve << ',' << r.time_total;
        series.row(row.str());
      }
    }
    const double seconds = progress.finish();
    if (rank == 0 && s.log_steps)
    {
      std::printf("%s  t = %.4f s  Newton %d  Q_in %.4e m^3/s  P_out %.1f "
                  "Pa  %.3g s  %s\n",
                  progress.counter().c_str(), t, r.newton_iterations, r.q_in,
                  r.p_out, seconds, progress.eta().c_str());
      // The benchmarks under bench/ read this line (--verbose).
      if (s.verbose)
        std::printf("t = %.4f s  Newton %d  Krylov %d  |F| %.2e -> %.2e  "
                    "Q_in %.4e  Q_out %.4e m^3/s  P_out %.1f Pa  "
                    "assemble %.2f s  solve %.2f s  (set-up %.2f s: %d "
                    "preconditioners, %d Laplacian AMG)\n",
                    t, r.newton_iterations, r.krylov_iterations,
                    r.residual_initial, r.residual_final, r.q_in, r.q_out,
                    r.p_out, r.time_assemble, r.time_solve, r.time_setup,
                    r.preconditioner_setups, r.laplacian_setups);
      std::fflush(stdout); // a log redirected to a file shows every step
    }
    if (s.checkpoints.due(k, steps))
      checkpoint::write_checkpoint(comm, s.checkpoints, k, t, s.dt,
                                   write_state);
  }
  qoi.finish();
}
} // namespace anxfsi::fluid
