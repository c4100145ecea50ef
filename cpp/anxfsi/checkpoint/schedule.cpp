// Checkpoint schedule: regular and final checkpoints, pruning, restart.
#include "anxfsi/checkpoint/schedule.h"
#include "anxfsi/checkpoint/collective.h"
#include <algorithm>
#include <iostream>
#include <vector>

namespace anxfsi::checkpoint
{
namespace fs = std::filesystem;

std::optional<RestartPoint>
open_restart(MPI_Comm comm, const Schedule& schedule, const fs::path& restart)
{
  if (restart.empty())
    return std::nullopt;
  RestartPoint point;
  point.reader = std::make_unique<Reader>(comm, restart);
  const Reader& r = *point.reader;
  r.require_identity(schedule.identity);
  point.step = r.integer("run/step");
  point.time = r.scalar("run/time");
  // Checkpoints of later steps belong to the run being redone from here.
  together(comm,
           [&]
           {
             int rank = 0;
             MPI_Comm_rank(comm, &rank);
             if (rank != 0 || schedule.folder.empty())
               return;
             for (const auto& [step, file] : list_checkpoints(schedule.folder))
               if (step > point.step && !fs::equivalent(file, r.path()))
                 fs::remove(file);
           });
  return point;
}

void write_checkpoint(MPI_Comm comm, const Schedule& schedule,
                      std::int64_t step, double t, double dt,
                      const std::function<void(Writer&)>& fill)
{
  try
  {
    int rank = 0;
    MPI_Comm_rank(comm, &rank);
    together(comm,
             [&]
             {
               if (rank == 0)
                 fs::create_directories(schedule.folder);
             });
    Writer out(comm, step_file(schedule.folder, step), schedule.identity);
    out.add_integer("run/step", step);
    out.add_scalar("run/time", t);
    out.add_scalar("run/dt", dt);
    fill(out);
    out.commit();

    // Keep the newest `keep`: the one just written is complete on disk.
    together(comm,
             [&]
             {
               if (rank != 0)
                 return;
               const auto found = list_checkpoints(schedule.folder);
               for (std::size_t i = std::max(schedule.keep, 1);
                    i < found.size(); ++i)
                 fs::remove(found[i].second);
               std::cout << "checkpoint: step " << step << " (t = " << t
                         << " s) in " << out.path().string() << "\n";
             });
  }
  catch (const CheckpointError& e)
  {
    // Not bad input: the run failed (a full disk, an I/O error).
    throw CheckpointWriteError(e.what());
  }
}
} // namespace anxfsi::checkpoint
