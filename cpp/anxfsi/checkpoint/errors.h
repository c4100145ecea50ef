// The one error a checkpoint raises: a file that is missing, truncated,
// corrupt, or written for another case or mesh. It is bad input (exit code 2)
// when it comes from --restart; the message names the file and the cause.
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
} // namespace anxfsi::checkpoint
