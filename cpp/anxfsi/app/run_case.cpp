// Running a case from its file.
#include "anxfsi/app/run_case.h"
#include "anxfsi/app/domain_source.h"
#include "anxfsi/app/output_folder.h"
#include "anxfsi/app/petsc_options.h"
#include "anxfsi/app/solver_settings.h"
#include "anxfsi/app/summary.h"
#include <fstream>
#include <iostream>

namespace anxfsi::app
{
namespace fs = std::filesystem;

int run_case(MPI_Comm comm, const RunOptions& options)
{
  int rank;
  MPI_Comm_rank(comm, &rank);
  config::Case c = config::parse_case(options.case_file, options.overrides);
  if (!options.output.empty())
    c.output.directory = options.output;

  if (options.dry_run)
  {
    check_output_path(c.output.directory);
    if (rank == 0)
    {
      print_case_plan(std::cout, c);
      std::cout << "\n" << config::to_toml(c);
    }
    return 0;
  }

  // Before any mesh is read or solve starts: can the results be written?
  prepare_output_folder(comm, c.output.directory);
  write_text_file(comm, c.output.directory / "effective_case.toml",
                  config::to_toml(c));
  if (rank == 0)
    print_case_plan(std::cout, c);
  apply_petsc_options(c);
  Domain domain = load_domain(comm, c);
  print_domain_summary(std::cout, domain);

  const config::PhysicsSection& p = c.physics;
  if (p.fluid && !p.solid)
  {
    const config::BoundaryCondition* inlet = c.boundary("inlet");
    if (inlet->type != "parabolic_inflow")
      throw NotAvailable("rigid runs support a parabolic_inflow inlet only "
                         "(boundary.inlet.type = \"" +
                         inlet->type + "\")");
    fluid::RigidFlowRun run(*domain.fluid, fluid_parameters(c),
                            rigid_run_settings(c), inflow_rate(*inlet));
    run.run();
    if (rank == 0)
      std::cout << "anxfsi: results in " << c.output.directory.string()
                << " (fluid.xdmf, wall.xdmf, time_series.csv)\n";
    return 0;
  }
  if (p.solid && !p.fluid)
  {
    solid::SolidRun run(*domain.solid, solid_run_settings(c));
    run.run();
    if (rank == 0)
      std::cout << "anxfsi: results in " << c.output.directory.string()
                << " (displacement.xdmf, history.csv)\n";
    return 0;
  }
  fsi::FsiRun run(*domain.fluid, *domain.solid, domain.num_interface_nodes,
                  fluid_parameters(c), solid_parameters(c),
                  mesh_motion_parameters(c), coupling_parameters(c),
                  fsi_settings(c));
  run.run();
  if (rank == 0)
    std::cout << "anxfsi: results in " << c.output.directory.string()
              << " (fluid.xdmf, solid.xdmf, time_series.csv)\n";
  return 0;
}
} // namespace anxfsi::app
