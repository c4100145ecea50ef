// A study file: a list or grid of cases, each a normal case file with
// overrides, run into its own folder. Read with the same typed reader as
// case files, so unknown keys and wrong types fail at FILE:LINE:COL.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace anxfsi::study
{
/// One case of a study: what `anxfsi run` is given, plus what the study
/// needs to know about it (its step count, its effective configuration).
struct StudyCase
{
  std::string name;                   ///< unique within the study
  std::filesystem::path case_file;    ///< absolute
  std::vector<std::string> overrides; ///< --set section.key=value, in order
  int ranks = 1;                      ///< MPI ranks of its run
  std::filesystem::path output;       ///< <study output>/<name>
  double dt = 0, t_end = 0;           ///< s, from the effective case
  /// The case's effective configuration, as the run writes it to
  /// <output>/effective_case.toml: a complete folder whose file differs ran
  /// another configuration.
  std::string effective_toml;
  std::string where; ///< FILE:LINE:COL of its [[case]] or [[grid]] entry

  /// Time steps of the run (t_end / dt).
  long steps() const;
};

/// [slurm]: what `--emit slurm` writes into every job script.
struct SlurmSettings
{
  std::string partition;         ///< "" = the cluster's default
  std::string time = "24:00:00"; ///< wall-time limit per case
  std::string account;           ///< "" = none
  std::vector<std::string> launcher{"srun"};
  std::vector<std::string> directives; ///< extra #SBATCH lines, e.g. --mem=8G
  std::vector<std::string> setup;      ///< shell lines before the run
  /// The Python of the report job (numpy, matplotlib, h5py).
  std::string python = "/usr/bin/python3";
};

/// A whole study.
struct Study
{
  std::filesystem::path file;
  std::string name;
  std::filesystem::path output; ///< absolute
  int parallel = 1;             ///< cases run at the same time
  /// Command that starts a run on `{ranks}` MPI processes (the anxfsi
  /// command line follows it). Empty: 1-rank cases run without a launcher,
  /// others with the default mpirun line (see docs/reproducing.md).
  std::vector<std::string> launcher;
  std::vector<StudyCase> cases;
  SlurmSettings slurm;
};

/// Read and validate a study file and every case it names (each case file
/// is parsed with its overrides, so a bad case fails before anything runs).
/// @param[in] file the study file
/// @param[in] overrides appended to every case's overrides (--set)
/// @throws config::ConfigError naming the file, line and key
Study read_study(const std::filesystem::path& file,
                 const std::vector<std::string>& overrides = {});

/// Move a study's output (and every case folder in it) to `output`
/// (`anxfsi study -o`); relative to the current folder.
void set_output(Study& study, const std::filesystem::path& output);

/// `line` with every `{ranks}` replaced by the rank count.
std::vector<std::string> with_ranks(std::vector<std::string> line, int ranks);

/// The launcher line of a case with `{ranks}` replaced.
std::vector<std::string> launcher_command(const Study& study,
                                          const StudyCase& c);
} // namespace anxfsi::study
