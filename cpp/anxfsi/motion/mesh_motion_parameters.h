// Settings of the ALE mesh-motion solver and the case file's [mesh_motion]
// section that sets them, with the range checks that reject bad input
// before any assembly.
#pragma once

#include <string>

namespace anxfsi::config
{
class TableReader;
}

namespace anxfsi::motion
{
/// Settings of one MeshMotion solver. SI units.
struct MeshMotionParameters
{
  /// eps in gamma = 1 / (d + eps)^2 [m], d the distance to Γ_FSI. Case key
  /// mesh_motion.distance_regularisation. Keeps gamma finite on Γ_FSI
  /// while cells of the boundary layer (first layer ~1e-5 m on the paper
  /// mesh) still feel most of the stiffening.
  double distance_regularisation = 1e-5;
  /// false: gamma = 1 (plain harmonic extension, reproduces any linear
  /// displacement exactly; used by the exactness tests).
  bool distance_weighting = true;
  /// update_geometry() refuses a geometry where some cell's signed volume,
  /// relative to its reference volume, is below this. Values in (0, 1).
  double min_volume_ratio = 0.05;
  /// PETSc options prefix of the Krylov solver. Defaults: CG + hypre
  /// BoomerAMG, rtol 1e-10, previous solution as initial guess; any option
  /// given for the prefix overrides them, e.g. "-mesh_motion_ksp_rtol 1e-12"
  /// or "-mesh_motion_pc_type gamg".
  std::string petsc_prefix = "mesh_motion_";
  /// Print one line per solve (iterations, time, volume ratio) on rank 0.
  bool monitor = true;

  /// The keys of a case file's [mesh_motion] section (only
  /// distance_regularisation) with the defaults above, validated; finishing
  /// the section is the caller's.
  static MeshMotionParameters read(config::TableReader& mesh_motion);

  /// @throws ParameterError ("[mesh_motion] KEY: ...") naming the parameter
  /// if a value is out of range
  void validate() const;
};
} // namespace anxfsi::motion
