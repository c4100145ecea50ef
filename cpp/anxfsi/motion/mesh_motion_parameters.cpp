// Range checks of the mesh-motion settings.
#include "anxfsi/motion/mesh_motion_parameters.h"
#include <cmath>
#include <stdexcept>

namespace anxfsi::motion
{
void MeshMotionParameters::validate() const
{
  if (!(distance_regularisation > 0) || !std::isfinite(distance_regularisation))
    throw std::runtime_error("mesh_motion.distance_regularisation must be a "
                             "positive length in m (got " +
                             std::to_string(distance_regularisation) + ")");
  if (!(min_volume_ratio > 0 && min_volume_ratio < 1))
    throw std::runtime_error("mesh_motion.min_volume_ratio must lie in (0, 1) "
                             "(got " +
                             std::to_string(min_volume_ratio) + ")");
  if (petsc_prefix.empty() || petsc_prefix.back() != '_')
    throw std::runtime_error("mesh_motion.petsc_prefix must be non-empty and "
                             "end with '_' (got \"" +
                             petsc_prefix + "\")");
}
} // namespace anxfsi::motion
