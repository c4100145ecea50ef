// anxfsi: the command-line front end. Subcommands:
//   anxfsi mesh   generate a member of the benchmark family (or convert a .msh)
//   anxfsi info   counts, DOFs, tagged measures and quality of a domain
//   anxfsi run    run a case file
//   anxfsi study  run a list or grid of cases (or write Slurm scripts)
// Run any of them with --help. Exit codes (docs/exit-codes.md): 0 success,
// 1 run failure, 2 bad input (options, case file, mesh, checkpoint, output
// folder), 3 capability not built yet, 4 coupling not converged, 5 coupling
// residual not finite (NaN/Inf).
#include "anxfsi/app/domain_source.h"
#include "anxfsi/app/output_folder.h"
#include "anxfsi/app/run_case.h"
#include "anxfsi/app/summary.h"
#include "anxfsi/checkpoint/hdf5_file.h"
#include "anxfsi/core/petsc_check.h"
#include "anxfsi/core/process.h"
#include "anxfsi/coupling/coupling_errors.h"
#include "anxfsi/study/study_command.h"
#include <CLI/CLI.hpp>
#include <chrono>
#include <dolfinx/common/log.h>
#include <dolfinx/common/timing.h>
#include <hdf5.h>
#include <iostream>
#include <new>
#include <petscsys.h>
#include <thread>

namespace
{
using namespace anxfsi;
namespace fs = std::filesystem;

bool is_root()
{
  int rank;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank == 0;
}

/// The [mesh] section of a case file, or one made from command-line flags
/// (validated by the same code as a case file).
config::MeshSection
mesh_section(const std::string& case_file, const std::string& family,
             const std::string& level, const std::string& dome,
             const std::string& from, const std::vector<std::string>& sets)
{
  if (!case_file.empty())
    return config::parse_case(case_file, sets).mesh;
  std::string text = "[physics]\nfluid = true\n[boundary.inlet]\n"
                     "type = \"parabolic_inflow\"\n[boundary.outlet]\n"
                     "type = \"resistance\"\n[boundary.fsi]\n"
                     "type = \"no_slip\"\n[mesh]\n";
  if (!from.empty())
    text +=
        "family = \"file\"\nfile = \"" + fs::absolute(from).string() + "\"\n";
  else
  {
    text += "family = \"" + family + "\"\n";
    if (!level.empty())
      text += "level = \"" + level + "\"\n";
    if (!dome.empty())
      text += "dome = \"" + dome + "\"\n";
  }
  std::vector<std::string> mesh_sets;
  for (auto& s : sets)
    mesh_sets.push_back(s.rfind("mesh.", 0) == 0 ? s : "mesh." + s);
  return config::parse_case_text(text, "command line", mesh_sets,
                                 fs::current_path())
      .mesh;
}

int mesh_command(const std::string& case_file, const std::string& family,
                 const std::string& level, const std::string& dome,
                 const std::string& from, const std::vector<std::string>& sets,
                 const std::string& output)
{
  config::MeshSection m =
      mesh_section(case_file, family, level, dome, from, sets);
  fs::path stem = output;
  if (stem.empty())
    stem = app::provide_domain_file(MPI_COMM_WORLD, m);
  else
  {
    if (stem.extension() == ".xdmf")
      stem.replace_extension();
    std::string error;
    if (is_root())
    {
      try
      {
        write_domain(stem, app::generate_domain(m));
      }
      catch (const std::exception& e)
      {
        error = e.what();
      }
    }
    int n = error.size();
    MPI_Bcast(&n, 1, MPI_INT, 0, MPI_COMM_WORLD);
    error.resize(n);
    MPI_Bcast(error.data(), n, MPI_CHAR, 0, MPI_COMM_WORLD);
    if (!error.empty())
      throw InputError(error);
  }
  Domain d = read_domain(MPI_COMM_WORLD, stem, {}, m.length_scale);
  if (is_root())
    std::cout << "wrote " << stem.string() << ".xdmf (+ .h5, .mesh.toml)\n";
  app::print_domain_summary(std::cout, d);
  return 0;
}

int info_command(const std::string& target,
                 const std::vector<std::string>& sets)
{
  fs::path p(target);
  fs::path stem;
  double scale = 1e-3;
  if (p.extension() == ".toml")
  {
    config::Case c = config::parse_case(p, sets);
    stem = app::provide_domain_file(MPI_COMM_WORLD, c.mesh);
    scale = c.mesh.length_scale;
  }
  else if (p.extension() == ".msh")
  {
    config::MeshSection m = mesh_section("", "", "", "", target, sets);
    stem = app::provide_domain_file(MPI_COMM_WORLD, m);
  }
  else
    stem = p.extension() == ".xdmf" ? p.parent_path() / p.stem() : p;
  Domain d;
  try
  {
    d = read_domain(MPI_COMM_WORLD, stem, {}, scale);
  }
  catch (const InputError& e)
  {
    // A converted or generated domain: the cause is in the source file.
    if (stem.string() != (p.parent_path() / p.stem()).string() && stem != p)
      throw InputError(target + ": its mesh is unusable: " + e.what());
    throw;
  }
  if (is_root())
    std::cout << "domain " << stem.string() << ".xdmf\n";
  app::print_domain_summary(std::cout, d);
  return 0;
}
/// After a failure: true if every rank failed too (a collective error,
/// reported once by rank 0), false if the others did not arrive within
/// 30 s (they wait in some collective call for this rank).
bool all_ranks_failed()
{
  int size;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (size == 1)
    return true;
  MPI_Request request;
  MPI_Ibarrier(MPI_COMM_WORLD, &request);
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::seconds(30);
  int done = 0;
  while (!done && std::chrono::steady_clock::now() < deadline)
  {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (!done)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return done;
}
} // namespace

int main(int argc, char** argv)
{
  anxfsi::ensure_reproducible_partitioning(argv);
  CLI::App cli{"anxfsi: fluid-structure interaction in cerebral aneurysms "
               "(AnXplore benchmark)"};
  cli.require_subcommand(1);
  cli.set_help_all_flag("--help-all", "help for every subcommand");
  bool dolfinx_log = false;
  cli.add_flag("--dolfinx-log", dolfinx_log,
               "DOLFINx's own INFO log on stderr");

  std::string case_file, family = "aneurysm", level, dome, from, output;
  std::vector<std::string> sets;
  CLI::App* mesh = cli.add_subcommand(
      "mesh", "generate a benchmark-family mesh (or convert a gmsh .msh) to "
              "XDMF with cell and facet tags");
  mesh->add_option("case", case_file,
                   "take the [mesh] section of this case file");
  mesh->add_option("--family", family, "aneurysm or tube")
      ->capture_default_str();
  mesh->add_option(
      "--level", level,
      "aneurysm: coarse, medium, fine, paper; tube: tiny, C, M, F");
  mesh->add_option("--dome", dome, "ellipsoid, tilted, bleb or a closed STL");
  mesh->add_option("--from", from,
                   "convert this gmsh .msh (physical names = "
                   "tag names) instead of generating");
  mesh->add_option("--set", sets,
                   "mesh.key=value override, e.g. "
                   "mesh.geometry.neck_fillet=0.4");
  mesh->add_option("-o,--output", output,
                   "output stem (default: the mesh cache)");

  std::string target;
  CLI::App* info = cli.add_subcommand(
      "info", "cells, vertices, DOFs per space, tags with their measures and "
              "element quality of a domain");
  info->add_option("target", target,
                   "a domain (.xdmf), a gmsh .msh or a case file (.toml)")
      ->required();
  info->add_option("--set", sets, "section.key=value override (case files)");

  app::RunOptions run_options;
  CLI::App* run = cli.add_subcommand("run", "run a case file");
  run->add_option("case", run_options.case_file, "the case file (.toml)")
      ->required()
      ->check(CLI::ExistingFile);
  run->add_option("-o,--output", run_options.output,
                  "output folder (default: output.directory of the case)");
  run->add_option("--set", run_options.overrides,
                  "section.key=value override (repeatable), e.g. "
                  "--set time.t_end=0.1");
  run->add_option("--restart", run_options.restart,
                  "continue from a checkpoint: 'latest' (the newest in "
                  "<output>/checkpoints) or a checkpoint file");
  run->add_flag("-d,--dry-run", run_options.dry_run,
                "validate the case, print the effective configuration and "
                "the physics blocks, run nothing");
  bool timings = false;
  run->add_flag("-v,--verbose", run_options.verbose,
                "besides one line per step, its phase times and solver counts "
                "and a line per coupling sub-iteration and Newton iteration");
  run->add_flag("--timings", timings,
                "print the wall time of every phase (assembly, solves, "
                "coupling, output; max over ranks) at the end");

  study::StudyOptions study_options;
  CLI::App* study_cli = cli.add_subcommand(
      "study", "run a study file (a list or grid of cases) N at a time, "
               "skipping complete cases, or write Slurm job scripts");
  study_cli->add_option("study", study_options.file, "the study file (.toml)")
      ->required()
      ->check(CLI::ExistingFile);
  study_cli->add_option("-o,--output", study_options.output,
                        "output folder of the study (default: [study] "
                        "output); each case runs into <output>/<case>");
  study_cli->add_option("-j,--parallel", study_options.parallel,
                        "cases at a time (default: [study] parallel)");
  study_cli->add_option("--ranks", study_options.ranks,
                        "MPI ranks of every case (default: the study's)");
  study_cli->add_option("--set", study_options.overrides,
                        "section.key=value override for every case");
  study_cli->add_option("--only", study_options.only,
                        "run only this case (repeatable)");
  study_cli->add_flag("-d,--dry-run", study_options.dry_run,
                      "list the cases, their state and their commands");
  study_cli
      ->add_option("--emit", study_options.emit,
                   "write job scripts instead of running")
      ->check(CLI::IsMember({"slurm"}));
  study_cli
      ->add_option("--progress-interval", study_options.progress_interval,
                   "seconds between progress reports")
      ->capture_default_str();

  try
  {
    cli.parse(argc, argv);
  }
  catch (const CLI::ParseError& e)
  {
    // --help is a "parse error" with code 0; every real one is bad input.
    return cli.exit(e) == 0 ? 0 : 2;
  }
  // A study starts its runs as processes of their own: it needs no MPI.
  if (*study_cli)
    return study::study_main(study_options);

  // PETSc after CLI11, so --help needs no MPI; PETSc options come from the
  // case file, not the command line.
  int petsc_argc = 1;
  if (PetscInitialize(&petsc_argc, &argv, nullptr, nullptr) != 0)
  {
    std::cerr << "anxfsi: error: PETSc failed to initialise\n";
    return 1;
  }
  // PETSc errors become exceptions naming the call and PETSc's message
  // (exit code 1, or 2 for options of the case it rejects), not a printed
  // traceback after which the run carries on.
  petsc::use_exceptions_for_errors();
  loguru::g_stderr_verbosity =
      dolfinx_log ? loguru::Verbosity_INFO : loguru::Verbosity_WARNING;
  if (!dolfinx_log)
    H5Eset_auto(H5E_DEFAULT, nullptr, nullptr); // we report HDF5 failures

  int code = 0;
  std::string error;
  try
  {
    if (*mesh)
      code = mesh_command(case_file, family, level, dome, from, sets, output);
    else if (*info)
      code = info_command(target, sets);
    else if (*run)
    {
      code = app::run_case(MPI_COMM_WORLD, run_options);
      if (timings)
        dolfinx::list_timings(MPI_COMM_WORLD, {dolfinx::TimingType::wall});
    }
  }
  catch (const InputError& e) // includes config and checkpoint errors
  {
    error = e.what();
    code = 2;
  }
  catch (const app::NotAvailable& e)
  {
    error = e.what();
    code = 3;
  }
  catch (const coupling::CouplingNotConverged& e)
  {
    error = e.what();
    code = 4;
  }
  catch (const coupling::CouplingResidualNotFinite& e)
  {
    error = e.what();
    code = 5;
  }
  catch (const NotFinite& e)
  {
    error = e.what();
    code = 6;
  }
  catch (const ElementInversion& e)
  {
    error = e.what();
    code = 7;
  }
  catch (const std::bad_alloc&)
  {
    error = "out of memory";
    code = 1;
  }
  catch (const std::exception& e)
  {
    // HDF5 writers report only "failed to write"; the reason (e.g. "No
    // space left on device") is on HDF5's error stack.
    const std::string reason = checkpoint::hdf5_error_stack();
    const std::string disk = app::full_output_folder_note();
    error = e.what() + (reason.empty() ? "" : " (HDF5: " + reason + ")") +
            (disk.empty() ? "" : ": " + disk);
    code = 1;
  }
  if (code != 0 && !all_ranks_failed())
  {
    // The other ranks are stuck in a collective call: report from here and
    // take them down.
    int rank;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    std::cerr << "anxfsi: error (rank " << rank << " only): " << error
              << std::endl;
    MPI_Abort(MPI_COMM_WORLD, code);
  }
  if (code != 0 && is_root())
    std::cerr << "anxfsi: error: " << (error.empty() ? "unknown" : error)
              << "\n";
  ANXFSI_PETSC_WARN(PetscFinalize());
  return code;
}
