// Checks of the output folder before a run.
#include "anxfsi/app/output_folder.h"
#include "anxfsi/core/errors.h"
#include "anxfsi/core/mpi.h"
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <string>
#include <sys/statvfs.h>
#include <unistd.h>

namespace anxfsi::app
{
namespace fs = std::filesystem;

void check_output_path(const fs::path& folder)
{
  if (folder.empty())
    throw InputError("the output folder is empty (output.directory or -o)");
  std::error_code error;
  const fs::path absolute = fs::absolute(folder, error);
  // The deepest part of the path that exists must be a folder.
  for (fs::path p = absolute; !p.empty(); p = p.parent_path())
  {
    const fs::file_status s = fs::status(p, error);
    if (s.type() == fs::file_type::not_found)
    {
      if (p == p.parent_path())
        break;
      continue;
    }
    if (s.type() != fs::file_type::directory)
      throw InputError("output folder " + folder.string() + ": " +
                       (p == absolute ? std::string("exists and is not a "
                                                    "folder")
                                      : p.string() + " is not a folder"));
    break;
  }
}

namespace
{
/// Run `step` on rank 0; every rank throws InputError if it failed there.
template <typename F>
void on_root(MPI_Comm comm, F step)
{
  const std::string error = failure_on_root(comm, step);
  if (!error.empty())
    throw InputError(error);
}
} // namespace

namespace
{
/// The folder of the run in this process, for full_output_folder_note().
fs::path& prepared_folder()
{
  static fs::path folder;
  return folder;
}

bool file_system_full(const fs::path& folder)
{
  struct statvfs space;
  return ::statvfs(folder.c_str(), &space) == 0 && space.f_bavail == 0;
}
} // namespace

std::string full_output_folder_note()
{
  const fs::path& folder = prepared_folder();
  if (folder.empty() || !file_system_full(folder))
    return "";
  return "the file system of output folder " + folder.string() + " is full";
}

void prepare_output_folder(MPI_Comm comm, const fs::path& folder)
{
  prepared_folder() = folder;
  on_root(comm,
          [&]
          {
            check_output_path(folder);
            std::error_code ec;
            fs::create_directories(folder, ec);
            if (ec)
              throw InputError("cannot create output folder " +
                               folder.string() + " (" + ec.message() + ")");
            const fs::path probe =
                folder / (".anxfsi-write-test." + std::to_string(::getpid()));
            const int fd =
                ::open(probe.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
            const bool written = fd >= 0 && ::write(fd, "x", 1) == 1;
            const std::string reason = std::strerror(errno);
            if (fd >= 0)
            {
              ::close(fd);
              ::unlink(probe.c_str());
            }
            if (!written)
              throw InputError("cannot write into output folder " +
                               folder.string() + " (" + reason + ")");
            struct statvfs space;
            if (::statvfs(folder.c_str(), &space) == 0 && space.f_bavail == 0)
              throw InputError("output folder " + folder.string() +
                               ": no space left on its file system");
          });
}

void write_text_file(MPI_Comm comm, const fs::path& file,
                     const std::string& text)
{
  on_root(comm,
          [&]
          {
            std::ofstream out(file);
            out << text;
            out.close();
            if (!out)
              throw InputError("cannot write " + file.string() +
                               " (disk full?)");
          });
}
} // namespace anxfsi::app
