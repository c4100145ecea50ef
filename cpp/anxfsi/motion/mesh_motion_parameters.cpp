// The [mesh_motion] section of a case file and the range checks of the
// mesh-motion settings.
#include "anxfsi/motion/mesh_motion_parameters.h"
#include "anxfsi/core/parameter_error.h"
#include "anxfsi/core/table_reader.h"

namespace anxfsi::motion
{
MeshMotionParameters MeshMotionParameters::read(config::TableReader& r)
{
  MeshMotionParameters p;
  p.distance_regularisation =
      r.number("distance_regularisation", p.distance_regularisation);
  r.check(p);
  return p;
}

void MeshMotionParameters::validate() const
{
  const ParameterChecks check("mesh_motion");
  check.positive("distance_regularisation", distance_regularisation);
  check.in_open("min_volume_ratio", min_volume_ratio, 0, 1);
  check.require(
      !petsc_prefix.empty() && petsc_prefix.back() == '_', "petsc_prefix",
      "must be non-empty and end with '_' (got \"" + petsc_prefix + "\")");
}
} // namespace anxfsi::motion
