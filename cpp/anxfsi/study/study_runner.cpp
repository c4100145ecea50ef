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

/// Start a case's process with its output in <output>/run.log (appended to
/// by a case that continues from a checkpoint).
pid_t spawn(const std::vector<std::string>& command, const fs::path& log,
            bool append, std::string& error)
{
  std::vector<char*> argv;
  argv.reserve(command.size() + 1);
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

namespace
{
/// While a study runs, SIGINT and SIGTERM set `interrupted` (the running
/// cases are stopped, not the runner); the handlers before are restored
/// after.
class InterruptGuard
{
public:
  InterruptGuard()
  {
    struct sigaction action = {};
    action.sa_handler = on_interrupt;
    sigaction(SIGINT, &action, &_old_int);
    sigaction(SIGTERM, &action, &_old_term);
    interrupted = 0;
  }
  ~InterruptGuard()
  {
    sigaction(SIGINT, &_old_int, nullptr);
    sigaction(SIGTERM, &_old_term, nullptr);
  }
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

private:
  struct sigaction _old_int = {}, _old_term = {};
};

/// The cases of a study as a pool of processes: those waiting, those
/// running, and how each ended.
class CasePool
{
public:
  /// Queues every case that is not complete (and says so).
  CasePool(const Study& study, const RunnerOptions& options, std::ostream& out);

  /// Runs the queue, options.parallel at a time, to the end or until
  /// interrupted; @return one outcome per case
  std::vector<CaseOutcome> run();

private:
  using Status = CaseOutcome::Status;
  struct Running
  {
    std::size_t index;
    pid_t pid;
    Clock::time_point start;
  };

  void stop_if_interrupted();
  void start_cases();
  void collect_finished();
  void finish(const Running& r, int status);
  void report(Clock::time_point now);
  /// The steps of a case, for the study's fraction done (at least 1).
  static long weight(const StudyCase& c) { return std::max(c.steps(), 1L); }

  const Study& _study;
  const RunnerOptions& _options;
  std::ostream& _out;
  std::vector<CaseOutcome> _outcomes;
  std::vector<std::size_t> _queue; // the cases to run, in order
  long _total_steps = 0;
  Clock::time_point _start, _last_report;
  std::vector<Running> _running;
  std::size_t _next = 0, _finished = 0, _failed = 0;
  long _finished_steps = 0;
  bool _stopping = false;
};

CasePool::CasePool(const Study& study, const RunnerOptions& options,
                   std::ostream& out)
    : _study(study), _options(options), _out(out), _outcomes(study.cases.size())
{
  const std::size_t n = study.cases.size();
  for (std::size_t i = 0; i < n; ++i)
  {
    const StudyCase& c = study.cases[i];
    const CaseState state = case_state(c);
    if (state == CaseState::complete)
    {
      _outcomes[i].status = Status::skipped;
      out << "[skip] " << c.name << ": complete in " << c.output.string()
          << "\n";
      continue;
    }
    if (state != CaseState::pending)
      out << "[rerun] " << c.name << ": " << to_string(state) << "\n";
    _queue.push_back(i);
    _total_steps += weight(c);
  }
  out << "study " << study.name << ": " << _queue.size() << " of " << n
      << " cases to run, " << options.parallel << " at a time\n"
      << std::flush;
}

std::vector<CaseOutcome> CasePool::run()
{
  _start = _last_report = Clock::now();
  while (_next < _queue.size() || !_running.empty())
  {
    stop_if_interrupted();
    start_cases();
    collect_finished();
    const Clock::time_point now = Clock::now();
    if (!_running.empty() &&
        seconds_between(_last_report, now) >= _options.progress_interval)
    {
      report(now);
      _last_report = now;
    }
    if (!_running.empty())
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return _outcomes;
}

void CasePool::stop_if_interrupted()
{
  if (!interrupted || _stopping)
    return;
  _stopping = true;
  _out << "study " << _study.name << ": interrupted, stopping "
       << _running.size() << " running case(s)\n";
  for (const Running& r : _running)
    kill(r.pid, SIGTERM);
}

/// Fill the free slots from the queue (none once stopping: the rest stay
/// not_run).
void CasePool::start_cases()
{
  while (!_stopping && _running.size() < std::size_t(_options.parallel) &&
         _next < _queue.size())
  {
    const std::size_t i = _queue[_next++];
    const StudyCase& c = _study.cases[i];
    fs::create_directories(c.output);
    fs::remove(c.output / app::completion_marker);
    const fs::path log = c.output / "run.log";
    const bool resumes = continues_from_checkpoint(c);
    std::string error;
    const pid_t pid = spawn(_options.command(c), log, resumes, error);
    if (pid < 0)
    {
      _outcomes[i] = {Status::failed, 127, 0, error};
      ++_finished, ++_failed;
      _finished_steps += weight(c);
      _out << "[FAIL] " << c.name << ": " << error << "\n";
      continue;
    }
    _running.push_back({i, pid, Clock::now()});
    _out << "[start] " << c.name << " (" << c.ranks << " rank"
         << (c.ranks > 1 ? "s" : "") << ", " << c.steps() << " steps"
         << (resumes ? ", from its latest checkpoint" : "") << "), log "
         << log.string() << "\n"
         << std::flush;
  }
  if (_stopping && _next < _queue.size())
    _next = _queue.size();
}

void CasePool::collect_finished()
{
  for (std::size_t k = 0; k < _running.size();)
  {
    int status = 0;
    if (waitpid(_running[k].pid, &status, WNOHANG) != _running[k].pid)
    {
      ++k;
      continue;
    }
    const Running r = _running[k];
    _running.erase(_running.begin() + k);
    finish(r, status);
    report(Clock::now());
    _last_report = Clock::now();
  }
}

/// A case's process ended with `status`: it succeeded if it exited 0 and
/// wrote its completion marker.
void CasePool::finish(const Running& r, int status)
{
  const StudyCase& c = _study.cases[r.index];
  CaseOutcome& o = _outcomes[r.index];
  o.exit_code = exit_code(status);
  o.seconds = seconds_between(r.start, Clock::now());
  ++_finished;
  _finished_steps += weight(c);
  if (o.exit_code == 0 && fs::exists(c.output / app::completion_marker))
  {
    o.status = Status::succeeded;
    _out << "[done] " << c.name << " in " << format_duration(o.seconds) << "\n";
    return;
  }
  o.status = Status::failed;
  o.message = o.exit_code == 0 ? "exited 0 without writing " +
                                     std::string(app::completion_marker)
                               : last_line(c.output / "run.log");
  ++_failed;
  _out << "[FAIL] " << c.name << ": exit code " << o.exit_code << " after "
       << format_duration(o.seconds) << ": " << o.message << " (log "
       << (c.output / "run.log").string() << ")\n";
}

/// One line per running case (its simulated time and ETA), then the
/// study's: cases finished, running and waiting, the fraction of the steps
/// done and the ETA.
void CasePool::report(Clock::time_point now)
{
  double done = _finished_steps;
  for (const Running& r : _running)
  {
    const StudyCase& c = _study.cases[r.index];
    const double t = simulated_time(c.output);
    const double f = t > 0 && c.t_end > 0 ? std::min(t / c.t_end, 1.0) : 0;
    const double elapsed = seconds_between(r.start, now);
    done += f * weight(c);
    _out << "  " << std::left << std::setw(24) << c.name << std::right;
    if (t < 0)
      _out << " starting";
    else
      _out << " t = " << std::fixed << std::setprecision(3) << t << " / "
           << c.t_end << " s (" << std::setprecision(0) << 100 * f << " %)"
           << std::defaultfloat << std::setprecision(6);
    _out << "  " << format_duration(elapsed);
    if (f > 0)
      _out << ", ETA " << format_duration(elapsed * (1 - f) / f);
    _out << "\n";
  }
  const double fraction = _total_steps > 0 ? done / _total_steps : 1;
  const double elapsed = seconds_between(_start, now);
  _out << "study " << _study.name << ": " << _finished << "/" << _queue.size()
       << " finished (" << _failed << " failed), " << _running.size()
       << " running, " << _queue.size() - _next << " waiting; " << std::fixed
       << std::setprecision(0) << 100 * fraction << " % of the steps"
       << std::defaultfloat << std::setprecision(6) << ", elapsed "
       << format_duration(elapsed);
  if (fraction > 0 && fraction < 1)
    _out << ", ETA " << format_duration(elapsed * (1 - fraction) / fraction);
  _out << "\n" << std::flush;
}
} // namespace

std::vector<CaseOutcome>
run_study(const Study& study, const RunnerOptions& options, std::ostream& out)
{
  CasePool pool(study, options, out);
  const InterruptGuard guard;
  return pool.run();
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
