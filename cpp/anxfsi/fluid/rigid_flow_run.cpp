// RigidFlowRun: time loop, QoIs, CSV and XDMF output.
#include "anxfsi/fluid/rigid_flow_run.h"
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <dolfinx/io/XDMFFile.h>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace anxfsi::fluid
{
RigidFlowRun::RigidFlowRun(const TaggedMesh& fluid,
                           const FluidParameters& parameters,
                           const FluidRunSettings& settings,
                           std::function<double(double)> inflow)
    : _settings(settings)
{
  if (!(settings.dt > 0) || !(settings.t_end > 0))
    throw std::runtime_error("FluidRunSettings: dt and t_end must be > 0");
  if (settings.output_interval < 0)
    throw std::runtime_error("FluidRunSettings: output_interval must be >= 0");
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

  std::unique_ptr<dolfinx::io::XDMFFile> fields;
  if (s.output_interval > 0)
  {
    fields = std::make_unique<dolfinx::io::XDMFFile>(
        comm, s.output_folder / "fluid.xdmf", "w");
    fields->write_mesh(*ns.domain().mesh);
  }
  FlowQoiRecorder qoi(ns, s, s.output_folder);
  std::ofstream series;
  if (s.write_time_series && rank == 0)
  {
    series.open(s.output_folder / "time_series.csv");
    series << "t,Q_in,Q_out,P_out,p_in_mean,newton,krylov,time_assemble,"
              "time_solve,time_step\n"
           << std::setprecision(10);
  }

  const int steps = std::lround(s.t_end / s.dt);
  for (int k = 1; k <= steps; ++k)
  {
    const double t = k * s.dt;
    const StepReport r = ns.step(t, s.dt);
    const bool output = s.output_interval > 0 && k % s.output_interval == 0;
    qoi.record(t, s.dt, output);
    if (output)
    {
      fields->write_function(*ns.velocity(), t);
      fields->write_function(*ns.pressure(), t);
    }
    const double p_in = ns.mean_inlet_pressure();
    if (rank == 0)
    {
      if (series.is_open())
        series << t << ',' << r.q_in << ',' << r.q_out << ',' << r.p_out << ','
               << p_in << ',' << r.newton_iterations << ','
               << r.krylov_iterations << ',' << r.time_assemble << ','
               << r.time_solve << ',' << r.time_total << '\n';
      if (s.log_steps)
        std::printf("t = %.4f s  Newton %d  Krylov %d  |F| %.2e -> %.2e  "
                    "Q_in %.4e  Q_out %.4e m^3/s  P_out %.1f Pa  "
                    "assemble %.2f s  solve %.2f s\n",
                    t, r.newton_iterations, r.krylov_iterations,
                    r.residual_initial, r.residual_final, r.q_in, r.q_out,
                    r.p_out, r.time_assemble, r.time_solve);
    }
  }
  qoi.finish();
}
} // namespace anxfsi::fluid
