// Running a case: validate, write the effective configuration into the
// output folder, load only the meshes the physics needs, run the solvers.
#pragma once

#include "anxfsi/config/case_config.h"
#include "anxfsi/core/mesh_io.h"
#include "anxfsi/fsi/fsi_run.h"
#include "anxfsi/run/run_loop.h"
#include <dolfinx/fem/Function.h>
#include <filesystem>
#include <memory>
#include <mpi.h>
#include <stdexcept>
#include <string>
#include <vector>

namespace anxfsi::app
{
/// A case asks for a capability this build does not have (exit code 3).
class NotAvailable : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// The file a successful run writes into its output folder after all its
/// other outputs are closed; `anxfsi study` skips folders that hold it.
inline constexpr const char* completion_marker = "run_complete";

/// What `anxfsi run` was asked.
struct RunOptions
{
  std::filesystem::path case_file;
  std::filesystem::path output;       ///< "" = the case's output.directory
  std::vector<std::string> overrides; ///< --set section.key=value
  bool dry_run = false;
  /// --restart: "" (from the start), "latest" (the newest readable
  /// checkpoint in <output>/checkpoints) or a checkpoint file.
  std::string restart;
  /// --verbose: each step's phase times and solver counts, and a line per
  /// coupling sub-iteration and Newton iteration (else one line per step).
  bool verbose = false;
};

/// What a case runs, from its [physics] switches (the case reader has
/// refused a case with neither).
enum class RunKind
{
  rigid,      ///< fluid only: fluid::RigidFlowRun
  solid_only, ///< solid only: solid::SolidRun
  coupled     ///< fluid and solid: fsi::FsiRun
};
RunKind run_kind(const config::Case& c);

/// Run (or with dry_run, only validate and describe) a case. Collective.
/// @return the process exit code
int run_case(MPI_Comm comm, const RunOptions& options);

/// The coupled run a case describes, on its loaded domain, from rest or
/// from the checkpoint flags.restart; flags.verbose turns on the monitors
/// of the coupling loop and of every solver; its field files carry
/// aneurysm_region (aneurysm_marker; null: none). Collective.
/// @return one record per step
std::vector<fsi::FsiStepRecord>
run_coupled(const Domain& domain, const config::Case& c,
            const RunFlags& flags = {},
            const std::shared_ptr<const dolfinx::fem::Function<double>>&
                aneurysm_region = nullptr);
} // namespace anxfsi::app
