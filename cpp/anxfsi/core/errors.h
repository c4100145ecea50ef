// Exception types that tell the user's mistakes from the program's failures
// and name the kind of numerical breakdown: the command line maps each to
// its exit code (docs/exit-codes.md), anything else to 1.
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

/// A field or a residual became NaN or Inf (exit code 6). The message
/// names the solver, the field and the time.
class NotFinite : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// An element inverted or would invert: the solid's det F <= 0, or the
/// moved fluid mesh below its allowed volume ratio (exit code 7).
class ElementInversion : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};
} // namespace anxfsi
