// From the case model to what each solver is given: the solvers' own
// parameter types as the case read them ([fluid], [solid], [coupling],
// [mesh_motion] parse and check themselves), completed with the settings
// that are not case keys but follow from other sections or from the kind
// of run (outlet law, clamps, the Newton settings of coupled runs), and
// the run settings of each kind of run.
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
/// [fluid] of a case, the outlet laws of [boundary.outlet] (or
/// [boundary.outlet_1], outlet_2, ...) and, coupled, the chord Newton of
/// sub-iterations.
fluid::FluidParameters fluid_parameters(const config::Case& c);

/// The same on the loaded fluid mesh: with [outlet_split] the
/// "resistance" outlets' resistances from its outlet areas (printed on
/// rank 0; collective).
fluid::FluidParameters fluid_parameters(const config::Case& c,
                                        const TaggedMesh& fluid_mesh);

/// The inflow Q(t) [m^3/s] of a "parabolic_inflow" boundary.
/// @throws InputError naming the waveform file if it cannot be read
std::function<double(double)> inflow_rate(const config::BoundaryCondition& bc);

/// Time loop, outputs and QoIs of a rigid run.
/// [checkpoint]: interval, kept files, folder <output>/checkpoints and the
/// case's restart identity (the restart file is the caller's).
checkpoint::Schedule checkpoint_schedule(const config::Case& c);
fluid::FluidRunSettings rigid_run_settings(const config::Case& c);

/// [solid] of a case, the clamped facets and, coupled, modified Newton.
solid::SolidParameters solid_parameters(const config::Case& c);

/// A solid-only run (load on Γ_FSI from [boundary.fsi]).
solid::SolidRunSettings solid_run_settings(const config::Case& c);

motion::MeshMotionParameters mesh_motion_parameters(const config::Case& c);
coupling::CouplingParameters coupling_parameters(const config::Case& c);

/// Time loop, inflow and outputs of a coupled run.
fsi::FsiSettings fsi_settings(const config::Case& c);
} // namespace anxfsi::app
