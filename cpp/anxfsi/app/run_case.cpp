// Running a case from its file.
#include "anxfsi/app/run_case.h"
#include "anxfsi/app/domain_source.h"
#include "anxfsi/app/output_folder.h"
#include "anxfsi/app/petsc_options.h"
#include "anxfsi/app/solver_settings.h"
#include "anxfsi/app/summary.h"
#include "anxfsi/checkpoint/checkpoint.h"
#include <chrono>
#include <ctime>
#include <exception>
#include <fstream>
#include <iomanip>
#include <iostream>

namespace anxfsi::app
{
namespace fs = std::filesystem;

namespace
{
/// Removes a previous run's completion marker and, when the run returns
/// normally, writes a new one once every output object declared after it
/// has been destroyed (files closed): a folder holding the marker is a
/// complete run.
class CompletionMarker
{
public:
  CompletionMarker(MPI_Comm comm, const config::Case& c)
      : _comm(comm), _case(c.name), _folder(c.output.directory),
        _start(std::chrono::steady_clock::now()),
        _exceptions(std::uncaught_exceptions())
  {
    MPI_Comm_rank(comm, &_rank);
    MPI_Comm_size(comm, &_size);
    if (_rank == 0)
      fs::remove(_folder / completion_marker);
  }

  ~CompletionMarker()
  {
    if (std::uncaught_exceptions() > _exceptions)
      return; // a failed run
    MPI_Barrier(_comm);
    if (_rank != 0)
      return;
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - _start)
            .count();
    const std::time_t now = std::time(nullptr);
    std::ofstream out(_folder / completion_marker);
    out << "# written last by a successful anxfsi run\ncase = \"" << _case
        << "\"\nranks = " << _size << "\nwall_time = " << seconds
        << " # s\nfinished = "
        << std::put_time(std::gmtime(&now), "%Y-%m-%dT%H:%M:%SZ") << "\n";
  }

private:
  MPI_Comm _comm;
  std::string _case;
  fs::path _folder;
  std::chrono::steady_clock::time_point _start;
  int _exceptions, _rank = 0, _size = 1;
};

/// What this build cannot run with this case, refused before the output
/// folder or a mesh is touched, and by --dry-run too (exit code 3).
void check_available(const config::Case& c, const RunOptions& options)
{
  const config::PhysicsSection& p = c.physics;
  if (p.fluid && !p.solid)
  {
    const config::BoundaryCondition* inlet = c.boundary("inlet");
    if (inlet->type != "parabolic_inflow")
      throw NotAvailable("rigid runs support a parabolic_inflow inlet only "
                         "(boundary.inlet.type = \"" +
                         inlet->type + "\")");
  }
  if (p.solid && !p.fluid && !options.restart.empty())
    throw NotAvailable("solid-only runs cannot restart (--restart)");
}

/// The settings the run gives its solvers, built and checked as the
/// solvers check them, before any mesh is read: a dry run refuses exactly
/// what a run refuses (issue #17). The case reader has checked every key
/// already; this covers what the settings add to them (the outlet law, the
/// coupled run's Newton settings, the run's times and QoIs, the inflow).
void check_run_settings(const config::Case& c)
{
  const config::PhysicsSection& p = c.physics;
  if (p.fluid && !p.solid)
  {
    fluid_parameters(c).validate();
    rigid_run_settings(c).validate();
    inflow_rate(*c.boundary("inlet"));
  }
  else if (p.solid && !p.fluid)
    solid_run_settings(c).validate();
  else
  {
    fluid_parameters(c).validate();
    solid_parameters(c).validate();
    mesh_motion_parameters(c).validate();
    coupling_parameters(c).validate();
    fsi_settings(c).validate(); // builds the inflow too
  }
}

/// "anxfsi: results in DIR (the files the run wrote)", on rank 0.
void report_results(const fs::path& folder)
{
  std::string files;
  for (const char* name :
       {"fluid.xdmf", "solid.xdmf", "wall.xdmf", "displacement.xdmf",
        "time_series.csv", "history.csv"})
    if (fs::exists(folder / name))
      files += (files.empty() ? "" : ", ") + std::string(name);
  std::cout << "anxfsi: results in " << folder.string() << " ("
            << (files.empty() ? "no files were asked for" : files) << ")\n";
}
} // namespace

int run_case(MPI_Comm comm, const RunOptions& options)
{
  int rank;
  MPI_Comm_rank(comm, &rank);
  config::Case c = config::parse_case(options.case_file, options.overrides);
  if (!options.output.empty())
    c.output.directory = options.output;
  check_available(c, options);
  check_run_settings(c);
  const std::vector<std::string> prefixes = solver_prefixes(c);

  if (options.dry_run)
  {
    check_output_path(c.output.directory);
    check_petsc_prefixes(c, prefixes);
    if (rank == 0)
    {
      print_case_plan(std::cout, c);
      std::cout << "\n" << config::to_toml(c);
    }
    return 0;
  }

  // Before any mesh is read or solve starts: can the results be written?
  prepare_output_folder(comm, c.output.directory);
  const CompletionMarker marker(comm, c);
  write_text_file(comm, c.output.directory / "effective_case.toml",
                  config::to_toml(c));
  if (rank == 0)
    print_case_plan(std::cout, c);
  apply_petsc_options(c, prefixes);
  // Found before the mesh is read, so a missing checkpoint costs nothing.
  std::filesystem::path restart;
  if (options.restart == "latest")
    restart = checkpoint::latest(comm, c.output.directory / "checkpoints");
  else if (!options.restart.empty())
    restart = options.restart;
  if (!restart.empty() && rank == 0)
    std::cout << "restart: from " << restart.string() << "\n";
  Domain domain = load_domain(comm, c);
  print_domain_summary(std::cout, domain, c.solid.displacement_degree);

  const config::PhysicsSection& p = c.physics;
  // The solvers check their [petsc.PREFIX] options once they are set up.
  name_petsc_option_errors(
      c,
      [&]
      {
        if (p.fluid && !p.solid)
        {
          const config::BoundaryCondition* inlet = c.boundary("inlet");
          fluid::FluidRunSettings settings = rigid_run_settings(c);
          settings.checkpoints.restart = restart;
          settings.verbose = options.verbose;
          fluid::FluidParameters flow = fluid_parameters(c);
          flow.verbose = options.verbose;
          fluid::RigidFlowRun run(*domain.fluid, flow, settings,
                                  inflow_rate(*inlet));
          run.run();
          return;
        }
        if (p.solid && !p.fluid)
        {
          solid::SolidRunSettings settings = solid_run_settings(c);
          settings.solid.newton_monitor = options.verbose;
          solid::SolidRun run(*domain.solid, settings);
          run.run();
          return;
        }
        run_coupled(domain, c, restart, options.verbose);
      });
  if (rank == 0)
    report_results(c.output.directory);
  return 0;
}

std::vector<fsi::FsiStepRecord>
run_coupled(const Domain& domain, const config::Case& c,
            const std::filesystem::path& restart, bool verbose)
{
  fsi::FsiSettings settings = fsi_settings(c);
  settings.checkpoints.restart = restart;
  settings.verbose = verbose;
  fluid::FluidParameters flow = fluid_parameters(c);
  flow.verbose = verbose;
  solid::SolidParameters wall = solid_parameters(c);
  wall.newton_monitor = verbose;
  motion::MeshMotionParameters motion = mesh_motion_parameters(c);
  motion.monitor = verbose;
  fsi::FsiRun run(*domain.fluid, *domain.solid, domain.num_interface_nodes,
                  flow, wall, motion, coupling_parameters(c), settings);
  return run.run();
}
} // namespace anxfsi::app
