// The shared time loop of the rigid, solid-only and coupled runs.
#include "anxfsi/run/run_loop.h"
#include "anxfsi/core/mpi.h"
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <sstream>

namespace anxfsi
{
namespace
{
/// The signal that asked the run to stop (0: none). Set by the handler,
/// read at the step boundary.
volatile std::sig_atomic_t stop_signal = 0;

/// Repeated signals change nothing: Slurm's time limit and srun may send
/// SIGTERM more than once, and SIGKILL follows anyway.
extern "C" void request_stop(int signal) { stop_signal = signal; }

/// SIGTERM and SIGUSR1 set stop_signal while in scope (the steps of a
/// loop); the previous handlers come back after it.
class StopHandlers
{
public:
  StopHandlers()
  {
    stop_signal = 0;
    _term = std::signal(SIGTERM, request_stop);
    _usr1 = std::signal(SIGUSR1, request_stop);
  }
  ~StopHandlers()
  {
    std::signal(SIGTERM, _term);
    std::signal(SIGUSR1, _usr1);
  }
  StopHandlers(const StopHandlers&) = delete;
  StopHandlers& operator=(const StopHandlers&) = delete;

private:
  void (*_term)(int) = SIG_DFL;
  void (*_usr1)(int) = SIG_DFL;
};

const char* signal_name(int signal)
{
  return signal == SIGUSR1 ? "SIGUSR1" : "SIGTERM";
}
} // namespace

RunLoop::RunLoop(MPI_Comm comm, int steps, double dt,
                 const std::filesystem::path& output_folder,
                 checkpoint::Schedule schedule, const RunFlags& flags)
    : _comm(comm), _exit_code(flags.exit_code), _peer_wait(flags.peer_wait),
      _steps(steps), _dt(dt), _schedule(std::move(schedule))
{
  MPI_Comm_rank(comm, &_rank);
  MPI_Comm_dup(comm, &_failure_comm);
  // A restart continues the output files after the checkpoint's time.
  _restart = checkpoint::open_restart(comm, _schedule, flags.restart);
  if (_restart)
  {
    _first = static_cast<int>(_restart->step) + 1;
    _last_checkpoint = static_cast<int>(_restart->step);
    _resume = _restart->time;
    _kept_rows = static_cast<std::size_t>(_restart->step);
  }
  if (_rank == 0)
    std::filesystem::create_directories(output_folder);
  MPI_Barrier(comm);
}

RunLoop::~RunLoop()
{
  if (_failure_comm != MPI_COMM_NULL)
    MPI_Comm_free(&_failure_comm);
}

void RunLoop::restore(Stepper& stepper)
{
  if (!_restart || !_restart->reader)
    return;
  stepper.read_state(*_restart->reader);
  _restart->reader.reset(); // close the file
}

void RunLoop::run(Stepper& stepper)
{
  restore(stepper);
  {
    const StopHandlers handlers; // for the steps only
    step_all(stepper);
  }
  stepper.finish();
}

void RunLoop::step_all(Stepper& stepper)
{
  StepProgress progress(_steps);
  for (int k = _first; k <= _steps; ++k)
  {
    progress.start(k);
    try
    {
      stepper.step(k);
    }
    catch (const std::exception& e)
    {
      if (!all_ranks_failed(_failure_comm, _peer_wait))
        end_job_alone(k, e);
      failed_step(stepper, k, e);
      throw;
    }
    stepper.write_outputs(k);
    const double seconds = progress.finish();
    stepper.print_step(k, progress, seconds);
    if (_schedule.due(k, _steps))
      write_checkpoint(stepper, k);
    if (k == _steps)
      return; // done: a signal now changes nothing
    if (const int signal = stop_requested())
      stop(stepper, k, signal);
  }
}

void RunLoop::failed_step(Stepper& stepper, int k, const std::exception& e)
{
  stepper.keep_last_state(k);
  // The committed state is still that of step k - 1.
  if (_schedule.enabled() && stepper.has_state() && k > 1 &&
      _last_checkpoint != k - 1)
  {
    try
    {
      write_checkpoint(stepper, k - 1);
    }
    catch (const std::exception& ce)
    {
      if (_rank == 0)
        std::cerr << "anxfsi: could not checkpoint step " << k - 1 << ": "
                  << ce.what() << "\n";
    }
  }
  stepper.report_failure(k, e, _last_checkpoint);
}

void RunLoop::end_job_alone(int k, const std::exception& e) const
{
  const int code = _exit_code ? _exit_code(std::current_exception()) : 1;
  std::ostringstream what;
  what << "anxfsi: error (rank " << _rank << " only, step " << k << "/"
       << _steps << "): " << e.what() << "\nanxfsi: the other ranks did not "
       << "fail this step; ending the job (exit code " << code << "): ";
  if (_last_checkpoint >= 0)
    what << "the last checkpoint is step " << _last_checkpoint << " in "
         << _schedule.folder.string() << "\n";
  else
    what << "no checkpoint was written\n";
  std::cerr << what.str() << std::flush;
  MPI_Abort(_comm, code);
  std::abort(); // MPI_Abort does not return
}

void RunLoop::write_checkpoint(const Stepper& stepper, int k)
{
  checkpoint::write_checkpoint(_comm, _schedule, k, k * _dt, _dt,
                               [&](checkpoint::Writer& out)
                               { stepper.write_state(out); });
  _last_checkpoint = k;
}

int RunLoop::stop_requested() const
{
  // Every rank stops at the same step, whichever saw the signal.
  int local = stop_signal, global = 0;
  MPI_Allreduce(&local, &global, 1, MPI_INT, MPI_MAX, _comm);
  return global;
}

void RunLoop::stop(const Stepper& stepper, int k, int signal)
{
  const bool saved = stepper.has_state() && !_schedule.folder.empty();
  if (saved && _last_checkpoint != k)
    write_checkpoint(stepper, k);
  std::ostringstream what;
  what << "stopped by " << signal_name(signal) << " after step " << k << "/"
       << _steps;
  if (_dt > 0) // (a quasi-static solid run has load steps)
    what << " (t = " << k * _dt << " s)";
  what << ": ";
  if (saved)
    what << "its checkpoint is in " << _schedule.folder.string()
         << " (continue with anxfsi run CASE --restart latest)";
  else
    what << "this run writes no checkpoints and cannot be continued";
  throw RunStopped(what.str());
}
} // namespace anxfsi
