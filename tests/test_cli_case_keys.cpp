// Every case key has a value the solvers refuse, and `anxfsi run CASE
// --dry-run --set KEY=BAD` refuses it: exit code 2 and "--set KEY=BAD: KEY:"
// in the message (issue #17). The keys are those the case reader declares
// (config::Case::keys) for a few base cases that together take every branch
// of the reader (coupled tube and aneurysm, rigid, solid-only, the waveform
// kinds, a mesh file). A declared key without a bad value below fails the
// test: a new key needs one. A value written in a file is reported at its
// FILE:LINE:COL, also through [case] extends.
// ctest-libs: anxfsi_config
// ctest-processors: 2
// ctest-timeout: 600
#include "anxfsi/config/case_config.h"
#include "test_subprocess.h"
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <iostream>
#include <map>

namespace
{
using namespace anxfsi;
namespace fs = std::filesystem;

const fs::path source_dir = ANXFSI_SOURCE_DIR;
const fs::path cases = source_dir / "cases";
const fs::path work = fs::path(ANXFSI_BINARY_DIR) / "tests" / "case_keys";
const fs::path cli = fs::path(ANXFSI_BINARY_DIR) / "bin" / "anxfsi";
constexpr double time_limit = 120; // s per dry run (the machine may be busy)

/// A case and the overrides that select a branch of the reader.
struct Base
{
  fs::path file;
  std::vector<std::string> sets;
};

fs::path inflow_csv() { return work / "inflow.csv"; }

const std::map<std::string, Base>& bases()
{
  static const std::map<std::string, Base> b{
      {"tube", {cases / "pressure_wave_C.toml", {}}},
      {"aneurysm", {cases / "R2.toml", {}}},
      {"rigid", {cases / "R2_rigid.toml", {}}},
      {"wall", {cases / "R2_wall_inflation.toml", {}}},
      {"csv",
       {cases / "R2_rigid.toml",
        {"boundary.inlet.waveform={kind=\"csv\",file=\"" +
         inflow_csv().string() + "\"}"}}},
      {"windkessel",
       {cases / "R2_rigid.toml",
        {"boundary.outlet={type=\"windkessel\",proximal_resistance=1e8,"
         "capacitance=2.5e-11,distal_resistance=2e9}"}}},
      {"constant",
       {cases / "R2_rigid.toml",
        {"boundary.inlet.waveform={kind=\"constant\",flow_rate=2e-6}"}}},
      {"file",
       {cases / "R2_rigid.toml",
        {"mesh={family=\"file\",file=\"" +
         (source_dir / "tests" / "data" / "garbage.msh").string() + "\"}"}}},
  };
  return b;
}

/// A key, the base case it is declared in and an override with a value the
/// solvers refuse. The override sets the key itself, except for keys of
/// arrays of tables ("qoi.point_probe[].x"), which set the whole array.
struct Bad
{
  std::string key;
  std::string base;
  std::string set;
};

const std::vector<Bad>& bad_values()
{
  const std::string waveform = "boundary.inlet.waveform.";
  static const std::vector<Bad> v{
      // [case]: any text, but a text
      {"case.name", "rigid", "case.name=1"},
      {"case.description", "rigid", "case.description=[]"},
      // [mesh]
      {"mesh.family", "rigid", "mesh.family=sphere"},
      {"mesh.level", "rigid", "mesh.level=huge"},
      {"mesh.level", "tube", "mesh.level=coarse"},
      {"mesh.file", "file", "mesh.file=nope.msh"},
      {"mesh.length_unit", "rigid", "mesh.length_unit=km"},
      {"mesh.dome", "rigid", "mesh.dome=blob"},
      {"mesh.weak_region", "rigid", "mesh.weak_region=jagged"},
      {"mesh.cache_dir", "rigid", "mesh.cache_dir=1"},
      {"mesh.geometry.torus_radius", "rigid", "mesh.geometry.torus_radius=0"},
      {"mesh.geometry.lumen_radius", "rigid",
       "mesh.geometry.lumen_radius=-1.4"},
      {"mesh.geometry.wall_thickness", "rigid",
       "mesh.geometry.wall_thickness=0"},
      {"mesh.geometry.sphere_radius", "rigid",
       "mesh.geometry.sphere_radius=nan"},
      {"mesh.geometry.sphere_height", "rigid",
       "mesh.geometry.sphere_height=-7"},
      {"mesh.geometry.neck_fillet", "rigid", "mesh.geometry.neck_fillet=0"},
      {"mesh.geometry.aneurysm_wall_distance", "rigid",
       "mesh.geometry.aneurysm_wall_distance=0"},
      {"mesh.geometry.sac_distance", "rigid", "mesh.geometry.sac_distance=0"},
      {"mesh.geometry.weak_region_distance", "rigid",
       "mesh.geometry.weak_region_distance=1.0"},
      {"mesh.geometry.radius", "tube", "mesh.geometry.radius=0"},
      {"mesh.geometry.length", "tube", "mesh.geometry.length=-50"},
      {"mesh.geometry.wall_thickness", "tube",
       "mesh.geometry.wall_thickness=-1"},
      {"mesh.sizes.core_size", "rigid", "mesh.sizes.core_size=0"},
      {"mesh.sizes.bl_first_layer", "rigid", "mesh.sizes.bl_first_layer=-1"},
      {"mesh.sizes.bl_total", "rigid", "mesh.sizes.bl_total=0"},
      {"mesh.sizes.bl_growth", "rigid", "mesh.sizes.bl_growth=0.5"},
      {"mesh.sizes.solid_layers", "rigid", "mesh.sizes.solid_layers=1.5"},
      {"mesh.sizes.sac_size", "rigid", "mesh.sizes.sac_size=0"},
      {"mesh.sizes.neck_size", "rigid", "mesh.sizes.neck_size=-0.1"},
      {"mesh.sizes.size_grading", "rigid", "mesh.sizes.size_grading=nan"},
      // [physics]
      {"physics.fluid", "rigid", "physics.fluid=false"},
      {"physics.solid", "rigid", "physics.solid=1"},
      {"physics.coupling", "aneurysm", "physics.coupling=false"},
      {"physics.mesh_motion", "aneurysm", "physics.mesh_motion=false"},
      // [fluid]: FluidParameters::read
      {"fluid.density", "rigid", "fluid.density=0"},
      {"fluid.viscosity_model", "rigid", "fluid.viscosity_model=bingham"},
      {"fluid.viscosity", "rigid", "fluid.viscosity=-1e-3"},
      {"fluid.carreau_yasuda.mu_0", "rigid", "fluid.carreau_yasuda.mu_0=0"},
      {"fluid.carreau_yasuda.mu_inf", "rigid",
       "fluid.carreau_yasuda.mu_inf=0.1"},
      {"fluid.carreau_yasuda.lambda", "rigid",
       "fluid.carreau_yasuda.lambda=-1"},
      {"fluid.carreau_yasuda.n", "rigid", "fluid.carreau_yasuda.n=0"},
      {"fluid.carreau_yasuda.a", "rigid", "fluid.carreau_yasuda.a=inf"},
      {"fluid.bdf_order", "rigid", "fluid.bdf_order=3"},
      {"fluid.bdf_order", "tube", "fluid.bdf_order=4294967297"},
      {"fluid.scheme", "rigid", "fluid.scheme=implicit"},
      {"fluid.schur_preconditioner", "rigid", "fluid.schur_preconditioner=lsc"},
      {"fluid.wss_recovery", "rigid", "fluid.wss_recovery=lumped"},
      {"fluid.velocity_degree", "rigid", "fluid.velocity_degree=3"},
      {"fluid.mass_balance_rtol", "rigid", "fluid.mass_balance_rtol=-1e-6"},
      // [solid]: SolidParameters::read, SolidAnalysis::read
      {"solid.density", "wall", "solid.density=0"},
      {"solid.poisson_ratio", "wall", "solid.poisson_ratio=0.5"},
      {"solid.material", "wall", "solid.material=fung"},
      {"solid.youngs_modulus.artery", "wall", "solid.youngs_modulus.artery=0"},
      {"solid.youngs_modulus.aneurysm", "aneurysm",
       "solid.youngs_modulus.aneurysm=-1e6"},
      {"solid.displacement_degree", "wall", "solid.displacement_degree=3"},
      {"solid.bdf_order", "tube", "solid.bdf_order=0"},
      {"solid.analysis", "wall", "solid.analysis=static"},
      {"solid.load_steps", "wall", "solid.load_steps=0"},
      // [boundary.TAG]
      {"boundary.inlet.type", "rigid", "boundary.inlet.type=no_slip"},
      {"boundary.inlet.type", "tube", "boundary.inlet.type=resistance"},
      {"boundary.outlet.type", "rigid", "boundary.outlet.type=no_slip"},
      {"boundary.fsi.type", "rigid", "boundary.fsi.type=fsi"},
      {"boundary.fsi.type", "aneurysm", "boundary.fsi.type=no_slip"},
      {"boundary.fsi.type", "wall", "boundary.fsi.type=no_slip"},
      {"boundary.exterior.type", "wall", "boundary.exterior.type=pressure"},
      {"boundary.clamp_inlet.type", "tube",
       "boundary.clamp_inlet.type=no_slip"},
      {"boundary.clamp_outlet.type", "aneurysm",
       "boundary.clamp_outlet.type=fsi"},
      {"boundary.inlet.profile", "rigid", "boundary.inlet.profile=womersley"},
      {"boundary.inlet.pressure", "tube", "boundary.inlet.pressure=nan"},
      {"boundary.inlet.end_time", "tube", "boundary.inlet.end_time=inf"},
      {"boundary.outlet.pressure", "tube", "boundary.outlet.pressure=\"0\""},
      {"boundary.outlet.pressure", "tube", "boundary.outlet.pressure=nan"},
      {"boundary.outlet.backflow_stabilisation", "rigid",
       "boundary.outlet.backflow_stabilisation=-0.5"},
      {"boundary.outlet.p0", "rigid", "boundary.outlet.p0=nan"},
      {"boundary.outlet.resistance", "rigid", "boundary.outlet.resistance=-1"},
      {"boundary.outlet.p0_ramp_time", "rigid",
       "boundary.outlet.p0_ramp_time=-0.2"},
      {"boundary.outlet.proximal_resistance", "windkessel",
       "boundary.outlet.proximal_resistance=-1e8"},
      {"boundary.outlet.capacitance", "windkessel",
       "boundary.outlet.capacitance=0"},
      {"boundary.outlet.distal_resistance", "windkessel",
       "boundary.outlet.distal_resistance=0"},
      {"boundary.outlet.distal_pressure", "windkessel",
       "boundary.outlet.distal_pressure=nan"},
      {"boundary.outlet.initial_pressure", "windkessel",
       "boundary.outlet.initial_pressure=inf"},
      {"boundary.outlet.p0_ramp_time", "windkessel",
       "boundary.outlet.p0_ramp_time=-1"},
      {"boundary.outlet.backflow_stabilisation", "windkessel",
       "boundary.outlet.backflow_stabilisation=-1"},
      {"boundary.fsi.pressure", "wall", "boundary.fsi.pressure=inf"},
      {waveform + "kind", "rigid", waveform + "kind=sine"},
      {waveform + "q_min", "rigid", waveform + "q_min=-1e-6"},
      {waveform + "q_max", "rigid", waveform + "q_max=1e-7"},
      {waveform + "period", "rigid", waveform + "period=0"},
      {waveform + "peak_time", "rigid", waveform + "peak_time=-1"},
      {waveform + "ramp_time", "rigid", waveform + "ramp_time=-0.1"},
      {waveform + "ramp_time", "constant", waveform + "ramp_time=nan"},
      {waveform + "cos_coefficients", "rigid",
       waveform + "cos_coefficients=[nan]"},
      {waveform + "sin_coefficients", "rigid",
       waveform + "sin_coefficients=[0.1]"},
      {waveform + "file", "csv", waveform + "file=nope.csv"},
      {waveform + "file", "csv",
       waveform + "file=\"" +
           (source_dir / "tests" / "data" / "garbage.msh").string() + "\""},
      {waveform + "flow_rate", "constant", waveform + "flow_rate=nan"},
      // [time]
      {"time.dt", "rigid", "time.dt=0"},
      {"time.t_end", "rigid", "time.t_end=-1"},
      // [coupling]: CouplingParameters::read
      {"coupling.method", "aneurysm", "coupling.method=newton"},
      {"coupling.omega", "aneurysm", "coupling.omega=1.5"},
      {"coupling.tolerance", "aneurysm", "coupling.tolerance=0"},
      {"coupling.max_iterations", "aneurysm", "coupling.max_iterations=0"},
      {"coupling.iqn_reuse", "aneurysm", "coupling.iqn_reuse=-1"},
      {"coupling.iqn_filter", "aneurysm", "coupling.iqn_filter=1"},
      {"coupling.iqn_max_columns", "aneurysm", "coupling.iqn_max_columns=0"},
      {"coupling.predictor", "aneurysm", "coupling.predictor=quadratic"},
      // [mesh_motion]: MeshMotionParameters::read
      {"mesh_motion.distance_regularisation", "tube",
       "mesh_motion.distance_regularisation=0"},
      {"mesh_motion.stiffening", "tube", "mesh_motion.stiffening=laplace"},
      // [output]
      {"output.directory", "rigid", "output.directory=1"},
      {"output.interval", "rigid", "output.interval=0"},
      {"output.fields", "rigid", "output.fields=[\"vorticity\"]"},
      // [checkpoint]
      {"checkpoint.interval", "rigid", "checkpoint.interval=-1"},
      {"checkpoint.keep", "rigid", "checkpoint.keep=0"},
      // [qoi]
      {"qoi.wss", "wall", "qoi.wss=true"},
      {"qoi.tawss_osi", "wall", "qoi.tawss_osi=true"},
      {"qoi.window", "rigid", "qoi.window=[1.8,1.0]"},
      {"qoi.snapshot_times", "rigid", "qoi.snapshot_times=[nan]"},
      {"qoi.time_series", "rigid", "qoi.time_series=\"yes\""},
      {"qoi.sac_volume", "rigid", "qoi.sac_volume=true"},
      {"qoi.wall_displacement", "rigid", "qoi.wall_displacement=true"},
      {"qoi.line_probe[].name", "rigid",
       "qoi.line_probe=[{name=1,start=[0,0,0],end=[0,0,1e-3]}]"},
      {"qoi.line_probe[].start", "rigid",
       "qoi.line_probe=[{name=\"a\",start=[0,0],end=[0,0,1e-3]}]"},
      {"qoi.line_probe[].end", "rigid",
       "qoi.line_probe=[{name=\"a\",start=[0,0,0],end=[0,0,nan]}]"},
      {"qoi.line_probe[].points", "rigid",
       "qoi.line_probe=[{name=\"a\",start=[0,0,0],end=[0,0,1e-3],points=1}]"},
      {"qoi.line_probe[].times", "rigid",
       "qoi.line_probe=[{name=\"a\",start=[0,0,0],end=[0,0,1e-3],"
       "times=[\"t\"]}]"},
      {"qoi.point_probe[].name", "tube", "qoi.point_probe=[{x=[0,0,0]}]"},
      {"qoi.point_probe[].x", "tube", "qoi.point_probe=[{name=\"A\",x=[1]}]"},
  };
  return v;
}

/// "qoi.line_probe[].points" as the reader names its first element.
std::string first_element(std::string key)
{
  const auto at = key.find("[]");
  if (at != std::string::npos)
    key.replace(at, 2, "[0]");
  return key;
}

/// Keys whose values PETSc checks, not the case reader (issue #17, item 2).
bool petsc_key(const std::string& key) { return key.rfind("petsc.", 0) == 0; }

void write(const fs::path& file, const std::string& text)
{
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

std::string quoted(const std::vector<std::string>& args)
{
  std::string s;
  for (const std::string& a : args)
    s += " '" + a + "'";
  return s;
}
} // namespace

TEST(CaseKeys, EveryDeclaredKeyHasABadValueAndNoMore)
{
  write(inflow_csv(), "t,Q\n0,1e-6\n0.8,2e-6\n");
  std::map<std::string, std::set<std::string>> declared; // base -> keys
  std::set<std::string> all;
  for (const auto& [name, base] : bases())
  {
    const config::Case c = config::parse_case(base.file, base.sets);
    for (const std::string& key : c.keys)
      if (!petsc_key(key))
      {
        declared[name].insert(key);
        all.insert(key);
      }
  }
  std::set<std::string> covered;
  for (const Bad& b : bad_values())
  {
    EXPECT_TRUE(declared.at(b.base).count(b.key))
        << b.key << " is not a key of base case '" << b.base << "'";
    covered.insert(b.key);
  }
  for (const std::string& key : all)
    EXPECT_TRUE(covered.count(key))
        << key << " has no bad value in bad_values(): add one";
  std::cout << all.size() << " keys, " << bad_values().size()
            << " bad values\n";
}

TEST(CaseKeys, DryRunRefusesEveryBadValueNamingTheKey)
{
  write(inflow_csv(), "t,Q\n0,1e-6\n0.8,2e-6\n");
  std::vector<std::vector<std::string>> commands;
  for (const Bad& b : bad_values())
  {
    const Base& base = bases().at(b.base);
    std::vector<std::string> args{cli.string(), "run", base.file.string(),
                                  "--dry-run",  "-o",  (work / "out").string()};
    for (const std::string& s : base.sets)
      args.insert(args.end(), {"--set", s});
    args.insert(args.end(), {"--set", b.set});
    commands.push_back(args);
  }
  const auto start = std::chrono::steady_clock::now();
  const std::vector<test::Outcome> outcomes =
      test::run_all(commands, 3, work, time_limit);
  for (std::size_t i = 0; i < outcomes.size(); ++i)
  {
    const Bad& b = bad_values()[i];
    const test::Outcome& o = outcomes[i];
    const std::string expected =
        "anxfsi: error: --set " + b.set + ": " + first_element(b.key) + ": ";
    const auto at = o.output.find("anxfsi: error: ");
    const std::string message =
        at == std::string::npos ? o.output : o.output.substr(at);
    std::cout << (o.code == 2 ? "  " : "! ") << b.key << ": " << message;
    EXPECT_EQ(o.code, 2) << quoted(commands[i]) << "\n" << o.output;
    EXPECT_NE(message.find(expected), std::string::npos)
        << quoted(commands[i]) << "\n  expected: " << expected
        << "\n  got:      " << message;
  }
  std::cout << outcomes.size() << " dry runs in "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                             start)
                   .count()
            << " s\n";
}

TEST(CaseKeys, ValuesFromAFileAreReportedAtTheirLine)
{
  // Through [case] extends, as the shipped cases are written: the value is
  // the file's own, not the base's, and not an override.
  const fs::path base = cases / "pressure_wave_C.toml";
  struct FileValue
  {
    std::string section, line, expected;
  };
  const std::vector<FileValue> values{
      {"time", "dt = nan", ":5:6: time.dt: must be finite"},
      {"coupling", "iqn_filter = 1.0",
       ":5:14: coupling.iqn_filter: must lie in [0, 1)"},
      {"fluid", "bdf_order = 3", ":5:13: fluid.bdf_order: must be 1 or 2"},
      {"solid.youngs_modulus", "artery = -1.0",
       ":5:10: solid.youngs_modulus.artery: must be > 0"},
  };
  std::vector<std::vector<std::string>> commands;
  std::vector<fs::path> files;
  for (std::size_t i = 0; i < values.size(); ++i)
  {
    files.push_back(work / "file_values" /
                    ("case_" + std::to_string(i) + ".toml"));
    write(files.back(), "[case]\nextends = \"" + base.string() + "\"\n\n[" +
                            values[i].section + "]\n" + values[i].line + "\n");
    commands.push_back({cli.string(), "run", files.back().string(), "--dry-run",
                        "-o", (work / "out").string()});
  }
  const std::vector<test::Outcome> outcomes =
      test::run_all(commands, 3, work / "file_values", time_limit);
  for (std::size_t i = 0; i < values.size(); ++i)
  {
    const std::string expected = files[i].string() + values[i].expected;
    EXPECT_EQ(outcomes[i].code, 2) << outcomes[i].output;
    EXPECT_NE(outcomes[i].output.find(expected), std::string::npos)
        << "expected: " << expected << "\ngot:      " << outcomes[i].output;
  }
}
