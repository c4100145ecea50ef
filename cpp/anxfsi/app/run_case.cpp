// Running a case from its file.
#include "anxfsi/app/run_case.h"
#include "anxfsi/app/aneurysm_marker.h"
#include "anxfsi/app/domain_source.h"
#include "anxfsi/app/exit_codes.h"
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
  const RunKind kind = run_kind(c);
  if (kind == RunKind::rigid)
  {
    const config::BoundaryCondition* inlet = c.boundary("inlet");
    if (inlet->type != "parabolic_inflow")
      throw NotAvailable("rigid runs support a parabolic_inflow inlet only "
                         "(boundary.inlet.type = \"" +
                         inlet->type + "\")");
  }
  if (kind == RunKind::solid_only && !options.restart.empty())
    throw NotAvailable("solid-only runs cannot restart (--restart)");
}

/// The settings the run gives its solvers, built and checked as the
/// solvers check them, before any mesh is read: a dry run refuses exactly
/// what a run refuses (issue #17). The case reader has checked every key
/// already; this covers what the settings add to them (the outlet law, the
/// coupled run's Newton settings, the run's times and QoIs, the inflow).
void check_run_settings(const config::Case& c)
{
  switch (run_kind(c))
  {
  case RunKind::rigid:
    fluid_parameters(c).validate();
    rigid_run_settings(c).validate();
    inflow_rate(*c.boundary("inlet"));
    break;
  case RunKind::solid_only:
    solid_run_settings(c).validate();
    break;
  case RunKind::coupled:
    fluid_parameters(c).validate();
    solid_parameters(c).validate();
    mesh_motion_parameters(c).validate();
    coupling_parameters(c).validate();
    fsi_settings(c).validate(); // builds the inflow too
    break;
  }
}

/// The run the case describes, on its loaded domain, its field files
/// carrying the aneurysm region (null: none; collective).
void run_solvers(const Domain& domain, const config::Case& c,
                 const RunFlags& flags,
                 const std::shared_ptr<const dolfinx::fem::Function<double>>&
                     aneurysm_region)
{
  switch (run_kind(c))
  {
  case RunKind::rigid:
  {
    fluid::FluidRunSettings settings = rigid_run_settings(c);
    settings.aneurysm_region = aneurysm_region;
    fluid::RigidFlowRun(*domain.fluid, fluid_parameters(c, *domain.fluid),
                        settings, inflow_rate(*c.boundary("inlet")), flags)
        .run();
    break;
  }
  case RunKind::solid_only:
    solid::SolidRun(*domain.solid, solid_run_settings(c), flags).run();
    break;
  case RunKind::coupled:
    run_coupled(domain, c, flags, aneurysm_region);
    break;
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
  RunFlags flags;
  flags.verbose = options.verbose;
  flags.exit_code = [](std::exception_ptr failure)
  {
    std::string message;
    return exit_code(std::move(failure), message);
  };
  if (options.restart == "latest")
    flags.restart =
        checkpoint::latest(comm, c.output.directory / "checkpoints");
  else if (!options.restart.empty())
    flags.restart = options.restart;
  if (!flags.restart.empty() && rank == 0)
    std::cout << "restart: from " << flags.restart.string() << "\n";
  Domain domain = load_domain(comm, c);
  print_domain_summary(std::cout, domain, c.solid.displacement_degree,
                       c.fluid.velocity_degree);
  // The region the mesh tagged, written once into the run's field files.
  const auto aneurysm_region = aneurysm_marker(domain, std::cout);

  // The solvers check their [petsc.PREFIX] options once they are set up.
  name_petsc_option_errors(c, [&]
                           { run_solvers(domain, c, flags, aneurysm_region); });
  if (rank == 0)
    report_results(c.output.directory);
  return 0;
}

RunKind run_kind(const config::Case& c)
{
  const config::PhysicsSection& p = c.physics;
  if (p.fluid && !p.solid)
    return RunKind::rigid;
  if (p.solid && !p.fluid)
    return RunKind::solid_only;
  return RunKind::coupled;
}

std::vector<fsi::FsiStepRecord>
run_coupled(const Domain& domain, const config::Case& c, const RunFlags& flags,
            const std::shared_ptr<const dolfinx::fem::Function<double>>&
                aneurysm_region)
{
  fsi::FsiSettings settings = fsi_settings(c);
  settings.aneurysm_region = aneurysm_region;
  fsi::FsiRun run(*domain.fluid, *domain.solid, domain.num_interface_nodes,
                  fluid_parameters(c), solid_parameters(c),
                  mesh_motion_parameters(c), coupling_parameters(c), settings,
                  flags);
  return run.run();
}
} // namespace anxfsi::app
