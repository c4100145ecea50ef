// `anxfsi study`: list, run or emit Slurm scripts for the cases of a study.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace anxfsi::study
{
/// What `anxfsi study` was asked.
struct StudyOptions
{
  std::filesystem::path file;
  std::vector<std::string> overrides; ///< --set, for every case
  std::filesystem::path output;       ///< -o: "" = [study] output
  int parallel = 0;                   ///< 0: [study] parallel
  int ranks = 0;                      ///< 0: each case's ranks
  std::vector<std::string> only;      ///< run these cases only
  bool dry_run = false;               ///< list cases, states, commands
  std::string emit;                   ///< "slurm": write job scripts
  double progress_interval = 30;      ///< s
};

/// Run the command. Needs no MPI: the runs are separate processes.
/// @return exit code: 0 all cases complete, 1 a case failed, 2 bad input
int study_main(const StudyOptions& options);
} // namespace anxfsi::study
