// Running the cases of a study as `anxfsi run` processes, a few at a time,
// skipping the complete ones, with progress and an ETA.
#pragma once

#include "anxfsi/core/step_progress.h" // format_duration
#include "anxfsi/study/study_file.h"
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace anxfsi::study
{
/// Where a case's output folder stands.
enum class CaseState
{
  pending,    ///< nothing there yet
  incomplete, ///< a run started but did not write its completion marker
  stale,      ///< complete, but for another effective configuration
  complete    ///< the marker and the same effective configuration
};
CaseState case_state(const StudyCase& c);
std::string to_string(CaseState s);

/// How far the run in `folder` got [s]: the later of the last t of its
/// time_series.csv and the last "t = ..." of its run.log; -1 if neither.
double simulated_time(const std::filesystem::path& folder);

/// What happened to one case.
struct CaseOutcome
{
  enum class Status
  {
    not_run,
    skipped,
    succeeded,
    failed
  };
  Status status = Status::not_run;
  int exit_code = -1;  ///< of the process; 128 + N if killed by signal N
  double seconds = 0;  ///< wall time of the run
  std::string message; ///< failures: the cause or the log's last line
};

struct RunnerOptions
{
  int parallel = 1;              ///< cases at a time
  double progress_interval = 30; ///< s between progress reports
  /// The command line of a case (see run_command).
  std::function<std::vector<std::string>(const StudyCase&)> command;
};

/// Whether an incomplete case continues from the latest checkpoint in its
/// folder (`--restart latest`, its run.log appended to) instead of starting
/// again: it left one (checkpoints/checkpoint_*.h5) and ran with the
/// configuration the study gives it now (effective_case.toml).
bool continues_from_checkpoint(const StudyCase& c);

/// `anxfsi run CASE -o OUTPUT --set ...` for a case.
std::vector<std::string> run_arguments(const StudyCase& c,
                                       const std::filesystem::path& anxfsi);

/// The launcher (launcher_command) followed by run_arguments.
std::vector<std::string> run_command(const Study& study, const StudyCase& c,
                                     const std::filesystem::path& anxfsi);

/// Run every case that is not complete, `parallel` at a time, each into its
/// output folder with its stdout and stderr in <output>/run.log. Ctrl-C
/// stops the running cases and reports the rest as not run.
/// @return one outcome per case of `study`, in order
std::vector<CaseOutcome>
run_study(const Study& study, const RunnerOptions& options, std::ostream& out);

/// The closing table: status, exit code, wall time and folder of each case.
void print_summary(std::ostream& out, const Study& study,
                   const std::vector<CaseOutcome>& outcomes,
                   double wall_seconds);

} // namespace anxfsi::study
