// The wall and line-probe quantities of interest of an aneurysm run (spec
// §7), shared by the rigid and the coupled time loops so that both write
// the same files: wall.xdmf (WSS snapshots, the systolic WSS, TAWSS and
// OSI) and probe_t<time>.csv (velocity along a line).
#pragma once

#include "anxfsi/fluid/navier_stokes.h"
#include "anxfsi/fluid/wall_shear_stress_statistics.h"
#include "anxfsi/output/field_series.h"
#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace anxfsi::fluid
{
/// Which QoIs a run records, and when. Times in s, lengths in m.
struct FlowQoiSettings
{
  double qoi_begin = 1.0; ///< TAWSS/OSI window start [s] (second cycle)
  double qoi_end = 1.8;   ///< TAWSS/OSI window end [s]
  double systole = 1.08;  ///< time of the systolic WSS snapshot [s]
  /// Times [s] at which the line probe is written (the step nearest each).
  std::vector<double> probe_times = {1.08};
  /// Line probe end points [m] (default: the y axis x = z = 0 through the
  /// R geometry's tube and bulge, 0 to 9.4 mm).
  std::array<double, 3> probe_start = {0.0, 0.0, 0.0};
  std::array<double, 3> probe_end = {0.0, 9.4e-3, 0.0};
  int probe_points = 189; ///< points along the probe line
  bool write_wss = true;  ///< WSS snapshots, systolic WSS, TAWSS and OSI
  /// WSS at every field output (output.fields has "wss"); without it
  /// wall.xdmf holds only the systolic WSS, TAWSS and OSI.
  bool wss_snapshots = true;
  /// The aneurysm region, the field `aneurysm` on the fluid mesh
  /// (app::aneurysm_marker; null: the mesh has none): written once into
  /// wall.xdmf and the run's fluid.xdmf (output::FieldSeries markers).
  std::shared_ptr<const dolfinx::fem::Function<double>> aneurysm_region;

  /// @throws std::runtime_error naming the first invalid setting
  void validate() const;
};

/// Records the QoIs of a NavierStokes solution after each accepted step.
/// Everything is evaluated on the mesh as it currently is (the deformed
/// geometry in an ALE run: WSS with the fluid's viscosity model on the
/// current wall, probe points located in the current cells) and written on
/// the mesh as it was at construction (the reference configuration), so a
/// coupled run and its rigid twin on the same mesh compare node by node.
class FlowQoiRecorder
{
public:
  /// Opens wall.xdmf in `folder` if settings.write_wss (collective); a
  /// restarted run continues it after time `resume_after`.
  FlowQoiRecorder(const NavierStokes& fluid, const FlowQoiSettings& settings,
                  const std::filesystem::path& folder,
                  std::optional<double> resume_after = std::nullopt);

  /// After the step (t - dt, t] (collective): accumulate WSS in the
  /// window, write the systolic snapshot and, if `snapshot`, a WSS
  /// snapshot; write the line probe at the probe times.
  void record(double t, double dt, bool snapshot);

  /// Write TAWSS and OSI if anything was accumulated (collective).
  void finish();

  /// The TAWSS/OSI sums under `prefix` (collective; nothing without WSS).
  void write_checkpoint(checkpoint::Writer& out,
                        const std::string& prefix) const;
  void read_checkpoint(const checkpoint::Reader& in, const std::string& prefix);

private:
  void write_probe(double t) const;

  const NavierStokes& _fluid;
  FlowQoiSettings _settings;
  std::filesystem::path _folder;
  std::shared_ptr<NavierStokes::Function> _wss, _wss_systole;
  std::unique_ptr<WallShearStressStatistics> _statistics;
  std::unique_ptr<output::FieldSeries> _wall;
};
} // namespace anxfsi::fluid
