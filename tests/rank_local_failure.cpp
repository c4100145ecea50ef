// A three-step run whose step 2 fails, for tests/CMakeLists.txt's
// run_loop_* tests under mpirun -n 2:
//   rank_local_failure one  FOLDER   only rank 1 fails (rank 0 is inside a
//                                    collective call of its solve)
//   rank_local_failure all  FOLDER   every rank fails (a collective check)
// One rank alone must end the job with the failure's exit code and its rank
// named (not hang in rank 0's MPI_Allreduce); all ranks together get the
// checkpoint of step 1 and leave through the exception as a run does.
#include "anxfsi/app/exit_codes.h"
#include "anxfsi/core/errors.h"
#include "anxfsi/run/run_loop.h"
#include <iostream>
#include <mpi.h>
#include <string>

namespace
{
using namespace anxfsi;

class FailingSteps : public Stepper
{
public:
  FailingSteps(MPI_Comm comm, bool everywhere)
      : _comm(comm), _everywhere(everywhere)
  {
    MPI_Comm_rank(comm, &_rank);
  }
  void step(int k) override
  {
    if (k == 2 && (_everywhere || _rank == 1))
      throw NotFinite("fluid step 2: the velocity is NaN (rank " +
                      std::to_string(_rank) + ")");
    // A stand-in for the solve's collective calls.
    double sum = 0, one = 1;
    MPI_Allreduce(&one, &sum, 1, MPI_DOUBLE, MPI_SUM, _comm);
    _state = sum * k;
  }
  void write_outputs(int) override {}
  void print_step(int, const StepProgress&, double) override {}
  void write_state(checkpoint::Writer& out) const override
  {
    out.add_scalar("state", _state);
  }

private:
  MPI_Comm _comm;
  int _rank = 0;
  bool _everywhere;
  double _state = 0;
};
} // namespace

int main(int argc, char** argv)
{
  MPI_Init(&argc, &argv);
  if (argc != 3)
  {
    std::cerr << "usage: rank_local_failure one|all FOLDER\n";
    return 2;
  }
  const std::string which = argv[1];
  const std::filesystem::path folder = argv[2];
  int code = 0;
  std::string message;
  {
    checkpoint::Schedule schedule;
    schedule.interval = 10; // none regular: only the failure's
    schedule.folder = folder / "checkpoints";
    schedule.identity = "rank_local_failure";
    RunFlags flags;
    flags.exit_code = [](std::exception_ptr e)
    {
      std::string m;
      return app::exit_code(std::move(e), m);
    };
    flags.peer_wait = std::chrono::seconds(2);
    try
    {
      RunLoop loop(MPI_COMM_WORLD, 3, 0.1, folder, schedule, flags);
      FailingSteps steps(MPI_COMM_WORLD, which == "all");
      loop.run(steps);
    }
    catch (...)
    {
      code = app::exit_code(std::current_exception(), message);
    }
  }
  int rank;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  const bool kept = std::filesystem::exists(folder / "checkpoints" /
                                            "checkpoint_00000001.h5");
  if (rank == 0)
    std::cerr << "failed together (exit code " << code << ", checkpoint of "
              << "step 1 " << (kept ? "written" : "missing") << "): " << message
              << "\n";
  MPI_Finalize();
  return code;
}
