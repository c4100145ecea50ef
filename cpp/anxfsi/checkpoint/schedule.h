// When a time loop writes checkpoints, how many it keeps, and what it
// restarts from: the part of checkpointing the rigid and coupled runs share.
#pragma once

#include "anxfsi/checkpoint/checkpoint.h"
#include <cstdint>
#include <filesystem>
#include <functional>
#include <mpi.h>
#include <optional>
#include <string>

namespace anxfsi::checkpoint
{
/// The checkpoint settings of a run.
struct Schedule
{
  int interval = 0;             ///< steps between checkpoints; 0: none
  int keep = 2;                 ///< newest checkpoints kept, >= 1
  std::filesystem::path folder; ///< where checkpoint_<step>.h5 are written
  std::string identity;         ///< what the state belongs to (the case)

  bool enabled() const { return interval > 0; }
  /// A regular checkpoint after `step`, or the run's last step.
  bool due(int step, int last_step) const
  {
    return enabled() && (step % interval == 0 || step == last_step);
  }
};

/// The step and time a run continues from the checkpoint `restart`
/// (collective): its run/step and run/time, after checking its identity
/// against schedule.identity (which includes the time step). Checkpoints of
/// later steps in schedule.folder are deleted: they belong to the run being
/// redone. std::nullopt if `restart` is empty.
/// @throws CheckpointError naming the file and the mismatch
struct RestartPoint
{
  std::int64_t step = 0;
  double time = 0;
  std::unique_ptr<Reader> reader;
};
std::optional<RestartPoint> open_restart(MPI_Comm comm,
                                         const Schedule& schedule,
                                         const std::filesystem::path& restart);

/// Write checkpoint `step` (time t, time step dt): `fill` adds the solver
/// state, then commit; older checkpoints beyond schedule.keep are deleted.
/// Collective. Prints one line on rank 0.
/// @throws CheckpointWriteError if it cannot be written (the temporary file
/// is removed; the earlier checkpoints stay)
void write_checkpoint(MPI_Comm comm, const Schedule& schedule,
                      std::int64_t step, double t, double dt,
                      const std::function<void(Writer&)>& fill);
} // namespace anxfsi::checkpoint
