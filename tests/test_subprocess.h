// Running the command line as subprocesses of a test, several at a time:
// each child gets the environment of a plain singleton run (the MPI
// variables of this possibly MPI-launched test removed) and a TMPDIR of
// its own, and its stdout and stderr go to a log file.
#pragma once

#include <chrono>
#include <csignal>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <spawn.h>
#include <stdexcept>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

extern char** environ;

namespace anxfsi::test
{
/// What a subprocess did.
struct Outcome
{
  int code = -1;
  int signal = 0;
  bool timed_out = false;
  std::string output; ///< stdout and stderr
};

inline std::string read_text(const std::filesystem::path& p)
{
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// The environment for the children: without the MPI variables of this
/// (possibly MPI-launched) test process, and with singleton MPI runs that
/// start no daemon. Generated meshes go to `work`/mesh-cache.
inline std::vector<std::string>
child_environment(const std::filesystem::path& work)
{
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e)
  {
    const std::string v = *e;
    if (v.rfind("OMPI_", 0) == 0 || v.rfind("PMIX_", 0) == 0 ||
        v.rfind("TMPDIR=", 0) == 0 || v.rfind("OPAL_", 0) == 0 ||
        v.rfind("ORTE_", 0) == 0)
      continue;
    env.push_back(v);
  }
  env.push_back("OMPI_MCA_ess_singleton_isolated=1");
  env.push_back("OMPI_ALLOW_RUN_AS_ROOT=1");
  env.push_back("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1");
  env.push_back("ANXFSI_MESH_CACHE=" + (work / "mesh-cache").string());
  return env;
}

/// Runs the commands (argv[0] a program path) as subprocesses, `jobs` at a
/// time, each killed after `time_limit` seconds; logs and TMPDIRs go under
/// `work`.
inline std::vector<Outcome>
run_all(const std::vector<std::vector<std::string>>& commands, int jobs,
        const std::filesystem::path& work, double time_limit)
{
  namespace fs = std::filesystem;
  const std::vector<std::string> env_strings = child_environment(work);
  std::vector<char*> envp;
  for (auto& s : env_strings)
    envp.push_back(const_cast<char*>(s.c_str()));
  envp.push_back(nullptr); // TMPDIR of each child
  envp.push_back(nullptr);

  struct Running
  {
    pid_t pid;
    std::size_t index;
    std::chrono::steady_clock::time_point start;
  };
  std::vector<Outcome> outcomes(commands.size());
  std::vector<Running> running;
  std::size_t next = 0;
  auto log_of = [&work](std::size_t i)
  { return work / "logs" / (std::to_string(i) + ".log"); };
  fs::create_directories(work / "logs");
  while (next < commands.size() || !running.empty())
  {
    while (next < commands.size() && static_cast<int>(running.size()) < jobs)
    {
      std::vector<char*> argv;
      for (auto& s : commands[next])
        argv.push_back(const_cast<char*>(s.c_str()));
      argv.push_back(nullptr);
      posix_spawn_file_actions_t actions;
      posix_spawn_file_actions_init(&actions);
      const std::string log = log_of(next).string();
      posix_spawn_file_actions_addopen(&actions, 1, log.c_str(),
                                       O_WRONLY | O_CREAT | O_TRUNC, 0644);
      posix_spawn_file_actions_adddup2(&actions, 1, 2);
      posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
      // Singleton MPI runs started together must not share a session
      // folder (one removes it while another creates it).
      const fs::path tmp = work / "tmp" / std::to_string(next);
      fs::create_directories(tmp);
      const std::string tmpdir = "TMPDIR=" + tmp.string();
      envp[envp.size() - 2] = const_cast<char*>(tmpdir.c_str());
      pid_t pid;
      const int error = posix_spawn(&pid, argv[0], &actions, nullptr,
                                    argv.data(), envp.data());
      posix_spawn_file_actions_destroy(&actions);
      if (error != 0)
        throw std::runtime_error("cannot start " + commands[next][0]);
      running.push_back({pid, next, std::chrono::steady_clock::now()});
      ++next;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    for (auto it = running.begin(); it != running.end();)
    {
      int status = 0;
      Outcome& o = outcomes[it->index];
      const pid_t done = waitpid(it->pid, &status, WNOHANG);
      const double seconds = std::chrono::duration<double>(
                                 std::chrono::steady_clock::now() - it->start)
                                 .count();
      if (done == 0 && seconds > time_limit)
      {
        kill(it->pid, SIGKILL);
        waitpid(it->pid, &status, 0);
        o.timed_out = true;
      }
      else if (done == 0)
      {
        ++it;
        continue;
      }
      if (WIFEXITED(status))
        o.code = WEXITSTATUS(status);
      else if (WIFSIGNALED(status) && !o.timed_out)
        o.signal = WTERMSIG(status);
      o.output = read_text(log_of(it->index));
      it = running.erase(it);
    }
  }
  return outcomes;
}
} // namespace anxfsi::test
