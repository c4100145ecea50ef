// Exception types that tell the user's mistakes from the program's failures:
// the command line maps InputError to exit code 2, anything else to 1.
#pragma once

#include <stdexcept>

namespace anxfsi
{
/// Bad input: a malformed or inconsistent case file, a missing or corrupt
/// mesh file, a tag the mesh lacks. The message names the file and cause.
class InputError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};
} // namespace anxfsi
