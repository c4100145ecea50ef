// From the case model to each solver's own parameter struct: the only place
// that knows both, so the solvers stay independent of the case format.
#pragma once

#include "anxfsi/config/case_config.h"
#include "anxfsi/fluid/fluid_parameters.h"
#include "anxfsi/fluid/rigid_flow_run.h"
#include <functional>

namespace anxfsi::app
{
/// Fluid physics and numerics of a case (outlet law from [boundary.outlet]).
fluid::FluidParameters fluid_parameters(const config::Case& c);

/// The inflow Q(t) [m^3/s] of a "parabolic_inflow" boundary.
/// @throws InputError naming the waveform file if it cannot be read
std::function<double(double)> inflow_rate(const config::BoundaryCondition& bc);

/// Time loop, outputs and QoIs of a rigid run.
fluid::FluidRunSettings rigid_run_settings(const config::Case& c);
} // namespace anxfsi::app
