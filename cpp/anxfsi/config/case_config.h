// The one configuration model: a case file (TOML) parsed into typed,
// validated sections. The solvers' sections ([fluid], [solid], [coupling],
// [mesh_motion]) are the solvers' own parameter types, which read and check
// their keys themselves; the rest (mesh, physics, boundaries, time, output,
// checkpoints, QoIs) is read here. Physical values are SI; generator
// geometry is in the mesh's length unit (mm by default).
// docs/case-files.md lists every key.
#pragma once

#include "anxfsi/core/table_reader.h"
#include "anxfsi/coupling/coupling_parameters.h"
#include "anxfsi/fluid/fluid_parameters.h"
#include "anxfsi/fluid/inflow_waveform.h"
#include "anxfsi/fluid/outlet_law.h"
#include "anxfsi/motion/mesh_motion_parameters.h"
#include "anxfsi/solid/solid_parameters.h"
#include "anxfsi/solid/solid_run.h"
#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace anxfsi::config
{
/// [mesh]: a generated member of the benchmark family or a user file.
struct MeshSection
{
  std::string family = "aneurysm"; ///< "aneurysm", "tube" or "file"
  std::string level = "coarse";    ///< generator level (family-specific)
  std::filesystem::path file;      ///< family "file": a .msh or a .xdmf
  std::string length_unit = "mm";  ///< "m", "cm" or "mm"
  double length_scale = 1e-3;      ///< metres per length unit
  /// Generator geometry overrides ([mesh.geometry]), in the length unit.
  std::map<std::string, double> geometry;
  /// Generator size overrides ([mesh.sizes]): core_size, bl_first_layer,
  /// bl_total, bl_growth (the last without unit), solid_layers.
  std::map<std::string, double> sizes;
  /// Dome substituted for the sphere: "" (sphere), a synthetic dome name
  /// ("ellipsoid", "tilted", "bleb") or the path of a closed STL surface.
  std::string dome;
  /// Aneurysm family: how the wall is split into artery and aneurysm,
  /// "conforming" (a curve on the lumen, the default with the sphere) or
  /// "centroid" (per cell; the only rule for domes). Empty for the others.
  std::string weak_region;
  /// Where generated meshes are cached ("" = $ANXFSI_MESH_CACHE or
  /// ~/.cache/anxfsi/meshes).
  std::filesystem::path cache_dir;
  /// Family "surface" ([mesh.surface]; lengths in the length unit): a
  /// segmented vessel surface in `file` (.stl or .vtp, optionally .gz).
  struct Surface
  {
    std::optional<std::array<double, 3>> inlet_near; ///< else the largest
    double flow_extension = 1.0;        ///< straight extension, opening radii
    bool boundary_layer = true;         ///< fluid boundary layer (docs)
    double wall_thickness = 0;          ///< 0: fluid only
    double wall_thickness_aneurysm = 0; ///< > 0: on the aneurysm
    double wall_thickness_radius_fraction = 0; ///< > 0: artery, x radius
    int wall_layers = 2;
    std::optional<std::array<double, 3>> aneurysm_centre;
    double aneurysm_radius = 0;       ///< with aneurysm_centre
    bool aneurysm_auto = false;       ///< aneurysm = "auto": found, no ball
    double aneurysm_ratio = 1.5;      ///< seed: sphere / vessel radius
    double aneurysm_grow_ratio = 1.2; ///< grown through
  } surface;
};

/// [physics]: which blocks are built. A rigid case builds only the fluid.
struct PhysicsSection
{
  bool fluid = true;
  bool solid = false;
  bool mesh_motion = false;
  bool coupling = false;
};

/// A flow-rate waveform Q(t) [m3/s].
struct Waveform
{
  std::string kind = "ica_fourier"; ///< "ica_fourier", "csv" or "constant"
  std::filesystem::path csv;        ///< kind "csv": columns t [s], Q [m3/s]
  double flow_rate = 0;             ///< kind "constant" [m3/s]
  /// Kind "ica_fourier": the inflow's own parameters, with their defaults
  /// (the ICA shape of the spec): keys q_min, q_max, period, peak_time
  /// (t_peak), cos_coefficients, sin_coefficients. Key ramp_time (`ramp`,
  /// s, linear ramp from 0) is also the ramp of kind "constant".
  fluid::InflowWaveform::Fourier fourier;
};

/// [boundary.<facet tag name>]
struct BoundaryCondition
{
  std::string tag;        ///< facet tag name ("outlet_2", tags::facet_tag)
  std::int32_t tag_value; ///< its number (tags::Facet, tags::outlet_tag)
  /// Fluid: "parabolic_inflow", "pressure", "resistance", "windkessel",
  /// "no_slip", "fsi".
  /// Solid: "clamped", "traction_free", "pressure", "fsi".
  std::string type;
  Waveform waveform; ///< parabolic_inflow
  /// parabolic_inflow: key `profile`, "parabola" or "poisson".
  fluid::InletProfile inlet_profile = fluid::InletProfile::parabola;
  /// An outlet (types resistance, windkessel, pressure): the fluid's law
  /// as [boundary.outlet] or [boundary.outlet_k] gives it.
  fluid::OutletLaw outlet_law;
  bool resistance_given = false; ///< the section gives `resistance`
  /// pressure (inlet and fsi): Pa, and (inlet) until end_time s (< 0: for
  /// all time).
  double pressure = 0;
  double pressure_end_time = -1;
  std::string where; ///< file:line of the section
};

/// [outlet_split]: the resistances of the "resistance" outlets from one
/// total, shared by Murray's rule (run_case: the outlet areas are the
/// mesh's): R_k = R_total sum_j r_j^m / r_k^m, r_k = sqrt(A_k / pi), so
/// the outlets in parallel have R_total and all share one pressure.
struct OutletSplit
{
  bool enabled = false;
  double total_resistance = 0; ///< R_total [Pa s/m^3]
  double exponent = 3.0;       ///< m: 3 Murray's law, 2 area-proportional
};

/// [time]
struct TimeSection
{
  double dt = 5e-3;   ///< s
  double t_end = 1.8; ///< s
};

/// [output]
struct OutputSection
{
  std::filesystem::path directory; ///< "" = results/<case name>
  int interval = 1;                ///< steps between field outputs
  std::vector<std::string> fields{"velocity", "pressure"};
};

/// [checkpoint]: state files a run can be continued from.
struct CheckpointSection
{
  int interval = 0; ///< steps between checkpoints (and the last); 0: none
  int keep = 2;     ///< newest checkpoints kept
};
/// [[qoi.line_probe]]: field values along a segment at given times.
struct LineProbe
{
  std::string name;
  std::array<double, 3> start{}; ///< m
  std::array<double, 3> end{};   ///< m
  int points = 101;
  std::vector<double> times; ///< s
};

/// [[qoi.point_probe]]: a point's displacement/velocity at every step.
struct PointProbe
{
  std::string name;
  std::array<double, 3> x{}; ///< m
};

/// [qoi]: computed only when asked.
struct QoiSection
{
  bool wss = false;       ///< wall shear stress field
  bool tawss_osi = false; ///< time averages over `window`
  std::array<double, 2> window{1.0, 1.8};
  std::vector<double> snapshot_times{1.08}; ///< WSS snapshots (systole)
  bool time_series = true;                  ///< t, Q_in, Q_out, P_out, ... CSV
  bool sac_volume = false;
  bool wall_displacement = false;
  std::vector<LineProbe> line_probes;
  std::vector<PointProbe> point_probes;
};

/// A whole case.
struct Case
{
  std::filesystem::path file; ///< the case file ("" for a string)
  std::string name;
  std::string description;
  MeshSection mesh;
  PhysicsSection physics;
  fluid::FluidParameters fluid;        ///< [fluid]
  solid::SolidParameters solid;        ///< [solid]: material and time scheme
  solid::SolidAnalysis solid_analysis; ///< [solid]: analysis, load_steps
  std::vector<BoundaryCondition> boundaries;
  OutletSplit outlet_split; ///< [outlet_split]
  TimeSection time;
  coupling::CouplingParameters coupling;    ///< [coupling]
  motion::MeshMotionParameters mesh_motion; ///< [mesh_motion]
  OutputSection output;
  CheckpointSection checkpoint;
  QoiSection qoi;
  /// [petsc.<prefix>] options, e.g. petsc.fluid_.ksp_type = "gmres".
  std::map<std::string, std::map<std::string, std::string>> petsc;
  /// Every value used, defaults included, as TOML (written to the output).
  toml::table effective;
  /// The full name of every key the reader knows in this case, set or not
  /// ("fluid.bdf_order", "qoi.point_probe[].x"); which keys there are
  /// depends on the case (boundary types, waveform kinds, mesh family).
  std::set<std::string> keys;

  /// The boundary condition of a facet tag, or nullptr ("outlet" and
  /// "outlet_1" are the same tag).
  const BoundaryCondition* boundary(const std::string& tag) const;
  /// The outlets' conditions, outlet_1 first (one without outlets).
  std::vector<const BoundaryCondition*> outlets() const;
};

/// Parse and validate a case file. `overrides` are "section.key=value"
/// strings (value in TOML syntax; bare words are strings) applied first.
/// @throws ConfigError naming the file, line and key
Case parse_case(const std::filesystem::path& file,
                const std::vector<std::string>& overrides = {});

/// Same, from text (`name` stands for the file in messages).
Case parse_case_text(const std::string& text, const std::string& name,
                     const std::vector<std::string>& overrides = {},
                     const std::filesystem::path& base_dir = ".");

/// Check the case against the tags a mesh actually has.
/// @throws ConfigError naming the boundary or material whose tag is missing
void check_tags(const Case& c, const std::vector<std::int32_t>& cell_tags,
                const std::vector<std::int32_t>& fluid_facet_tags,
                const std::vector<std::int32_t>& solid_facet_tags);

/// The effective configuration as TOML text.
std::string to_toml(const Case& c);
/// What a checkpoint of this case belongs to: the effective configuration
/// of everything that defines the solution (mesh, physics, fluid, solid,
/// boundaries, time step, mesh motion) as TOML text, without what a
/// restarted run may change (end time, output, QoIs, coupling method and
/// tolerances, PETSc options, checkpoint settings, names).
std::string restart_identity(const Case& c);
} // namespace anxfsi::config
