// The exit code of each kind of failure (docs/exit-codes.md), in one place
// for the command line and for a run that must end the job from one rank.
#pragma once

#include <exception>
#include <string>

namespace anxfsi::app
{
/// The exit code of `failure`: 2 bad input, 3 capability not built, 4
/// coupling not converged, 5 coupling residual not finite, 6 field not
/// finite, 7 inverted element, 8 stopped by a signal, 1 anything else.
/// `message` gets the text for the user (for a failed write with HDF5's
/// reason and a full disk named).
int exit_code(std::exception_ptr failure, std::string& message);
} // namespace anxfsi::app
