// From the case model to each solver's own parameter struct: the only place
// that knows both, so the solvers stay independent of the case format.
#pragma once

#include "anxfsi/config/case_config.h"
#include "anxfsi/coupling/coupling_parameters.h"
#include "anxfsi/fluid/fluid_parameters.h"
#include "anxfsi/fluid/rigid_flow_run.h"
#include "anxfsi/fsi/fsi_run.h"
#include "anxfsi/motion/mesh_motion_parameters.h"
#include "anxfsi/solid/solid_parameters.h"
#include "anxfsi/solid/solid_run.h"
#include <functional>

namespace anxfsi::app
{
/// Fluid physics and numerics of a case (outlet law from [boundary.outlet]).
fluid::FluidParameters fluid_parameters(const config::Case& c);

/// The inflow Q(t) [m^3/s] of a "parabolic_inflow" boundary.
/// @throws InputError naming the waveform file if it cannot be read
std::function<double(double)> inflow_rate(const config::BoundaryCondition& bc);

/// Time loop, outputs and QoIs of a rigid run.
/// [checkpoint]: interval, kept files, folder <output>/checkpoints and the
/// case's restart identity (the restart file is the caller's).
checkpoint::Schedule checkpoint_schedule(const config::Case& c);
fluid::FluidRunSettings rigid_run_settings(const config::Case& c);

/// Wall material, time scheme and clamped facets of a case.
solid::SolidParameters solid_parameters(const config::Case& c);

/// A solid-only run (load on Γ_FSI from [boundary.fsi]).
solid::SolidRunSettings solid_run_settings(const config::Case& c);

motion::MeshMotionParameters mesh_motion_parameters(const config::Case& c);
coupling::CouplingParameters coupling_parameters(const config::Case& c);

/// Time loop, inflow and outputs of a coupled run.
fsi::FsiSettings fsi_settings(const config::Case& c);
} // namespace anxfsi::app
