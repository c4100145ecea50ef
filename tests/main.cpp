// GoogleTest entry point shared by all tests: initialises MPI and PETSc so a
// test runs the same way in serial and under mpirun.
#include "anxfsi/core/petsc_check.h"
#include "anxfsi/core/process.h"
#include <dolfinx/common/log.h>
#include <gtest/gtest.h>
#include <mpi.h>
#include <petscsys.h>

int main(int argc, char** argv)
{
  anxfsi::ensure_reproducible_partitioning(argv);
  ::testing::InitGoogleTest(&argc, argv);
  PetscInitialize(&argc, &argv, nullptr, nullptr);
  anxfsi::petsc::use_exceptions_for_errors(); // as the command line does
  loguru::g_stderr_verbosity = loguru::Verbosity_WARNING;
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  // Only rank 0 reports, so parallel logs read like serial ones.
  if (rank != 0)
  {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  const int result = RUN_ALL_TESTS();
  // A failure on any rank fails the run on every rank.
  int global = 0;
  MPI_Allreduce(&result, &global, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  PetscFinalize();
  return global;
}
