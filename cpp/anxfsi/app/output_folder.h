// The output folder of a run, checked before any mesh is loaded or solve
// starts: a run that cannot write its results should fail in a second, not
// after hours.
#pragma once

#include <filesystem>
#include <mpi.h>
#include <string>

namespace anxfsi::app
{
/// Refuse an output folder path that names a file or lies under one,
/// without creating anything (for --dry-run). Local.
/// @throws InputError naming the path
void check_output_path(const std::filesystem::path& folder);

/// Create the output folder (rank 0) and prove it writable by creating,
/// writing and removing a probe file; refuse a full file system. Collective:
/// every rank throws the same InputError, naming the path and the reason.
void prepare_output_folder(MPI_Comm comm, const std::filesystem::path& folder);

/// If the file system of the folder last prepared by prepare_output_folder
/// in this process is full: a sentence saying so (for the message of a run
/// whose writer failed), else "". Local.
std::string full_output_folder_note();

/// Write a small text file from rank 0 (the effective configuration).
/// Collective: every rank throws the same InputError if it fails.
void write_text_file(MPI_Comm comm, const std::filesystem::path& file,
                     const std::string& text);
} // namespace anxfsi::app
