// The time loop every run shares: restart, the step sequence, progress
// lines, regular checkpoints, the checkpoint of the last converged step
// when a step fails, and a clean stop on SIGTERM or SIGUSR1 (what Slurm
// sends ahead of a job's time limit). The rigid, solid-only and coupled runs
// supply their step, outputs and state as a Stepper.
//
// The algorithm of RunLoop::run(stepper):
//   restore      on a restart: stepper.read_state(checkpoint of step r),
//                first step r + 1, else first step 1
//   for k = first .. last:
//     step       stepper.step(k): solve, check, commit; if it throws, the
//                committed state is still that of step k - 1. Did every
//                rank fail (a non-blocking barrier, flags.peer_wait)? If
//                not, the others wait in a collective call that this rank
//                will never join: print the cause with the rank and end
//                the job (MPI_Abort, flags.exit_code), before anything
//                collective. Else stepper.keep_last_state(k), a checkpoint
//                of step k - 1 (unless it is written already),
//                stepper.report_failure, rethrow
//     outputs    stepper.write_outputs(k): QoIs, CSV row, fields
//     progress   stepper.print_step(k, progress, wall time of the step)
//     checkpoint every schedule.interval steps and at the last
//     stop?      (k < last) a SIGTERM or SIGUSR1 seen on any rank
//                (MPI_Allreduce of a flag the handler set): a checkpoint
//                of step k, throw RunStopped (exit code 8)
//   finish       stepper.finish(): the outputs of the whole run
#pragma once

#include "anxfsi/checkpoint/schedule.h"
#include "anxfsi/core/step_progress.h"
#include <chrono>
#include <exception>
#include <filesystem>
#include <functional>
#include <mpi.h>
#include <optional>
#include <stdexcept>
#include <string>

namespace anxfsi
{
/// What the command line tells every run alike (`anxfsi run --restart`,
/// `--verbose`), set once.
struct RunFlags
{
  /// The checkpoint to continue from, or "" (from the start).
  std::filesystem::path restart;
  /// Every solver's monitor (Newton iterations, coupling sub-iterations)
  /// and each step's phase times; else one line per step.
  bool verbose = false;
  /// The exit code of a failure (docs/exit-codes.md), for a step that
  /// failed on some ranks only and so ends the job itself; none: 1.
  std::function<int(std::exception_ptr)> exit_code;
  /// How long a rank whose step failed waits for the others to fail it too
  /// before it ends the job alone.
  std::chrono::milliseconds peer_wait{std::chrono::seconds(30)};
};

/// A run stopped on SIGTERM or SIGUSR1 after a completed step, its state in
/// a checkpoint (exit code 8: continue it with --restart latest).
class RunStopped : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// One run's part of the loop (see the file comment for the order).
class Stepper
{
public:
  virtual ~Stepper() = default;
  /// Solve step k (from t_{k-1} to t_k), check it and commit it; on a
  /// throw the committed state must still be that of step k - 1.
  virtual void step(int k) = 0;
  /// After step k: its QoIs, its row of the time series and its fields.
  virtual void write_outputs(int k) = 0;
  /// Step k's line on stdout (rank 0); `seconds` is its wall time.
  virtual void print_step(int k, const StepProgress& progress,
                          double seconds) = 0;
  /// The state after the last committed step, and back (collective); runs
  /// without checkpoints keep the defaults.
  virtual void write_state(checkpoint::Writer&) const {}
  virtual void read_state(const checkpoint::Reader&) {}
  /// Whether write_state() writes anything (runs that cannot restart: no).
  virtual bool has_state() const { return true; }
  /// Step k failed: keep the last converged state in the output files
  /// (before the failure checkpoint).
  virtual void keep_last_state(int) {}
  /// Step k failed with `e`: say what and where the last good state is
  /// (after the failure checkpoint; last_checkpoint is -1 if none).
  virtual void report_failure(int, const std::exception&, int) {}
  /// After the last step: the outputs of the whole run (time averages).
  virtual void finish() {}
};

/// Owns the loop of a run of `steps` steps of `dt` (see the file comment).
class RunLoop
{
public:
  /// Opens the restart checkpoint (flags.restart; checkpoints of later
  /// steps are deleted) and creates the output folder. Collective.
  /// @throws checkpoint::CheckpointError for a checkpoint that does not
  /// belong to this run
  RunLoop(MPI_Comm comm, int steps, double dt,
          const std::filesystem::path& output_folder,
          checkpoint::Schedule schedule, const RunFlags& flags);
  ~RunLoop();
  RunLoop(const RunLoop&) = delete;
  RunLoop& operator=(const RunLoop&) = delete;

  /// On a restart, the checkpoint's time: the output files are continued
  /// after it.
  std::optional<double> resume_time() const { return _resume; }
  /// On a restart, the rows of the time series to keep (one per step).
  std::optional<std::size_t> kept_rows() const { return _kept_rows; }
  /// The first step this process solves.
  int first_step() const { return _first; }
  int last_step() const { return _steps; }
  /// The step of the newest checkpoint written or restarted from, -1 if
  /// none.
  int last_checkpoint() const { return _last_checkpoint; }

  /// On a restart, stepper.read_state(checkpoint), then the checkpoint is
  /// closed; else nothing. Called by run(), or earlier by a run whose
  /// outputs need the restored state. Collective.
  void restore(Stepper& stepper);

  /// Steps first_step() .. last_step(). Collective.
  /// @throws whatever a step throws (after the failure checkpoint), RunStopped
  /// after a signal
  void run(Stepper& stepper);

private:
  void step_all(Stepper& stepper);
  void failed_step(Stepper& stepper, int k, const std::exception& e);
  /// Step k failed on this rank and not on all: the cause, then
  /// MPI_Abort (nothing collective can complete any more).
  [[noreturn]] void end_job_alone(int k, const std::exception& e) const;
  void write_checkpoint(const Stepper& stepper, int k);
  /// The signal any rank has seen (0: none). Collective.
  int stop_requested() const;
  [[noreturn]] void stop(const Stepper& stepper, int k, int signal);

  MPI_Comm _comm;
  /// A duplicate of _comm for the barrier after a failed step: other ranks
  /// may still be inside a collective call on _comm.
  MPI_Comm _failure_comm = MPI_COMM_NULL;
  std::function<int(std::exception_ptr)> _exit_code;
  std::chrono::milliseconds _peer_wait;
  int _rank = 0, _steps, _first = 1, _last_checkpoint = -1;
  double _dt;
  checkpoint::Schedule _schedule;
  std::optional<checkpoint::RestartPoint> _restart;
  std::optional<double> _resume;
  std::optional<std::size_t> _kept_rows;
};
} // namespace anxfsi
