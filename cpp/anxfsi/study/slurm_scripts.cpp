// Slurm job scripts for the cases of a study and for its report.
#include "anxfsi/study/slurm_scripts.h"
#include "anxfsi/app/run_case.h"
#include "anxfsi/core/errors.h"
#include "anxfsi/study/study_runner.h"
#include <fstream>
#include <stdexcept>

namespace anxfsi::study
{
namespace
{
namespace fs = std::filesystem;

/// Single-quoted for the shell.
std::string quote(const std::string& s)
{
  std::string q = "'";
  for (char ch : s)
    q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

std::string join(const std::vector<std::string>& words)
{
  std::string line;
  for (const std::string& w : words)
  {
    if (!line.empty())
      line += ' ';
    line += quote(w);
  }
  return line;
}

/// The #SBATCH lines every job of the study shares.
void common_directives(std::ostream& out, const SlurmSettings& s)
{
  out << "#SBATCH --time=" << s.time << "\n";
  if (!s.partition.empty())
    out << "#SBATCH --partition=" << s.partition << "\n";
  if (!s.account.empty())
    out << "#SBATCH --account=" << s.account << "\n";
}

void check_written(std::ofstream& out, const fs::path& file)
{
  out.close();
  if (!out)
    throw std::runtime_error("cannot write " + file.string());
}

/// Seconds before the time limit at which Slurm signals a case job: a
/// coupled step of the benchmark meshes and a checkpoint take a few
/// minutes at most, and Slurm may signal up to 60 s late or early.
constexpr int signal_margin = 300;

/// The folders of the scripts and of the report are the study's own.
void check_case_names(const Study& study)
{
  for (const StudyCase& c : study.cases)
    if (c.name == "slurm" || c.name == "report")
      throw InputError(c.where + ": a case named \"" + c.name +
                       "\" would share its folder with the study's " +
                       (c.name == "slurm" ? "job scripts" : "report") +
                       " (give it another name)");
}

/// <dir>/<case>.sbatch: runs the case, from its newest checkpoint if it
/// has one; Slurm's SIGUSR1 ahead of the limit is passed on to the run,
/// which stops after its step with a checkpoint (exit code 8).
fs::path write_case_script(const Study& study, const StudyCase& c,
                           const fs::path& anxfsi, const fs::path& dir)
{
  const SlurmSettings& s = study.slurm;
  fs::create_directories(c.output);
  fs::path script = dir / (c.name + ".sbatch");
  std::ofstream out(script);
  out << "#!/bin/bash\n"
      << "# Case " << c.name << " of study " << study.name
      << " (written by anxfsi study --emit slurm from " << study.file.string()
      << ").\n# Submitted again after its time limit cut it, it continues "
         "from the newest\n# checkpoint in its folder. "
      << signal_margin
      << " s before the limit Slurm sends SIGUSR1,\n# passed on to the run: "
         "it finishes its step, writes a checkpoint and\n# exits with code 8 "
         "(then submit it again, or run submit_all.sh).\n"
      << "#SBATCH --job-name=" << study.name << "." << c.name << "\n"
      << "#SBATCH --ntasks=" << c.ranks << "\n";
  common_directives(out, s);
  out << "#SBATCH --output=" << (c.output / "slurm-%j.log").string() << "\n"
      << "#SBATCH --signal=B:USR1@" << signal_margin << "\n";
  for (const std::string& d : s.directives)
    out << "#SBATCH " << d << "\n";
  out << "set -eo pipefail\n"; // no -u: module scripts use unset names
  for (const std::string& line : s.setup)
    out << line << "\n";
  out << "cd " << quote(fs::current_path().string()) << "\n"
      << "if [ -f " << quote((c.output / app::completion_marker).string())
      << " ]; then\n  echo 'complete: " << c.name
      << "'\n  exit 0\nfi\n"
      // `--restart latest` refuses a folder without a checkpoint.
      << "restart=()\n"
      << "if compgen -G "
      << quote((c.output / "checkpoints" / "checkpoint_*.h5").string())
      << " >/dev/null; then\n  restart=(--restart latest)\nfi\n";
  // The launcher takes the rank count from --ntasks (or from {ranks}).
  std::vector<std::string> command = with_ranks(s.launcher, c.ranks);
  for (const std::string& w : run_arguments(c, anxfsi))
    command.push_back(w);
  // In the background, so that the shell runs its trap while the run runs
  // (srun and mpirun pass SIGUSR1 on to the ranks).
  out << "trap 'echo \"anxfsi job: SIGUSR1, passed on to the run\"; kill "
         "-USR1 \"$run\" 2>/dev/null' USR1\n"
      << join(command) << " \"${restart[@]}\" &\n"
      << "run=$!\n"
      << "code=0\n"
      << "wait \"$run\" || code=$?\n"
      << "while kill -0 \"$run\" 2>/dev/null; do # the trap ended the wait\n"
      << "  code=0\n"
      << "  wait \"$run\" || code=$?\n"
      << "done\n"
      << "exit \"$code\"\n";
  check_written(out, script);
  return script;
}

/// <dir>/report.sbatch: postprocess/report.py once the cases succeeded.
fs::path write_report_script(const Study& study, const fs::path& dir,
                             const fs::path& report_script)
{
  const SlurmSettings& s = study.slurm;
  fs::path report = dir / "report.sbatch";
  std::ofstream out(report);
  out << "#!/bin/bash\n"
      << "# The report of study " << study.name
      << " (postprocess/report.py), after its cases:\n# submit_all.sh "
         "submits it with --dependency=afterok on the case jobs, and\n# a "
         "case job that fails or is cut cancels it (--kill-on-invalid-dep)."
         "\n"
      << "#SBATCH --job-name=" << study.name << ".report\n"
      << "#SBATCH --ntasks=1\n";
  common_directives(out, s);
  out << "#SBATCH --output=" << (dir / "report-%j.log").string() << "\n"
      << "#SBATCH --kill-on-invalid-dep=yes\n"
      << "set -eo pipefail\n";
  for (const std::string& line : s.setup)
    out << line << "\n";
  out << "cd " << quote(fs::current_path().string()) << "\n"
      << join({s.python, report_script.string(), study.output.string(), "-o",
               (study.output / "report").string()})
      << "\n";
  check_written(out, report);
  return report;
}

/// <dir>/submit_all.sh: the case jobs not complete yet, then the report
/// job (if `report` is not empty) after them.
fs::path write_submit_script(const Study& study, const fs::path& dir,
                             const std::vector<fs::path>& case_scripts,
                             const fs::path& report)
{
  fs::path submit = dir / "submit_all.sh";
  std::ofstream out(submit);
  out << "#!/bin/bash\n"
      << "# Submit every case of study " << study.name
      << " whose folder holds no " << app::completion_marker;
  if (!report.empty())
    out << ", then the\n# report job, which runs once they all succeeded. Run "
           "it again after a\n# job was cut by its time limit: the case "
           "continues from its checkpoint.\n";
  else
    out << ".\n# Run it again after a job was cut by its time limit: the case "
           "continues\n# from its checkpoint.\n";
  out << "# Usage: submit_all.sh [SBATCH OPTION...]  (given to every case job, "
         "e.g. --time=2:00:00)\n"
      << "set -euo pipefail\n"
      << "jobs=()\n"
      << "submit() { # submit [OPTION...] SCRIPT\n"
      << "  local id\n"
      << "  id=$(sbatch --parsable \"$@\")\n"
      << "  jobs+=(\"${id%%;*}\")\n"
      << "  echo \"${*: -1}: job ${id%%;*}\"\n"
      << "}\n";
  for (std::size_t i = 0; i < case_scripts.size(); ++i)
    out << "[ -f "
        << quote((study.cases[i].output / app::completion_marker).string())
        << " ] || submit \"$@\" " << quote(case_scripts[i].string()) << "\n";
  if (!report.empty())
    out << "after=()\n"
        << "if ((${#jobs[@]})); then\n"
        << "  after=(--dependency=afterok:\"$(IFS=:; echo \"${jobs[*]}\")\")\n"
        << "fi\n"
        << "id=$(sbatch --parsable \"${after[@]}\" " << quote(report.string())
        << ")\n"
        << "echo \"" << report.string() << ": job ${id%%;*}\"\n";
  check_written(out, submit);
  return submit;
}
} // namespace

std::vector<fs::path> write_slurm_scripts(const Study& study,
                                          const fs::path& anxfsi,
                                          const fs::path& report_script)
{
  check_case_names(study);
  const fs::path dir = study.output / "slurm";
  fs::create_directories(dir);
  std::vector<fs::path> written;
  for (const StudyCase& c : study.cases)
    written.push_back(write_case_script(study, c, anxfsi, dir));
  const std::vector<fs::path> case_scripts = written;
  fs::path report;
  if (fs::exists(report_script))
  {
    report = write_report_script(study, dir, report_script);
    written.push_back(report);
  }
  written.push_back(write_submit_script(study, dir, case_scripts, report));
  for (const fs::path& p : written)
    fs::permissions(p, fs::perms::owner_exec | fs::perms::group_exec,
                    fs::perm_options::add);
  return written;
}
} // namespace anxfsi::study
