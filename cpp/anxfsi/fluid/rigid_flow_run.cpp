// RigidFlowRun: time loop, QoIs, CSV and XDMF output.
#include "anxfsi/fluid/rigid_flow_run.h"
#include "anxfsi/fluid/point_probe.h"
#include "anxfsi/fluid/wall_shear_stress_statistics.h"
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
  if (!(settings.qoi_end > settings.qoi_begin))
    throw std::runtime_error("FluidRunSettings: qoi_end must exceed qoi_begin");
  if (settings.probe_points < 2)
    throw std::runtime_error("FluidRunSettings: probe_points must be >= 2");
  _solver = std::make_unique<NavierStokes>(fluid, parameters);
  _solver->set_inflow_rate(std::move(inflow));
}

void RigidFlowRun::write_probe(double t) const
{
  const auto& s = _settings;
  std::vector<std::array<double, 3>> points;
  for (int i = 0; i < s.probe_points; ++i)
  {
    const double f = double(i) / (s.probe_points - 1);
    points.push_back(
        {s.probe_start[0] + f * (s.probe_end[0] - s.probe_start[0]),
         s.probe_start[1] + f * (s.probe_end[1] - s.probe_start[1]),
         s.probe_start[2] + f * (s.probe_end[2] - s.probe_start[2])});
  }
  PointProbe probe(_solver->domain().mesh, points);
  const std::vector<double> v = probe.evaluate(*_solver->velocity());
  int rank = 0;
  MPI_Comm_rank(_solver->domain().mesh->comm(), &rank);
  if (rank != 0)
    return;
  std::ostringstream name;
  name << "probe_t" << std::fixed << std::setprecision(3) << t << ".csv";
  std::ofstream out(s.output_folder / name.str());
  out << "x,y,z,v_x,v_y,v_z\n" << std::setprecision(10);
  for (std::size_t i = 0; i < points.size(); ++i)
    out << points[i][0] << ',' << points[i][1] << ',' << points[i][2] << ','
        << v[3 * i] << ',' << v[3 * i + 1] << ',' << v[3 * i + 2] << '\n';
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

  std::unique_ptr<dolfinx::io::XDMFFile> fields, wall;
  if (s.output_interval > 0)
  {
    fields = std::make_unique<dolfinx::io::XDMFFile>(
        comm, s.output_folder / "fluid.xdmf", "w");
    fields->write_mesh(*ns.domain().mesh);
  }
  auto wss = std::make_shared<NavierStokes::Function>(ns.velocity_space());
  wss->name = "WSS";
  WallShearStressStatistics statistics(ns.velocity_space(), ns.pressure_space(),
                                       s.qoi_begin, s.qoi_end);
  if (s.write_wss)
  {
    wall = std::make_unique<dolfinx::io::XDMFFile>(
        comm, s.output_folder / "wall.xdmf", "w");
    wall->write_mesh(*ns.domain().mesh);
  }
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
    const bool near = [&](double target)
    { return std::abs(t - target) < 0.5 * s.dt; }(s.systole);
    const bool in_window = t > s.qoi_begin && t - s.dt < s.qoi_end;
    const bool output = s.output_interval > 0 && k % s.output_interval == 0;
    if (s.write_wss && (in_window || near || output))
    {
      ns.compute_wall_shear_stress(*wss);
      statistics.accumulate(*wss, t, s.dt);
      if (near)
      {
        NavierStokes::Function systolic(ns.velocity_space());
        std::copy(wss->x()->array().begin(), wss->x()->array().end(),
                  systolic.x()->mutable_array().begin());
        systolic.name = "WSS_systole";
        wall->write_function(systolic, t);
      }
      if (output)
        wall->write_function(*wss, t);
    }
    if (output)
    {
      fields->write_function(*ns.velocity(), t);
      fields->write_function(*ns.pressure(), t);
    }
    for (double tp : s.probe_times)
      if (std::abs(t - tp) < 0.5 * s.dt)
        write_probe(tp);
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
  if (s.write_wss && statistics.accumulated_time() > 0)
  {
    wall->write_function(*statistics.tawss(), s.qoi_end);
    wall->write_function(*statistics.osi(), s.qoi_end);
  }
}
} // namespace anxfsi::fluid
