// The errors a checkpoint raises: a file that is missing, truncated,
// corrupt, or written for another case or mesh. It is bad input (exit code 2)
// when it comes from --restart; the message names the file and the cause.
// Writing one that fails is the run's failure (CheckpointWriteError).
#pragma once

#include "anxfsi/core/errors.h"

namespace anxfsi::checkpoint
{
/// A checkpoint cannot be written, read or matched to the run.
class CheckpointError : public InputError
{
public:
  using InputError::InputError;
};

/// A checkpoint could not be written (a full disk, an I/O error): the run
/// failed, not its input (exit code 1). The message names the file.
class CheckpointWriteError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};
} // namespace anxfsi::checkpoint
