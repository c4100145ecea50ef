#include "anxfsi/app/exit_codes.h"
#include "anxfsi/app/output_folder.h"
#include "anxfsi/app/run_case.h"
#include "anxfsi/checkpoint/hdf5_file.h"
#include "anxfsi/core/errors.h"
#include "anxfsi/coupling/coupling_errors.h"
#include "anxfsi/run/run_loop.h"
#include <new>

namespace anxfsi::app
{
int exit_code(std::exception_ptr failure, std::string& message)
{
  try
  {
    std::rethrow_exception(std::move(failure));
  }
  catch (const InputError& e) // includes config and checkpoint errors
  {
    message = e.what();
    return 2;
  }
  catch (const NotAvailable& e)
  {
    message = e.what();
    return 3;
  }
  catch (const coupling::CouplingNotConverged& e)
  {
    message = e.what();
    return 4;
  }
  catch (const coupling::CouplingResidualNotFinite& e)
  {
    message = e.what();
    return 5;
  }
  catch (const NotFinite& e)
  {
    message = e.what();
    return 6;
  }
  catch (const ElementInversion& e)
  {
    message = e.what();
    return 7;
  }
  catch (const RunStopped& e)
  {
    message = e.what();
    return 8;
  }
  catch (const std::bad_alloc&)
  {
    message = "out of memory";
    return 1;
  }
  catch (const std::exception& e)
  {
    // HDF5 writers report only "failed to write"; the reason (e.g. "No
    // space left on device") is on HDF5's error stack.
    const std::string reason = checkpoint::hdf5_error_stack();
    const std::string disk = full_output_folder_note();
    message = e.what() + (reason.empty() ? "" : " (HDF5: " + reason + ")") +
              (disk.empty() ? "" : ": " + disk);
    return 1;
  }
  catch (...)
  {
    message = "unknown failure";
    return 1;
  }
}
} // namespace anxfsi::app
