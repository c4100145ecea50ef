// Slurm job scripts for the cases of a study.
#include "anxfsi/study/slurm_scripts.h"
#include "anxfsi/app/run_case.h"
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
} // namespace

std::vector<fs::path> write_slurm_scripts(const Study& study,
                                          const fs::path& anxfsi)
{
  const fs::path dir = study.output / "slurm";
  fs::create_directories(dir);
  const SlurmSettings& s = study.slurm;
  std::vector<fs::path> written;
  for (const StudyCase& c : study.cases)
  {
    fs::create_directories(c.output);
    const fs::path script = dir / (c.name + ".sbatch");
    std::ofstream out(script);
    out << "#!/bin/bash\n"
        << "# Case " << c.name << " of study " << study.name
        << " (written by anxfsi study --emit slurm from " << study.file.string()
        << ")\n"
        << "#SBATCH --job-name=" << study.name << "." << c.name << "\n"
        << "#SBATCH --ntasks=" << c.ranks << "\n"
        << "#SBATCH --time=" << s.time << "\n";
    if (!s.partition.empty())
      out << "#SBATCH --partition=" << s.partition << "\n";
    if (!s.account.empty())
      out << "#SBATCH --account=" << s.account << "\n";
    out << "#SBATCH --output=" << (c.output / "slurm-%j.log").string() << "\n";
    for (const std::string& d : s.directives)
      out << "#SBATCH " << d << "\n";
    out << "set -eo pipefail\n"; // no -u: module scripts use unset names
    for (const std::string& line : s.setup)
      out << line << "\n";
    out << "cd " << quote(fs::current_path().string()) << "\n"
        << "if [ -f " << quote((c.output / app::completion_marker).string())
        << " ]; then\n  echo 'complete: " << c.name << "'\n  exit 0\nfi\n";
    // The launcher takes the rank count from --ntasks (or from {ranks}).
    std::vector<std::string> command = with_ranks(s.launcher, c.ranks);
    for (const std::string& w : run_arguments(c, anxfsi))
      command.push_back(w);
    out << join(command) << "\n";
    if (!out)
      throw std::runtime_error("cannot write " + script.string());
    written.push_back(script);
  }

  const fs::path submit = dir / "submit_all.sh";
  std::ofstream out(submit);
  out << "#!/bin/bash\n"
      << "# Submit every case of study " << study.name
      << " whose folder holds no " << app::completion_marker << ".\n"
      << "set -euo pipefail\n";
  for (std::size_t i = 0; i < study.cases.size(); ++i)
    out << "[ -f "
        << quote((study.cases[i].output / app::completion_marker).string())
        << " ] || sbatch " << quote(written[i].string()) << "\n";
  if (!out)
    throw std::runtime_error("cannot write " + submit.string());
  written.push_back(submit);
  for (const fs::path& p : written)
    fs::permissions(p, fs::perms::owner_exec | fs::perms::group_exec,
                    fs::perm_options::add);
  return written;
}
} // namespace anxfsi::study
