// RigidFlowRun: time loop, QoIs, CSV and XDMF output.
#include "anxfsi/fluid/rigid_flow_run.h"
#include "anxfsi/checkpoint/checkpoint.h"
#include "anxfsi/core/errors.h"
#include "anxfsi/core/mpi.h"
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
                           std::function<double(double)> inflow,
                           const RunFlags& flags)
    : _settings(settings), _flags(flags)
{
  settings.validate();
  FluidParameters p = parameters;
  p.verbose = flags.verbose;
  _solver = std::make_unique<NavierStokes>(fluid, p);
  _solver->set_inflow_rate(std::move(inflow));
}

namespace
{
/// A rigid run's part of the loop: one NavierStokes step per time step,
/// its QoIs, CSV row, fields and progress line.
class RigidSteps : public Stepper
{
public:
  RigidSteps(NavierStokes& ns, const FluidRunSettings& s, const RunLoop& loop,
             bool verbose)
      : _ns(ns), _s(s), _comm(ns.domain().mesh->comm()), _verbose(verbose),
        _qoi(ns, s, s.output_folder, loop.resume_time()),
        _series(s.write_time_series && mpi_rank(_comm) == 0,
                s.output_folder / "time_series.csv", header(ns),
                loop.kept_rows())
  {
    _rank = mpi_rank(_comm);
    if (s.output_interval > 0 && (s.write_velocity || s.write_pressure))
      _fields = std::make_unique<output::FieldSeries>(
          _comm, s.output_folder / "fluid.xdmf", *ns.domain().mesh,
          loop.resume_time(), std::vector<std::string>{},
          std::vector{s.aneurysm_region});
  }

  /// The columns: with several outlets Q_out is their sum and P_out
  /// outlet_1's, and each outlet's Q_out_k, P_out_k follow at the end.
  static std::string header(const NavierStokes& ns)
  {
    std::string h = "t,Q_in,Q_out,P_out,p_in_mean,newton,krylov,"
                    "time_assemble,time_solve,time_step";
    for (int k = 1; ns.num_outlets() > 1 && k <= ns.num_outlets(); ++k)
      h += ",Q_out_" + std::to_string(k) + ",P_out_" + std::to_string(k);
    return h;
  }

  void step(int k) override
  {
    const double t = k * _s.dt;
    _report = _ns.solve_step(t, _s.dt);
    if (!all_finite(_comm, _ns.solution()->x()->array()))
      throw NotFinite("rigid step " + std::to_string(k) +
                      " (t = " + std::to_string(t) +
                      " s): velocity or pressure has NaN or Inf values");
    _ns.advance(_s.dt);
  }

  void write_outputs(int k) override
  {
    const double t = k * _s.dt;
    const bool output = _s.output_interval > 0 && k % _s.output_interval == 0;
    _qoi.record(t, _s.dt, output);
    if (output && _fields)
    {
      if (_s.write_velocity)
        _fields->write(*_ns.vertex_velocity(), t); // P2: its vertex values
      if (_s.write_pressure)
        _fields->write(*_ns.pressure(), t);
      _fields->flush();
    }
    const double p_in = _ns.mean_inlet_pressure();
    if (_rank == 0 && _series.active())
    {
      const StepReport& r = _report;
      std::ostringstream row;
      row << std::setprecision(10) << t << ',' << r.q_in << ',' << r.q_out
          << ',' << r.p_out << ',' << p_in << ',' << r.newton_iterations << ','
          << r.krylov_iterations << ',' << r.time_assemble << ','
          << r.time_solve << ',' << r.time_total;
      for (std::size_t i = 0; r.q_outlets.size() > 1 && i < r.q_outlets.size();
           ++i)
        row << ',' << r.q_outlets[i] << ',' << r.p_outlets[i];
      _series.row(row.str());
    }
  }

  void print_step(int k, const StepProgress& progress, double seconds) override
  {
    if (_rank != 0 || !_s.log_steps)
      return;
    const double t = k * _s.dt;
    const StepReport& r = _report;
    std::printf("%s  t = %.4f s  Newton %d  Q_in %.4e m^3/s  P_out %.1f "
                "Pa  %.3g s  %s\n",
                progress.counter().c_str(), t, r.newton_iterations, r.q_in,
                r.p_out, seconds, progress.eta().c_str());
    // The benchmarks under bench/ read this line (--verbose).
    if (_verbose)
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

  void write_state(checkpoint::Writer& out) const override
  {
    _ns.write_checkpoint(out, "fluid/");
    _qoi.write_checkpoint(out, "qoi/");
  }

  void read_state(const checkpoint::Reader& in) override
  {
    _ns.read_checkpoint(in, "fluid/");
    _qoi.read_checkpoint(in, "qoi/");
  }

  void finish() override { _qoi.finish(); }

private:
  NavierStokes& _ns;
  const FluidRunSettings& _s;
  MPI_Comm _comm;
  int _rank = 0;
  bool _verbose;
  FlowQoiRecorder _qoi;
  output::CsvSeries _series;
  std::unique_ptr<output::FieldSeries> _fields;
  StepReport _report; // of the last step
};
} // namespace

void RigidFlowRun::run()
{
  const FluidRunSettings& s = _settings;
  RunLoop loop(_solver->domain().mesh->comm(),
               static_cast<int>(std::lround(s.t_end / s.dt)), s.dt,
               s.output_folder, s.checkpoints, _flags);
  RigidSteps steps(*_solver, s, loop, _flags.verbose);
  loop.run(steps);
}
} // namespace anxfsi::fluid
