// The partitioned FSI time loop.
#include "anxfsi/fsi/fsi_run.h"
#include "anxfsi/checkpoint/checkpoint.h"
#include "anxfsi/core/errors.h"
#include "anxfsi/core/mesh_measures.h"
#include "anxfsi/core/mpi.h"
#include "anxfsi/core/tags.h"
#include "anxfsi/coupling/coupling_errors.h"
#include "anxfsi/coupling/coupling_loop.h"
#include "anxfsi/coupling/interface_map.h"
#include "anxfsi/fluid/flow_qoi_recorder.h"
#include "anxfsi/fluid/navier_stokes.h"
#include "anxfsi/fluid/point_probe.h"
#include "anxfsi/fsi/time_series_columns.h"
#include "anxfsi/motion/mesh_motion.h"
#include "anxfsi/output/csv_series.h"
#include "anxfsi/output/field_series.h"
#include "anxfsi/solid/dome_volume.h"
#include "anxfsi/solid/hyperelasticity.h"
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <optional>

namespace anxfsi::fsi
{
namespace
{
using Function = dolfinx::fem::Function<double>;
namespace fs = std::filesystem;

double seconds_since(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
      .count();
}

/// Adds the seconds of its scope to `total`, also when the scope throws: a
/// solve that fails on an update the coupling then halves cost its time.
class ScopeSeconds
{
public:
  explicit ScopeSeconds(double& total) : _total(total) {}
  ScopeSeconds(const ScopeSeconds&) = delete;
  ScopeSeconds& operator=(const ScopeSeconds&) = delete;
  ~ScopeSeconds() { _total += seconds_since(_start); }

private:
  double& _total;
  std::chrono::steady_clock::time_point _start =
      std::chrono::steady_clock::now();
};

/// Block-dof map from space a to space b on the same mesh and element (two
/// collapsed P1 vector spaces number their dofs differently).
std::vector<std::int32_t> block_dof_map(const dolfinx::fem::FunctionSpace& a,
                                        const dolfinx::fem::FunctionSpace& b)
{
  const auto& da = *a.dofmap();
  const auto& db = *b.dofmap();
  auto map = da.index_map;
  std::vector<std::int32_t> to_b(map->size_local() + map->num_ghosts(), -1);
  const std::int32_t num_cells = da.list().num_nodes();
  for (std::int32_t c = 0; c < num_cells; ++c)
  {
    auto ca = da.cell_dofs(c);
    auto cb = db.cell_dofs(c);
    for (std::size_t j = 0; j < ca.size(); ++j)
      to_b[ca[j]] = cb[j];
  }
  return to_b;
}

void copy_blocks(const Function& from, Function& to,
                 const std::vector<std::int32_t>& map, int bs)
{
  std::span<const double> a = from.x()->array();
  std::span<double> b = to.x()->mutable_array();
  for (std::size_t i = 0; i < map.size(); ++i)
    for (int k = 0; k < bs; ++k)
      b[bs * map[i] + k] = a[bs * i + k];
}
} // namespace

struct FsiRun::Impl : Stepper
{
  TaggedMesh fluid_mesh, solid_mesh;
  std::int64_t num_interface_nodes;
  FsiSettings settings;
  int bdf_order;
  MPI_Comm comm;
  int rank = 0;

  std::unique_ptr<fluid::NavierStokes> fluid;
  std::unique_ptr<solid::Hyperelasticity> solid;
  std::unique_ptr<motion::MeshMotion> motion;
  std::unique_ptr<coupling::InterfaceMap> motion_map, velocity_map;
  std::unique_ptr<coupling::CouplingLoop> loop;
  std::unique_ptr<fluid::PointProbe> probe;
  std::vector<std::int32_t> motion_to_velocity;
  std::shared_ptr<Function> interface_displacement, wall_force;

  std::vector<double> d_n, d_nm1; // converged interface displacements
  bool have_d_nm1 = false;        // (on every rank: d_nm1 may be empty)
  std::vector<std::int32_t> sac_cells;
  double sac_volume_reference = 0;
  std::unique_ptr<solid::DomeVolume> dome;

  std::vector<TimeSeriesColumn> columns; // of series
  std::unique_ptr<output::CsvSeries> series;
  std::unique_ptr<output::FieldSeries> fluid_file, solid_file;
  std::unique_ptr<fluid::FlowQoiRecorder> qoi;
  RunFlags flags;
  std::unique_ptr<RunLoop> run_loop;
  std::vector<FsiStepRecord> records;
  FsiStepRecord last; // of the last step

  // The last converged state, for the XDMF files after a failed step
  // (the failed sub-iterations have overwritten the solvers' fields).
  std::vector<std::shared_ptr<Function>> saved;
  double t_saved = 0, t_written = -1;

  double sac_volume() const
  {
    std::vector<double> v = signed_cell_volumes(*fluid_mesh.mesh);
    double local = 0, global = 0;
    for (std::int32_t c : sac_cells)
      local += std::abs(v[c]);
    MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_SUM, comm);
    return global;
  }

  /// The fields asked for (FsiSettings::write_*), each with its file.
  std::vector<std::pair<output::FieldSeries*, std::shared_ptr<const Function>>>
  fields() const
  {
    std::vector<
        std::pair<output::FieldSeries*, std::shared_ptr<const Function>>>
        chosen;
    auto add = [&](bool asked, output::FieldSeries* file,
                   std::shared_ptr<const Function> f)
    {
      if (file && asked)
        chosen.emplace_back(file, std::move(f));
    };
    add(settings.write_velocity, fluid_file.get(), fluid->vertex_velocity());
    add(settings.write_pressure, fluid_file.get(), fluid->pressure());
    add(settings.write_mesh_displacement, fluid_file.get(),
        motion->displacement());
    // The wall at its vertices: XDMF shows fields of the mesh's degree.
    add(settings.write_displacement, solid_file.get(),
        solid->vertex_displacement());
    return chosen;
  }

  void flush_files()
  {
    for (auto* file : {fluid_file.get(), solid_file.get()})
      if (file)
        file->flush();
  }

  void write_fields(double t)
  {
    for (auto& [file, f] : fields())
      file->write(*f, t);
    flush_files();
    t_written = t;
  }

  void save_state(double t)
  {
    t_saved = t;
    auto f = fields();
    if (saved.empty())
      for (auto& [file, g] : f)
      {
        saved.push_back(std::make_shared<Function>(g->function_space()));
        saved.back()->name = g->name;
      }
    for (std::size_t i = 0; i < f.size(); ++i)
    {
      std::span<const double> from = f[i].second->x()->array();
      std::copy(from.begin(), from.end(),
                saved[i]->x()->mutable_array().begin());
    }
  }

  /// After a failed step: the last converged state into the XDMF files
  /// (unless written already), then close them so they stay readable.
  void write_last_state()
  {
    if (!saved.empty() && t_saved != t_written)
    {
      auto f = fields();
      for (std::size_t i = 0; i < f.size(); ++i)
        f[i].first->write(*saved[i], t_saved);
    }
    for (auto* file : {fluid_file.get(), solid_file.get()})
      if (file)
        file->close();
  }

  void write_state(checkpoint::Writer& out) const override
  {
    const auto nodes = velocity_map->owned_solid_nodes();
    fluid->write_checkpoint(out, "fluid/");
    solid->write_checkpoint(out, "solid/");
    motion->write_checkpoint(out, "motion/");
    loop->write_checkpoint(out, "coupling/", nodes);
    out.add_rows("fsi/d_n", nodes, d_n, 3);
    out.add_integer("fsi/have_d_nm1", have_d_nm1);
    if (have_d_nm1)
      out.add_rows("fsi/d_nm1", nodes, d_nm1, 3);
    qoi->write_checkpoint(out, "qoi/");
  }

  /// The outputs at the first step of the run: the initial fields, or on a
  /// restart those the files hold already.
  void start_outputs()
  {
    const double t_first = (run_loop->first_step() - 1) * settings.dt;
    if (!run_loop->resume_time())
      write_fields(0.0);
    else
      t_written = t_first; // in the files already
    save_state(t_first);
  }

  /// The step's row of time_series.csv, flushed: the file survives a
  /// killed run.
  void write_row(const FsiStepRecord& r)
  {
    if (rank == 0)
      series->row(time_series_row(columns, r));
  }

  /// The step's line on stdout (with verbose, a second one of its phase
  /// times and solver counts).
  void print_record(const FsiStepRecord& r, const StepProgress& progress,
                    double seconds) const
  {
    if (rank != 0)
      return;
    std::cout << std::setprecision(4) << progress.counter() << "  t = " << r.t
              << " s  sub-iterations " << r.sub_iterations << "  |r| "
              << r.residual << " m  max |u| " << r.max_displacement * 1e3
              << " mm  ";
    // A case without sac cells (the tube) has no sac volume change.
    if (sac_volume_reference > 0)
      std::cout << "dV_sac " << 100 * r.sac_volume_change << " %  ";
    if (!dome->empty())
      std::cout << "dV_dome " << 100 * r.dome_volume_change << " %  ";
    std::cout << std::setprecision(3) << seconds << " s  " << progress.eta()
              << "\n";
    if (flags.verbose)
      std::cout << std::setprecision(4) << "  Q_in " << r.q_in << "  P_out "
                << r.p_out << " Pa  min det J ratio " << r.min_volume_ratio
                << "  min shape " << r.min_shape << "  fluid/solid/motion "
                << r.time_fluid << "/" << r.time_solid << "/" << r.time_motion
                << " s  (solid: J " << r.time_solid_jacobian << " s, solves "
                << r.time_solid_linear << " s, residuals "
                << r.time_solid_residual << " s; Newton fluid "
                << r.fluid_newton << " (" << r.fluid_jacobians
                << " Jacobians), solid " << r.solid_newton << ", "
                << r.solid_factorisations << " factorisations)\n";
    std::cout << std::flush;
  }

  // Stepper: the loop's phases.
  void step(int n) override { last = solve_step(n, (n - 1) * settings.dt); }

  void write_outputs(int n) override
  {
    const FsiStepRecord& r = last;
    records.push_back(r);
    const bool output =
        settings.output_interval > 0 && n % settings.output_interval == 0;
    qoi->record(r.t, settings.dt, output);
    write_row(r);
    if (output)
      write_fields(r.t);
    save_state(r.t);
  }

  void print_step(int, const StepProgress& progress, double seconds) override
  {
    print_record(last, progress, seconds);
  }

  void keep_last_state(int) override { write_last_state(); }

  /// After step n failed: what failed and where the last good state is,
  /// on rank 0.
  void report_failure(int n, const std::exception& e,
                      int last_checkpoint) override
  {
    const auto& s = settings;
    if (rank != 0)
      return;
    const double t = (n - 1) * s.dt;
    std::cerr << "anxfsi: coupled step " << n << " (t = " << t << " -> "
              << t + s.dt << " s) failed: " << e.what() << "\n";
    if (auto* c = dynamic_cast<const coupling::CouplingError*>(&e))
    {
      std::cerr << "anxfsi: interface residuals |r|/sqrt(N) [m] of step "
                << c->step() << ":";
      for (double v : c->residuals())
        std::cerr << " " << std::setprecision(4) << v;
      std::cerr << "\n";
    }
    std::cerr << "anxfsi: last converged step t = " << t_saved << " s; "
              << (fluid_file || solid_file ? "its fields are in "
                                           : "no fields were asked for; the "
                                             "time series is in ")
              << s.output_folder.string() << "\n";
    if (last_checkpoint >= 0)
      std::cerr << "anxfsi: last checkpoint: step " << last_checkpoint << " in "
                << s.checkpoints.folder.string()
                << " (anxfsi run CASE --restart latest)\n";
  }

  void finish() override { qoi->finish(); }

  void read_state(const checkpoint::Reader& in) override;

  // The phases of construction and of a step.
  void build_solvers(const fluid::FluidParameters& fluid_parameters,
                     const solid::SolidParameters& solid_parameters,
                     const motion::MeshMotionParameters& motion_parameters,
                     const coupling::CouplingParameters& coupling_parameters);
  void find_sac_and_probes();
  void open_outputs();
  FsiStepRecord solve_step(int n, double t);
  motion::MotionQuality move_mesh(std::span<const double> xk);
  void solve_fluid(int n, double t1, bool again, FsiStepRecord& record);
  void solve_solid(double t, std::span<double> y, FsiStepRecord& record);
  void check_finite(int n, double t1) const;
  void commit(const std::vector<double>& x);
  void measure(FsiStepRecord& record, const std::vector<double>& x,
               const motion::MotionQuality& quality) const;
};

FsiRun::FsiRun(const TaggedMesh& fluid_mesh, const TaggedMesh& solid_mesh,
               std::int64_t num_interface_nodes,
               const fluid::FluidParameters& fluid_parameters,
               const solid::SolidParameters& solid_parameters,
               const motion::MeshMotionParameters& motion_parameters,
               const coupling::CouplingParameters& coupling_parameters,
               const FsiSettings& settings, const RunFlags& flags)
    : _impl(std::make_unique<Impl>())
{
  Impl& m = *_impl;
  m.fluid_mesh = fluid_mesh;
  m.solid_mesh = solid_mesh;
  m.num_interface_nodes = num_interface_nodes;
  m.settings = settings;
  m.flags = flags;
  m.bdf_order = fluid_parameters.bdf_order;
  m.comm = fluid_mesh.mesh->comm();
  MPI_Comm_rank(m.comm, &m.rank);
  m.build_solvers(fluid_parameters, solid_parameters, motion_parameters,
                  coupling_parameters);
  m.find_sac_and_probes();
  // A restart continues the output files after the checkpoint's time.
  m.run_loop = std::make_unique<RunLoop>(
      m.comm, static_cast<int>(std::llround(settings.t_end / settings.dt)),
      settings.dt, settings.output_folder, settings.checkpoints, flags);
  m.open_outputs();
  m.run_loop->restore(m);
}

/// The three solvers (their monitors as flags.verbose says), the interface
/// maps between them and the coupling loop.
void FsiRun::Impl::build_solvers(
    const fluid::FluidParameters& fluid_parameters,
    const solid::SolidParameters& solid_parameters,
    const motion::MeshMotionParameters& motion_parameters,
    const coupling::CouplingParameters& coupling_parameters)
{
  fluid::FluidParameters flow = fluid_parameters;
  flow.verbose = flags.verbose;
  fluid = std::make_unique<fluid::NavierStokes>(fluid_mesh, flow);
  if (settings.inlet_pressure)
    fluid->set_inlet_pressure(settings.inlet_pressure);
  else if (settings.inflow_rate)
    fluid->set_inflow_rate(settings.inflow_rate);
  else
    throw std::runtime_error("FsiRun: neither an inflow rate nor an inlet "
                             "pressure was given");
  solid::SolidParameters wall = solid_parameters;
  wall.newton_monitor = flags.verbose;
  solid = std::make_unique<solid::Hyperelasticity>(solid_mesh, wall);
  motion::MeshMotionParameters mesh_motion = motion_parameters;
  mesh_motion.monitor = flags.verbose;
  motion = std::make_unique<motion::MeshMotion>(fluid_mesh, mesh_motion);

  // The mesh (affine) and its motion are P1: the fluid and the wall meet
  // at the Γ_FSI vertices, whatever their degrees. A P2 fluid gets the
  // vertex velocity interpolated to its wall dofs and gives back its force
  // by the transpose (NavierStokes::set_wall_velocity, vertex_wall_force).
  motion_map = std::make_unique<coupling::InterfaceMap>(
      *motion->space(), *solid->vertex_space(), num_interface_nodes);
  velocity_map = std::make_unique<coupling::InterfaceMap>(
      *fluid->vertex_velocity_space(), *solid->vertex_space(),
      num_interface_nodes);
  loop = std::make_unique<coupling::CouplingLoop>(comm, coupling_parameters,
                                                  num_interface_nodes);
  motion_to_velocity =
      block_dof_map(*motion->space(), *fluid->vertex_velocity_space());
  interface_displacement = std::make_shared<Function>(motion->space());
  wall_force = std::make_shared<Function>(fluid->vertex_velocity_space());
  d_n.assign(3 * velocity_map->owned_solid_dofs().size(), 0.0);
}

/// The sac cells and their reference volume, the dome, the displacement
/// probes.
void FsiRun::Impl::find_sac_and_probes()
{
  const auto cells = fluid_mesh.cell_tags->indices();
  const auto values = fluid_mesh.cell_tags->values();
  const std::int32_t owned =
      fluid_mesh.mesh->topology().index_map(3)->size_local();
  for (std::size_t i = 0; i < cells.size(); ++i)
    if (values[i] == tags::sac && cells[i] < owned)
      sac_cells.push_back(cells[i]);
  sac_volume_reference = sac_volume();
  dome = std::make_unique<solid::DomeVolume>(solid_mesh, solid->vertex_space());
  if (!settings.probes.empty())
  {
    std::vector<std::array<double, 3>> points;
    for (auto& p : settings.probes)
      points.push_back(p.x);
    probe = std::make_unique<fluid::PointProbe>(solid_mesh.mesh, points);
  }
}

/// time_series.csv, the QoI recorder and the XDMF files, continued after
/// the checkpoint's time on a restart.
void FsiRun::Impl::open_outputs()
{
  const std::optional<double> resume = run_loop->resume_time();
  columns = time_series_columns(settings.probes, fluid->num_outlets());
  series = std::make_unique<output::CsvSeries>(
      rank == 0, settings.output_folder / "time_series.csv",
      time_series_header(columns), run_loop->kept_rows());
  qoi = std::make_unique<fluid::FlowQoiRecorder>(
      *fluid, settings, settings.output_folder, resume);
  if (settings.output_interval <= 0)
    return;
  // Written on the reference geometry (warp by the mesh displacement).
  if (settings.write_velocity || settings.write_pressure ||
      settings.write_mesh_displacement)
    fluid_file = std::make_unique<output::FieldSeries>(
        comm, settings.output_folder / "fluid.xdmf", *fluid_mesh.mesh, resume,
        std::vector<std::string>{}, std::vector{settings.aneurysm_region});
  if (settings.write_displacement)
    solid_file = std::make_unique<output::FieldSeries>(
        comm, settings.output_folder / "solid.xdmf", *solid_mesh.mesh, resume);
}

void FsiRun::write_state(checkpoint::Writer& out) const
{
  _impl->write_state(out);
}

void FsiRun::read_state(const checkpoint::Reader& in) { _impl->read_state(in); }

void FsiRun::Impl::read_state(const checkpoint::Reader& in)
{
  const auto nodes = velocity_map->owned_solid_nodes();
  fluid->read_checkpoint(in, "fluid/");
  solid->read_checkpoint(in, "solid/");
  motion->read_checkpoint(in, "motion/");
  motion->update_geometry();
  if (!loop->read_checkpoint(in, "coupling/", nodes) && rank == 0)
    std::cerr << "anxfsi: warning: the checkpoint's coupling history is of "
                 "another method; "
              << loop->accelerator().name() << " starts afresh\n";
  d_n = in.rows("fsi/d_n", nodes);
  have_d_nm1 = in.integer("fsi/have_d_nm1") != 0;
  d_nm1.clear();
  if (have_d_nm1)
    d_nm1 = in.rows("fsi/d_nm1", nodes);
  qoi->read_checkpoint(in, "qoi/");
}

FsiRun::~FsiRun() = default;

FsiStepRecord FsiRun::step(int n, double t) { return _impl->solve_step(n, t); }

/// One coupled step: the fixed point on the interface displacement, each
/// sub-iteration mesh motion -> fluid -> solid; then the checks, the
/// commit and the step's quantities.
FsiStepRecord FsiRun::Impl::solve_step(int n, double t)
{
  const double dt = settings.dt, t1 = t + dt;
  FsiStepRecord record;
  record.step = n;
  record.t = t1;
  motion::MotionQuality quality;
  std::vector<double> x = loop->predict(d_n, d_nm1);
  int k = 0;
  auto fluid_then_solid = [&](std::span<const double> xk, std::span<double> y)
  {
    // Γ_FSI displacement -> mesh motion -> mesh velocity; the wall moves
    // with the mesh, so the fluid's wall velocity is the mesh velocity.
    {
      const ScopeSeconds timer(record.time_motion);
      quality = move_mesh(xk);
    }
    {
      const ScopeSeconds timer(record.time_fluid);
      solve_fluid(n, t1, k > 0, record);
    }
    const ScopeSeconds timer(record.time_solid);
    solve_solid(t, y, record);
    ++k;
  };
  const coupling::CouplingSummary summary = loop->solve(n, x, fluid_then_solid);
  check_finite(n, t1);
  commit(x);
  record.sub_iterations = summary.iterations;
  record.residual = summary.residual;
  measure(record, x, quality);
  return record;
}

/// The mesh moved to the interface displacement xk, its velocity the
/// fluid's mesh and wall velocity.
motion::MotionQuality FsiRun::Impl::move_mesh(std::span<const double> xk)
{
  std::span<double> d = interface_displacement->x()->mutable_array();
  std::fill(d.begin(), d.end(), 0.0);
  motion_map->interface_to_fluid(xk, d, 3);
  motion->set_interface_displacement(*interface_displacement);
  motion->solve();
  const motion::MotionQuality quality = motion->update_geometry();
  auto w = motion->compute_mesh_velocity(settings.dt, bdf_order);
  copy_blocks(*w, *fluid->mesh_velocity(), motion_to_velocity, 3);
  fluid->mesh_velocity()->x()->scatter_fwd();
  fluid->set_wall_velocity(*fluid->mesh_velocity());
  return quality;
}

/// The fluid on the moved mesh, then its force on the wall.
void FsiRun::Impl::solve_fluid(int n, double t1, bool again,
                               FsiStepRecord& record)
{
  const fluid::StepReport fr = fluid->solve_step(t1, settings.dt, again);
  if (!fr.converged)
    throw std::runtime_error("fluid Newton did not converge in coupling "
                             "step " +
                             std::to_string(n));
  record.fluid_newton += fr.newton_iterations;
  record.fluid_jacobians += fr.jacobian_assemblies;
  record.q_in = fr.q_in;
  record.q_out = fr.q_out;
  record.p_out = fr.p_out;
  record.q_outlets = fr.q_outlets;
  record.p_outlets = fr.p_outlets;
  fluid->vertex_wall_force(*wall_force);
}

/// The wall under the fluid's force; its interface displacement into y.
void FsiRun::Impl::solve_solid(double t, std::span<double> y,
                               FsiStepRecord& record)
{
  auto f = solid->nodal_force();
  std::fill(f->x()->mutable_array().begin(), f->x()->mutable_array().end(),
            0.0);
  velocity_map->fluid_to_solid(*wall_force, *f);
  const solid::NewtonReport sr = solid->solve_step(t, settings.dt);
  record.solid_newton += sr.iterations;
  record.solid_factorisations += sr.factorisations;
  record.time_solid_jacobian += sr.time_jacobian;
  record.time_solid_linear += sr.time_linear_solve;
  record.time_solid_residual += sr.time_residual;
  velocity_map->solid_to_interface(solid->vertex_displacement()->x()->array(),
                                   y, 3);
}

/// No NaN reaches a checkpoint or an output file unnoticed.
void FsiRun::Impl::check_finite(int n, double t1) const
{
  using Field = std::pair<const char*, std::shared_ptr<const Function>>;
  for (const auto& [name, field] :
       {Field{"fluid velocity and pressure", fluid->solution()},
        Field{"solid displacement", solid->displacement()},
        Field{"mesh displacement", motion->displacement()}})
    if (!all_finite(comm, field->x()->array()))
      throw NotFinite("coupled step " + std::to_string(n) +
                      " (t = " + std::to_string(t1) + " s): the " + name +
                      " has NaN or Inf values");
}

/// The converged step becomes the solvers' previous level.
void FsiRun::Impl::commit(const std::vector<double>& x)
{
  fluid->advance(settings.dt);
  solid->advance();
  motion->advance();
  d_nm1 = std::move(d_n);
  d_n = x;
  have_d_nm1 = true;
}

/// The wall motion, the sac and dome volumes, the mesh quality and the
/// probes after the step.
void FsiRun::Impl::measure(FsiStepRecord& record, const std::vector<double>& x,
                           const motion::MotionQuality& quality) const
{
  double local = 0;
  for (std::size_t i = 0; i < x.size(); i += 3)
    local = std::max(local, std::hypot(x[i], x[i + 1], x[i + 2]));
  MPI_Allreduce(&local, &record.max_displacement, 1, MPI_DOUBLE, MPI_MAX, comm);
  if (sac_volume_reference > 0)
    record.sac_volume_change = sac_volume() / sac_volume_reference - 1;
  if (!dome->empty())
    record.dome_volume_change =
        dome->volume(*solid->vertex_displacement()) / dome->reference_volume() -
        1;
  record.min_volume_ratio = quality.min_volume_ratio;
  record.min_shape = quality.min_shape;
  if (probe)
    record.probe_values = probe->evaluate(*solid->displacement());
}

std::vector<FsiStepRecord> FsiRun::run()
{
  Impl& m = *_impl;
  m.start_outputs();
  m.run_loop->run(m);
  return m.records;
}
} // namespace anxfsi::fsi
