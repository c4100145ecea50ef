// `anxfsi study`.
#include "anxfsi/study/study_command.h"
#include "anxfsi/core/errors.h"
#include "anxfsi/study/slurm_scripts.h"
#include "anxfsi/study/study_runner.h"
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <unistd.h>

namespace anxfsi::study
{
namespace
{
namespace fs = std::filesystem;

/// The cases named by --only (all if none), in study order.
Study select(Study s, const std::vector<std::string>& only)
{
  if (only.empty())
    return s;
  for (const std::string& name : only)
    if (std::none_of(s.cases.begin(), s.cases.end(),
                     [&](const StudyCase& c) { return c.name == name; }))
      throw InputError("--only " + name + ": no such case in " +
                       s.file.string());
  std::erase_if(
      s.cases, [&](const StudyCase& c)
      { return std::find(only.begin(), only.end(), c.name) == only.end(); });
  return s;
}

void list(const Study& s, const fs::path& anxfsi)
{
  std::cout << "study " << s.name << " (" << s.file.string()
            << "): " << s.cases.size() << " cases into " << s.output.string()
            << ", " << s.parallel << " at a time\n";
  for (const StudyCase& c : s.cases)
  {
    std::cout << "  " << c.name << ": " << to_string(case_state(c)) << ", "
              << c.steps() << " steps, " << c.ranks << " rank"
              << (c.ranks > 1 ? "s" : "") << "\n   ";
    for (const std::string& w : run_command(s, c, anxfsi))
      std::cout << " " << w;
    std::cout << "\n";
  }
}

/// True if started as one of several MPI ranks: each would run the whole
/// study.
bool under_mpirun()
{
  for (const char* size : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* n = std::getenv(size); n && std::atoi(n) > 1)
      return true;
  return false;
}

/// The study file with the command line's selection and overrides.
Study configured_study(const StudyOptions& options)
{
  Study s = select(read_study(options.file, options.overrides), options.only);
  if (!options.output.empty())
    set_output(s, options.output);
  if (options.parallel > 0)
    s.parallel = options.parallel;
  if (options.ranks > 0)
    for (StudyCase& c : s.cases)
      c.ranks = options.ranks;
  return s;
}

/// --emit slurm: one job script per case, the report job, the submit
/// script.
void emit_slurm(const Study& s, const fs::path& anxfsi)
{
  // The report script of the tree this anxfsi was built from.
  const fs::path report = fs::path(ANXFSI_POSTPROCESS_DIR) / "report.py";
  std::vector<fs::path> written = write_slurm_scripts(s, anxfsi, report);
  std::cout << "study " << s.name << ": wrote " << s.cases.size()
            << " job scripts";
  if (written.size() > s.cases.size() + 1)
    std::cout << " and the report job";
  else
    std::cout << " (no report job: " << report.string() << " is missing)";
  std::cout << "; submit them with " << written.back().string() << "\n";
}

/// Runs the cases here and prints the summary; 0 if every case succeeded
/// or was skipped, else 1.
int run_here(const Study& s, const StudyOptions& options,
             const fs::path& anxfsi)
{
  RunnerOptions run;
  run.parallel = s.parallel;
  run.progress_interval = options.progress_interval;
  // Line-buffered output (coreutils stdbuf, inherited by the MPI ranks),
  // so that the progress read from run.log is current.
  const bool stdbuf = access("/usr/bin/stdbuf", X_OK) == 0;
  run.command = [&](const StudyCase& c)
  {
    std::vector<std::string> line;
    if (stdbuf)
      line = {"/usr/bin/stdbuf", "-oL", "-eL"};
    for (std::string& w : run_command(s, c, anxfsi))
      line.push_back(std::move(w));
    if (continues_from_checkpoint(c))
      line.insert(line.end(), {"--restart", "latest"});
    return line;
  };
  const auto start = std::chrono::steady_clock::now();
  const std::vector<CaseOutcome> outcomes = run_study(s, run, std::cout);
  print_summary(
      std::cout, s, outcomes,
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count());
  const bool all_done =
      std::all_of(outcomes.begin(), outcomes.end(),
                  [](const CaseOutcome& o)
                  {
                    return o.status == CaseOutcome::Status::succeeded ||
                           o.status == CaseOutcome::Status::skipped;
                  });
  return all_done ? 0 : 1;
}
} // namespace

int study_main(const StudyOptions& options)
{
  if (under_mpirun())
  {
    std::cerr << "anxfsi: error: anxfsi study starts its runs as processes "
                 "of their own: start it without mpirun (ranks per case: "
                 "[study] ranks or --ranks)\n";
    return 2;
  }
  try
  {
    const Study s = configured_study(options);
    const fs::path anxfsi = fs::read_symlink("/proc/self/exe");
    if (options.dry_run)
      list(s, anxfsi);
    else if (options.emit == "slurm")
      emit_slurm(s, anxfsi);
    else
      return run_here(s, options, anxfsi);
    return 0;
  }
  catch (const InputError& e)
  {
    std::cerr << "anxfsi: error: " << e.what() << "\n";
    return 2;
  }
  catch (const std::exception& e)
  {
    std::cerr << "anxfsi: error: " << e.what() << "\n";
    return 1;
  }
}
} // namespace anxfsi::study
