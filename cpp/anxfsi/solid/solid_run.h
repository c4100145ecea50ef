// Solid-only runs of the wall solver (quasi-static pressure ramps or
// dynamics under a follower pressure), as `anxfsi run` drives them.
#pragma once

#include "anxfsi/core/tagged_mesh.h"
#include "anxfsi/run/run_loop.h"
#include "anxfsi/solid/solid_parameters.h"
#include <filesystem>
#include <string>
#include <vector>

namespace anxfsi::solid
{
/// How a solid-only run loads the wall: the case keys solid.analysis and
/// solid.load_steps, with these defaults (a coupled run is dynamic).
struct SolidAnalysis
{
  std::string analysis = "dynamic"; ///< or "quasi_static"
  int load_steps = 10;              ///< quasi-static: equal pressure increments

  /// `analysis` and `load_steps` of a case file's [solid] section,
  /// validated (the rest of it is SolidParameters::read's; finishing it is
  /// the caller's).
  static SolidAnalysis read(config::TableReader& solid);

  /// @throws ParameterError ("[solid] KEY: ...") for an invalid value
  void validate() const;
};

/// What a solid-only run does. SI units.
struct SolidRunSettings : SolidAnalysis
{
  SolidParameters solid;    ///< material and solver
  double dt = 1e-4;         ///< dynamic: time step [s]
  double t_end = 1e-2;      ///< dynamic: end time [s]
  double pressure = 5332.9; ///< lumen pressure on Γ_FSI [Pa] (40 mmHg)
  /// Dynamic: the pressure rises linearly to `pressure` over this time
  /// [s]; 0 applies it at once.
  double pressure_ramp_time = 0;
  /// Axes (0, 1, 2) of symmetry planes through the origin (sector meshes).
  std::vector<int> symmetry_planes;
  std::filesystem::path output_directory = "results/solid";
  int output_interval = 1;        ///< steps between XDMF outputs (0: none)
  bool write_displacement = true; ///< into displacement.xdmf
  bool write_velocity = true;     ///< the wall velocity, beside it

  /// Throws std::runtime_error naming the setting if one is out of range
  /// (and validates `solid` and the analysis).
  void validate() const;
};

/// One line of a run's history (also written to history.csv).
struct SolidRunRecord
{
  int step = 0;
  double time = 0;     ///< s (dynamic) or load factor (quasi-static)
  double pressure = 0; ///< Pa applied
  int newton_iterations = 0;
  double max_displacement = 0; ///< m
  double lumen_volume = 0;     ///< m^3 enclosed by Γ_FSI (see WallQuantities)
  double seconds = 0;          ///< wall-clock time of the solve
  /// m^3 enclosed by the aneurysm's Γ_FSI patch closed across the neck
  /// (DomeVolume; 0 without an aneurysm wall)
  double dome_volume = 0;
};

/// A solid-only run: builds the solver, applies the pressure programme,
/// writes displacement.xdmf (the displacement and velocity asked for) and
/// history.csv in the output directory.
class SolidRun
{
public:
  /// @param[in] flags verbose sets the solver's Newton monitor
  /// (settings.solid.newton_monitor); a restart is refused
  /// @throws std::runtime_error on invalid settings or a restart
  SolidRun(const TaggedMesh& mesh, const SolidRunSettings& settings,
           const RunFlags& flags = {});

  /// Run to the end (RunLoop); returns the history (identical on all
  /// ranks).
  std::vector<SolidRunRecord> run();

private:
  TaggedMesh _mesh;
  SolidRunSettings _settings;
  RunFlags _flags;
};
} // namespace anxfsi::solid
