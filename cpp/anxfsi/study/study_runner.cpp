// Running a study: a small process pool over `anxfsi run`.
#include "anxfsi/study/study_runner.h"
#include "anxfsi/app/run_case.h"
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <spawn.h>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

extern char** environ;

namespace anxfsi::study
{
namespace
{
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t interrupted = 0;
void on_interrupt(int) { interrupted = 1; }

double seconds_between(Clock::time_point a, Clock::time_point b)
{
  return std::chrono::duration<double>(b - a).count();
}

std::string read_file(const fs::path& p)
{
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The last non-empty line of a log (a failed run's error message).
std::string last_line(const fs::path& log)
{
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos)
      last = line;
  return last;
}

struct Running
{
  std::size_t index;
  pid_t pid;
  Clock::time_point start;
};

/// Start a case's process with its output in <output>/run.log (appended to
/// by a case that continues from a checkpoint).
pid_t spawn(const std::vector<std::string>& command, const fs::path& log,
            bool append, std::string& error)
{
  std::vector<char*> argv;
  for (const std::string& a : command)
    argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(
      &actions, 1, log.c_str(),
      O_WRONLY | O_CREAT | (append ? O_APPEND : O_TRUNC), 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = -1;
  const int code =
      posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (code != 0)
  {
    error = "cannot start " + command.front() + ": " + std::strerror(code);
    return -1;
  }
  return pid;
}

int exit_code(int status)
{
  if (WIFEXITED(status))
    return WEXITSTATUS(status);
  if (WIFSIGNALED(status))
    return 128 + WTERMSIG(status);
  return -1;
}
} // namespace

CaseState case_state(const StudyCase& c)
{
  const bool marked = fs::exists(c.output / app::completion_marker);
  const fs::path effective = c.output / "effective_case.toml";
  if (!marked)
    return fs::exists(effective) ? CaseState::incomplete : CaseState::pending;
  return read_file(effective) == c.effective_toml ? CaseState::complete
                                                  : CaseState::stale;
}

std::string to_string(CaseState s)
{
  switch (s)
  {
  case CaseState::pending:
    return "pending";
  case CaseState::incomplete:
    return "incomplete";
  case CaseState::stale:
    return "stale (its configuration changed)";
  case CaseState::complete:
    return "complete";
  }
  return "?";
}

namespace
{
/// The last t of time_series.csv (rigid runs start with t, FSI runs with
/// step,t), or -1.
double time_series_time(const fs::path& file)
{
  std::ifstream in(file);
  std::string header, line, last;
  if (!std::getline(in, header))
    return -1;
  while (std::getline(in, line))
    if (!line.empty())
      last = line;
  std::stringstream names(header), values(last);
  std::string name, value;
  while (std::getline(names, name, ',') && std::getline(values, value, ','))
    if (name == "t" && !value.empty())
      return std::strtod(value.c_str(), nullptr);
  return -1;
}

/// The last "t = <number>" in the tail of a run's log (both runs log one
/// per step), or -1.
double log_time(const fs::path& file)
{
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  if (!in)
    return -1;
  const std::streamoff size = in.tellg();
  const std::streamoff tail = std::min<std::streamoff>(size, 16384);
  std::string text(tail, '\0');
  in.seekg(size - tail);
  in.read(text.data(), tail);
  for (auto at = text.rfind("t = "); at != std::string::npos;
       at = at > 0 ? text.rfind("t = ", at - 1) : std::string::npos)
  {
    char* end = nullptr;
    const double t = std::strtod(text.c_str() + at + 4, &end);
    if (end != text.c_str() + at + 4)
      return t;
    if (at == 0)
      break;
  }
  return -1;
}
} // namespace

double simulated_time(const fs::path& folder)
{
  // time_series.csv may be buffered by the run; its log is line-buffered
  // when the study starts it through stdbuf.
  return std::max(time_series_time(folder / "time_series.csv"),
                  log_time(folder / "run.log"));
}

bool continues_from_checkpoint(const StudyCase& c)
{
  if (case_state(c) != CaseState::incomplete ||
      read_file(c.output / "effective_case.toml") != c.effective_toml)
    return false;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(c.output / "checkpoints", ec))
  {
    const std::string name = e.path().filename().string();
    if (name.rfind("checkpoint_", 0) == 0 && e.path().extension() == ".h5")
      return true;
  }
  return false;
}

std::vector<std::string> run_arguments(const StudyCase& c,
                                       const fs::path& anxfsi)
{
  std::vector<std::string> line{anxfsi.string(), "run", c.case_file.string(),
                                "-o", c.output.string()};
  for (const std::string& o : c.overrides)
    line.insert(line.end(), {"--set", o});
  return line;
}

std::vector<std::string> run_command(const Study& study, const StudyCase& c,
                                     const fs::path& anxfsi)
{
  std::vector<std::string> line = launcher_command(study, c);
  for (std::string& a : run_arguments(c, anxfsi))
    line.push_back(std::move(a));
  return line;
}

std::vector<CaseOutcome>
run_study(const Study& study, const RunnerOptions& options, std::ostream& out)
{
  using Status = CaseOutcome::Status;
  const std::size_t n = study.cases.size();
  std::vector<CaseOutcome> outcomes(n);
  std::vector<std::size_t> queue;
  long total_steps = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    const StudyCase& c = study.cases[i];
    const CaseState state = case_state(c);
    if (state == CaseState::complete)
    {
      outcomes[i].status = Status::skipped;
      out << "[skip] " << c.name << ": complete in " << c.output.string()
          << "\n";
      continue;
    }
    if (state != CaseState::pending)
      out << "[rerun] " << c.name << ": " << to_string(state) << "\n";
    queue.push_back(i);
    total_steps += std::max(c.steps(), 1L);
  }
  out << "study " << study.name << ": " << queue.size() << " of " << n
      << " cases to run, " << options.parallel << " at a time\n"
      << std::flush;

  struct sigaction action = {}, old_int = {}, old_term = {};
  action.sa_handler = on_interrupt;
  sigaction(SIGINT, &action, &old_int);
  sigaction(SIGTERM, &action, &old_term);
  interrupted = 0;

  const Clock::time_point start = Clock::now();
  Clock::time_point last_report = start;
  std::vector<Running> running;
  std::size_t next = 0, finished = 0, failed = 0;
  long finished_steps = 0;
  bool stopping = false;

  auto report = [&](Clock::time_point now)
  {
    double done = finished_steps;
    for (const Running& r : running)
    {
      const StudyCase& c = study.cases[r.index];
      const double t = simulated_time(c.output);
      const double f = t > 0 && c.t_end > 0 ? std::min(t / c.t_end, 1.0) : 0;
      const double elapsed = seconds_between(r.start, now);
      done += f * std::max(c.steps(), 1L);
      out << "  " << std::left << std::setw(24) << c.name << std::right;
      if (t < 0)
        out << " starting";
      else
        out << " t = " << std::fixed << std::setprecision(3) << t << " / "
            << c.t_end << " s (" << std::setprecision(0) << 100 * f << " %)"
            << std::defaultfloat << std::setprecision(6);
      out << "  " << format_duration(elapsed);
      if (f > 0)
        out << ", ETA " << format_duration(elapsed * (1 - f) / f);
      out << "\n";
    }
    const double fraction = total_steps > 0 ? done / total_steps : 1;
    const double elapsed = seconds_between(start, now);
    out << "study " << study.name << ": " << finished << "/" << queue.size()
        << " finished (" << failed << " failed), " << running.size()
        << " running, " << queue.size() - next << " waiting; " << std::fixed
        << std::setprecision(0) << 100 * fraction << " % of the steps"
        << std::defaultfloat << std::setprecision(6) << ", elapsed "
        << format_duration(elapsed);
    if (fraction > 0 && fraction < 1)
      out << ", ETA " << format_duration(elapsed * (1 - fraction) / fraction);
    out << "\n" << std::flush;
  };

  while (next < queue.size() || !running.empty())
  {
    if (interrupted && !stopping)
    {
      stopping = true;
      out << "study " << study.name << ": interrupted, stopping "
          << running.size() << " running case(s)\n";
      for (const Running& r : running)
        kill(r.pid, SIGTERM);
    }
    while (!stopping && running.size() < std::size_t(options.parallel) &&
           next < queue.size())
    {
      const std::size_t i = queue[next++];
      const StudyCase& c = study.cases[i];
      fs::create_directories(c.output);
      fs::remove(c.output / app::completion_marker);
      const fs::path log = c.output / "run.log";
      const bool resumes = continues_from_checkpoint(c);
      std::string error;
      const pid_t pid = spawn(options.command(c), log, resumes, error);
      if (pid < 0)
      {
        outcomes[i] = {Status::failed, 127, 0, error};
        ++finished, ++failed;
        finished_steps += std::max(c.steps(), 1L);
        out << "[FAIL] " << c.name << ": " << error << "\n";
        continue;
      }
      running.push_back({i, pid, Clock::now()});
      out << "[start] " << c.name << " (" << c.ranks << " rank"
          << (c.ranks > 1 ? "s" : "") << ", " << c.steps() << " steps"
          << (resumes ? ", from its latest checkpoint" : "") << "), log "
          << log.string() << "\n"
          << std::flush;
    }
    if (stopping && next < queue.size())
      next = queue.size(); // the rest stay not_run

    for (std::size_t k = 0; k < running.size();)
    {
      int status = 0;
      if (waitpid(running[k].pid, &status, WNOHANG) != running[k].pid)
      {
        ++k;
        continue;
      }
      const Running r = running[k];
      running.erase(running.begin() + k);
      const StudyCase& c = study.cases[r.index];
      CaseOutcome& o = outcomes[r.index];
      o.exit_code = exit_code(status);
      o.seconds = seconds_between(r.start, Clock::now());
      ++finished;
      finished_steps += std::max(c.steps(), 1L);
      if (o.exit_code == 0 && fs::exists(c.output / app::completion_marker))
      {
        o.status = Status::succeeded;
        out << "[done] " << c.name << " in " << format_duration(o.seconds)
            << "\n";
      }
      else
      {
        o.status = Status::failed;
        o.message = o.exit_code == 0 ? "exited 0 without writing " +
                                           std::string(app::completion_marker)
                                     : last_line(c.output / "run.log");
        ++failed;
        out << "[FAIL] " << c.name << ": exit code " << o.exit_code << " after "
            << format_duration(o.seconds) << ": " << o.message << " (log "
            << (c.output / "run.log").string() << ")\n";
      }
      report(Clock::now());
      last_report = Clock::now();
    }
    const Clock::time_point now = Clock::now();
    if (!running.empty() &&
        seconds_between(last_report, now) >= options.progress_interval)
    {
      report(now);
      last_report = now;
    }
    if (!running.empty())
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  return outcomes;
}

void print_summary(std::ostream& out, const Study& study,
                   const std::vector<CaseOutcome>& outcomes,
                   double wall_seconds)
{
  using Status = CaseOutcome::Status;
  std::size_t ok = 0, skipped = 0, failed = 0, not_run = 0;
  for (const CaseOutcome& o : outcomes)
  {
    ok += o.status == Status::succeeded;
    skipped += o.status == Status::skipped;
    failed += o.status == Status::failed;
    not_run += o.status == Status::not_run;
  }
  out << "\nstudy " << study.name << ": " << outcomes.size() << " cases, " << ok
      << " succeeded, " << skipped << " skipped (complete), " << failed
      << " failed";
  if (not_run > 0)
    out << ", " << not_run << " not run";
  out << "; " << format_duration(wall_seconds) << "\n";
  out << "  " << std::left << std::setw(24) << "case" << std::setw(11)
      << "status" << std::setw(6) << "exit" << std::setw(9) << "time"
      << "folder\n";
  for (std::size_t i = 0; i < outcomes.size(); ++i)
  {
    const CaseOutcome& o = outcomes[i];
    const char* status[] = {"not run", "skipped", "ok", "FAILED"};
    out << "  " << std::setw(24) << study.cases[i].name << std::setw(11)
        << status[static_cast<int>(o.status)] << std::setw(6)
        << (o.exit_code >= 0 ? std::to_string(o.exit_code) : "-")
        << std::setw(9)
        << (o.status == Status::succeeded || o.status == Status::failed
                ? format_duration(o.seconds)
                : "-")
        << study.cases[i].output.string() << "\n";
    if (o.status == Status::failed)
      out << "      " << o.message << "\n";
  }
  out << std::right << std::flush;
}
} // namespace anxfsi::study
