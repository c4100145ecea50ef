// The partitioned FSI time loop.
#include "anxfsi/fsi/fsi_run.h"
#include "anxfsi/checkpoint/checkpoint.h"
#include "anxfsi/core/errors.h"
#include "anxfsi/core/mesh_measures.h"
#include "anxfsi/core/mpi.h"
#include "anxfsi/core/step_progress.h"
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

struct FsiRun::Impl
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
  std::optional<checkpoint::RestartPoint> restart;
  int last_checkpoint = -1; // step of the last checkpoint written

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
    add(settings.write_velocity, fluid_file.get(), fluid->velocity());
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

  void write_state(checkpoint::Writer& out) const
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

  void write_checkpoint(int n)
  {
    const double dt = settings.dt;
    checkpoint::write_checkpoint(comm, settings.checkpoints, n, n * dt, dt,
                                 [&](checkpoint::Writer& w)
                                 { write_state(w); });
    last_checkpoint = n;
  }

  /// The outputs at the first step of the run: the initial fields, or on a
  /// restart those the files hold already.
  void start_outputs(int first)
  {
    const double t_first = (first - 1) * settings.dt;
    if (!restart)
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
  void print_step(const FsiStepRecord& r, const StepProgress& progress,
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
    if (settings.verbose)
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

  /// After step n (from t) failed: the last converged state into the XDMF
  /// files and, if checkpoints are on, a checkpoint; then what failed and
  /// where the last good state is, on rank 0.
  void keep_failed_step(int n, double t, const std::exception& e)
  {
    const auto& s = settings;
    write_last_state();
    // The solvers' committed levels are still those of step n - 1.
    if (s.checkpoints.enabled() && last_checkpoint != n - 1 && n > 1)
    {
      try
      {
        write_checkpoint(n - 1);
      }
      catch (const std::exception& ce)
      {
        if (rank == 0)
          std::cerr << "anxfsi: could not checkpoint step " << n - 1 << ": "
                    << ce.what() << "\n";
      }
    }
    if (rank != 0)
      return;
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
};

FsiRun::FsiRun(const TaggedMesh& fluid_mesh, const TaggedMesh& solid_mesh,
               std::int64_t num_interface_nodes,
               const fluid::FluidParameters& fluid_parameters,
               const solid::SolidParameters& solid_parameters,
               const motion::MeshMotionParameters& motion_parameters,
               const coupling::CouplingParameters& coupling_parameters,
               const FsiSettings& settings)
    : _impl(std::make_unique<Impl>())
{
  Impl& m = *_impl;
  m.fluid_mesh = fluid_mesh;
  m.solid_mesh = solid_mesh;
  m.num_interface_nodes = num_interface_nodes;
  m.settings = settings;
  m.bdf_order = fluid_parameters.bdf_order;
  m.comm = fluid_mesh.mesh->comm();
  MPI_Comm_rank(m.comm, &m.rank);

  m.fluid = std::make_unique<fluid::NavierStokes>(fluid_mesh, fluid_parameters);
  if (settings.inlet_pressure)
    m.fluid->set_inlet_pressure(settings.inlet_pressure);
  else if (settings.inflow_rate)
    m.fluid->set_inflow_rate(settings.inflow_rate);
  else
    throw std::runtime_error("FsiRun: neither an inflow rate nor an inlet "
                             "pressure was given");
  m.solid =
      std::make_unique<solid::Hyperelasticity>(solid_mesh, solid_parameters);
  m.motion =
      std::make_unique<motion::MeshMotion>(fluid_mesh, motion_parameters);

  // The fluid and the mesh motion are P1: they meet the wall at its
  // vertices, whatever the wall's degree.
  m.motion_map = std::make_unique<coupling::InterfaceMap>(
      *m.motion->space(), *m.solid->vertex_space(), num_interface_nodes);
  m.velocity_map = std::make_unique<coupling::InterfaceMap>(
      *m.fluid->velocity_space(), *m.solid->vertex_space(),
      num_interface_nodes);
  m.loop = std::make_unique<coupling::CouplingLoop>(m.comm, coupling_parameters,
                                                    num_interface_nodes);
  m.motion_to_velocity =
      block_dof_map(*m.motion->space(), *m.fluid->velocity_space());
  m.interface_displacement = std::make_shared<Function>(m.motion->space());
  m.wall_force = std::make_shared<Function>(m.fluid->velocity_space());

  const std::size_t n = 3 * m.velocity_map->owned_solid_dofs().size();
  m.d_n.assign(n, 0.0);

  const auto cells = fluid_mesh.cell_tags->indices();
  const auto values = fluid_mesh.cell_tags->values();
  const std::int32_t owned =
      fluid_mesh.mesh->topology().index_map(3)->size_local();
  for (std::size_t i = 0; i < cells.size(); ++i)
    if (values[i] == tags::sac && cells[i] < owned)
      m.sac_cells.push_back(cells[i]);
  m.sac_volume_reference = m.sac_volume();
  m.dome =
      std::make_unique<solid::DomeVolume>(solid_mesh, m.solid->vertex_space());

  if (!settings.probes.empty())
  {
    std::vector<std::array<double, 3>> points;
    for (auto& p : settings.probes)
      points.push_back(p.x);
    m.probe = std::make_unique<fluid::PointProbe>(solid_mesh.mesh, points);
  }

  // A restart continues the output files after the checkpoint's time.
  m.restart = checkpoint::open_restart(m.comm, settings.checkpoints);
  std::optional<double> resume;
  std::optional<std::size_t> keep_rows;
  if (m.restart)
  {
    resume = m.restart->time;
    keep_rows = m.restart->step;
  }
  if (m.rank == 0)
    fs::create_directories(settings.output_folder);
  MPI_Barrier(m.comm);
  m.columns = time_series_columns(settings.probes);
  m.series = std::make_unique<output::CsvSeries>(
      m.rank == 0, settings.output_folder / "time_series.csv",
      time_series_header(m.columns), keep_rows);
  m.qoi = std::make_unique<fluid::FlowQoiRecorder>(
      *m.fluid, settings, settings.output_folder, resume);
  if (settings.output_interval > 0)
  {
    // Written on the reference geometry (warp by the mesh displacement).
    if (settings.write_velocity || settings.write_pressure ||
        settings.write_mesh_displacement)
      m.fluid_file = std::make_unique<output::FieldSeries>(
          m.comm, settings.output_folder / "fluid.xdmf", *fluid_mesh.mesh,
          resume);
    if (settings.write_displacement)
      m.solid_file = std::make_unique<output::FieldSeries>(
          m.comm, settings.output_folder / "solid.xdmf", *solid_mesh.mesh,
          resume);
  }
  if (m.restart)
  {
    read_state(*m.restart->reader);
    m.last_checkpoint = static_cast<int>(m.restart->step);
    m.restart->reader.reset(); // close the file
  }
}

void FsiRun::write_state(checkpoint::Writer& out) const
{
  _impl->write_state(out);
}

void FsiRun::read_state(const checkpoint::Reader& in)
{
  Impl& m = *_impl;
  const auto nodes = m.velocity_map->owned_solid_nodes();
  m.fluid->read_checkpoint(in, "fluid/");
  m.solid->read_checkpoint(in, "solid/");
  m.motion->read_checkpoint(in, "motion/");
  m.motion->update_geometry();
  if (!m.loop->read_checkpoint(in, "coupling/", nodes) && m.rank == 0)
    std::cerr << "anxfsi: warning: the checkpoint's coupling history is of "
                 "another method; "
              << m.loop->accelerator().name() << " starts afresh\n";
  m.d_n = in.rows("fsi/d_n", nodes);
  m.have_d_nm1 = in.integer("fsi/have_d_nm1") != 0;
  m.d_nm1.clear();
  if (m.have_d_nm1)
    m.d_nm1 = in.rows("fsi/d_nm1", nodes);
  m.qoi->read_checkpoint(in, "qoi/");
}

FsiRun::~FsiRun() = default;

FsiStepRecord FsiRun::step(int n, double t)
{
  Impl& m = *_impl;
  const double dt = m.settings.dt, t1 = t + dt;
  FsiStepRecord record;
  record.step = n;
  record.t = t1;
  double t_fluid = 0, t_solid = 0, t_motion = 0;
  motion::MotionQuality quality;

  std::vector<double> x = m.loop->predict(m.d_n, m.d_nm1);
  int k = 0;
  auto fluid_then_solid = [&](std::span<const double> xk, std::span<double> y)
  {
    // Γ_FSI displacement -> mesh motion -> mesh velocity; the wall moves
    // with the mesh, so the fluid's wall velocity is the mesh velocity.
    auto start = std::chrono::steady_clock::now();
    std::span<double> d = m.interface_displacement->x()->mutable_array();
    std::fill(d.begin(), d.end(), 0.0);
    m.motion_map->interface_to_fluid(xk, d, 3);
    m.motion->set_interface_displacement(*m.interface_displacement);
    m.motion->solve();
    quality = m.motion->update_geometry();
    auto w = m.motion->compute_mesh_velocity(dt, m.bdf_order);
    copy_blocks(*w, *m.fluid->mesh_velocity(), m.motion_to_velocity, 3);
    copy_blocks(*w, *m.fluid->wall_velocity(), m.motion_to_velocity, 3);
    m.fluid->mesh_velocity()->x()->scatter_fwd();
    m.fluid->wall_velocity()->x()->scatter_fwd();
    t_motion += seconds_since(start);

    start = std::chrono::steady_clock::now();
    const fluid::StepReport fr = m.fluid->solve_step(t1, dt, k > 0);
    if (!fr.converged)
      throw std::runtime_error("fluid Newton did not converge in coupling "
                               "step " +
                               std::to_string(n));
    record.fluid_newton += fr.newton_iterations;
    record.fluid_jacobians += fr.jacobian_assemblies;
    record.q_in = fr.q_in;
    record.q_out = fr.q_out;
    record.p_out = fr.p_out;
    m.fluid->wall_force(*m.wall_force);
    t_fluid += seconds_since(start);

    start = std::chrono::steady_clock::now();
    auto f = m.solid->nodal_force();
    std::fill(f->x()->mutable_array().begin(), f->x()->mutable_array().end(),
              0.0);
    m.velocity_map->fluid_to_solid(*m.wall_force, *f);
    const solid::NewtonReport sr = m.solid->solve_step(t, dt);
    record.solid_newton += sr.iterations;
    record.solid_factorisations += sr.factorisations;
    record.time_solid_jacobian += sr.time_jacobian;
    record.time_solid_linear += sr.time_linear_solve;
    record.time_solid_residual += sr.time_residual;
    m.velocity_map->solid_to_interface(
        m.solid->vertex_displacement()->x()->array(), y, 3);
    t_solid += seconds_since(start);
    ++k;
  };
  const coupling::CouplingSummary summary =
      m.loop->solve(n, x, fluid_then_solid);

  // No NaN reaches a checkpoint or an output file unnoticed.
  using Field = std::pair<const char*, std::shared_ptr<const Function>>;
  for (const auto& [name, field] :
       {Field{"fluid velocity and pressure", m.fluid->solution()},
        Field{"solid displacement", m.solid->displacement()},
        Field{"mesh displacement", m.motion->displacement()}})
    if (!all_finite(m.comm, field->x()->array()))
      throw NotFinite("coupled step " + std::to_string(n) +
                      " (t = " + std::to_string(t1) + " s): the " + name +
                      " has NaN or Inf values");
  m.fluid->advance(dt);
  m.solid->advance();
  m.motion->advance();
  m.d_nm1 = std::move(m.d_n);
  m.d_n = x;
  m.have_d_nm1 = true;

  record.sub_iterations = summary.iterations;
  record.residual = summary.residual;
  double local = 0;
  for (std::size_t i = 0; i < x.size(); i += 3)
    local = std::max(local, std::hypot(x[i], x[i + 1], x[i + 2]));
  MPI_Allreduce(&local, &record.max_displacement, 1, MPI_DOUBLE, MPI_MAX,
                m.comm);
  if (m.sac_volume_reference > 0)
    record.sac_volume_change = m.sac_volume() / m.sac_volume_reference - 1;
  if (!m.dome->empty())
    record.dome_volume_change =
        m.dome->volume(*m.solid->vertex_displacement()) /
            m.dome->reference_volume() -
        1;
  record.min_volume_ratio = quality.min_volume_ratio;
  record.min_shape = quality.min_shape;
  record.time_fluid = t_fluid;
  record.time_solid = t_solid;
  record.time_motion = t_motion;
  if (m.probe)
    record.probe_values = m.probe->evaluate(*m.solid->displacement());
  return record;
}

std::vector<FsiStepRecord> FsiRun::run()
{
  Impl& m = *_impl;
  const auto& s = m.settings;
  const int steps = static_cast<int>(std::llround(s.t_end / s.dt));
  const int first = m.restart ? static_cast<int>(m.restart->step) + 1 : 1;
  m.start_outputs(first);
  std::vector<FsiStepRecord> records;
  StepProgress progress(steps);
  for (int n = first; n <= steps; ++n)
  {
    const double t = (n - 1) * s.dt;
    FsiStepRecord r;
    progress.start(n);
    try
    {
      r = step(n, t);
    }
    catch (const std::exception& e)
    {
      m.keep_failed_step(n, t, e);
      throw;
    }
    records.push_back(r);
    const bool output = s.output_interval > 0 && n % s.output_interval == 0;
    m.qoi->record(r.t, s.dt, output);
    m.write_row(r);
    const double seconds = progress.finish();
    m.print_step(r, progress, seconds);
    if (output)
      m.write_fields(r.t);
    m.save_state(r.t);
    if (s.checkpoints.due(n, steps))
      m.write_checkpoint(n);
  }
  m.qoi->finish();
  return records;
}
} // namespace anxfsi::fsi
