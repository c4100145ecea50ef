// Parsing and validation of case files into the typed Case model.
#include "anxfsi/config/case_config.h"
#include "anxfsi/core/tags.h"
#include "anxfsi/fluid/inflow_waveform.h"
#include <algorithm>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

namespace anxfsi::config
{
namespace
{
namespace fs = std::filesystem;

// meshing::aneurysm_levels(); L1-L4 are the graded family.
const std::vector<std::string> aneurysm_levels{
    "coarse", "medium", "fine", "paper", "L1", "L2", "L3", "L4"};
const std::vector<std::string> tube_levels{"tiny", "C", "M", "F"};
const std::vector<std::string> aneurysm_geometry{
    "torus_radius",           "lumen_radius",  "wall_thickness",
    "sphere_radius",          "sphere_height", "neck_fillet",
    "aneurysm_wall_distance", "sac_distance",  "weak_region_distance"};
const std::vector<std::string> tube_geometry{"radius", "length",
                                             "wall_thickness"};
const std::vector<std::string> size_keys{
    "core_size", "bl_first_layer", "bl_total", "bl_growth", "solid_layers"};
// The graded aneurysm levels' fields (meshing::MeshSizes).
const std::vector<std::string> graded_size_keys{
    "core_size",    "bl_first_layer", "bl_total",  "bl_growth",
    "solid_layers", "sac_size",       "neck_size", "size_grading"};
const std::vector<std::string> output_fields{
    "velocity", "pressure", "displacement", "mesh_displacement", "wss"};

/// Keys deeper than this are refused before toml++ sees them: it builds
/// and destroys nested tables recursively, and a header like [x.x.x...]
/// with some 50,000 parts overflows the stack. Our deepest key has 4.
constexpr int max_key_parts = 64;

/// The line of the first key (dotted key or table header) with more than
/// max_key_parts parts, or 0. A small scanner of TOML's lexical structure:
/// strings and comments are skipped, values are told from keys by '=' and
/// by bracket depth, so dots in numbers are not counted.
int line_of_deep_key(const std::string& text)
{
  int line = 1, parts = 1;
  bool key = true;           // in a key (or a table header)
  std::vector<char> nesting; // open '[' / '{' of values
  for (std::size_t i = 0; i < text.size(); ++i)
  {
    const char c = text[i];
    if (c == '\n')
    {
      ++line;
      if (nesting.empty())
      {
        key = true;
        parts = 1;
      }
      continue;
    }
    if (c == '#')
    {
      while (i + 1 < text.size() && text[i + 1] != '\n')
        ++i;
      continue;
    }
    if (c == '"' || c == '\'')
    {
      const bool multi = text.compare(i, 3, std::string(3, c)) == 0;
      const std::string close = multi ? std::string(3, c) : std::string(1, c);
      std::size_t j = i + close.size();
      while (j < text.size() && text.compare(j, close.size(), close) != 0)
      {
        if (c == '"' && text[j] == '\\')
          ++j; // an escape in a basic string
        else if (text[j] == '\n')
        {
          if (!multi)
            break; // unterminated: toml++ reports it
          ++line;
        }
        ++j;
      }
      i = std::min(j + close.size(), text.size()) - 1;
      continue;
    }
    if (key)
    {
      if (c == '.' && ++parts > max_key_parts)
        return line;
      if (c == '=')
        key = false;
      else if (c == ']' && nesting.empty())
        parts = 1; // end of a table header
      continue;
    }
    if (c == '[' || c == '{')
    {
      nesting.push_back(c);
      if (c == '{')
      {
        key = true; // an inline table starts with a key
        parts = 1;
      }
    }
    else if ((c == ']' || c == '}') && !nesting.empty())
      nesting.pop_back();
    else if (c == ',' && !nesting.empty() && nesting.back() == '{')
    {
      key = true;
      parts = 1;
    }
  }
  return 0;
}

/// Apply one "a.b.c=value" override to the parsed tree.
void apply_override(toml::table& root, const std::string& text)
{
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set " + text + ": expected section.key=value");
  const std::string path = text.substr(0, eq);
  const std::string value = text.substr(eq + 1);

  // The value in TOML syntax (1e-3, true, [1, 2], "x"); a bare word that is
  // not TOML is taken as a string, so --set mesh.level=medium works. Both
  // are parsed with the override as their source, which an error in the
  // value then names (TableReader::where).
  const std::string source = "--set " + text;
  toml::table holder;
  if (line_of_deep_key("v = " + value))
    throw ConfigError("--set " + path + ": a value with keys of more than " +
                      std::to_string(max_key_parts) + " parts");
  try
  {
    holder = toml::parse("v = " + value, std::string_view(source));
  }
  catch (const toml::parse_error&)
  {
    std::ostringstream quoted;
    quoted << toml::value<std::string>(value);
    try
    {
      holder = toml::parse("v = " + quoted.str(), std::string_view(source));
    }
    catch (const toml::parse_error& e)
    {
      throw ConfigError(
          source + ": cannot read the value: " + std::string(e.description()));
    }
  }
  // Tables the override creates have its source too.
  auto new_table = [&source]
  {
    toml::table h = toml::parse("v = {}", std::string_view(source));
    toml::table t = std::move(*h.get("v")->as_table());
    t.is_inline(false);
    return t;
  };

  toml::table* t = &root;
  std::stringstream parts(path);
  std::string part, done;
  std::vector<std::string> keys;
  while (std::getline(parts, part, '.'))
  {
    if (part.empty())
      throw ConfigError("--set " + text + ": empty key in '" + path + "'");
    keys.push_back(part);
  }
  if (keys.size() > static_cast<std::size_t>(max_key_parts))
    throw ConfigError("--set " + path.substr(0, 40) +
                      "...: a key with more "
                      "than " +
                      std::to_string(max_key_parts) + " parts");
  for (std::size_t i = 0; i + 1 < keys.size(); ++i)
  {
    done += (done.empty() ? "" : ".") + keys[i];
    toml::node* next = t->get(keys[i]);
    if (!next)
      next = &t->insert(keys[i], new_table()).first->second;
    t = next->as_table();
    if (!t)
      throw ConfigError("--set " + text + ": '" + done + "' is not a table");
  }
  t->insert_or_assign(keys.back(), std::move(*holder.get("v")));
}

/// [mesh] keys that belong to one mesh family; family, length_unit and
/// cache_dir mean the same for all.
const std::vector<std::string> family_mesh_keys{
    "level", "geometry", "sizes", "dome", "weak_region", "file", "surface"};
/// [qoi] keys whose points lie on the old family's geometry.
const std::vector<std::string> geometry_bound_qoi{"line_probe", "point_probe"};

std::string family_of(const toml::table& root)
{
  return root["mesh"]["family"].value_or(std::string("aneurysm"));
}

/// "file:line: " of a node (empty without a source).
std::string source_of(const toml::node& n)
{
  const auto& src = n.source();
  return src.path ? *src.path + ":" + std::to_string(src.begin.line) + ": "
                  : std::string();
}

/// A change of mesh family to `family` in `root` (the base of an extends,
/// or the tree --set edits): the old family's mesh keys are dropped, as a
/// changed `type` drops a boundary's, and probes placed on the old
/// geometry are refused unless `regiven` holds the key anew.
void change_family(toml::table& root, const std::string& family,
                   const std::function<bool(const std::string&)>& regiven)
{
  // An unknown family is read_mesh's to refuse, naming the key.
  const std::set<std::string> families{"aneurysm", "tube", "file", "surface"};
  if (family == family_of(root) || !families.count(family))
    return;
  if (toml::table* mesh = root["mesh"].as_table())
    for (const std::string& k : family_mesh_keys)
      mesh->erase(k);
  toml::table* qoi = root["qoi"].as_table();
  for (const std::string& k : geometry_bound_qoi)
  {
    const toml::node* probes = qoi ? qoi->get(k) : nullptr;
    const toml::array* a = probes ? probes->as_array() : nullptr;
    if (!a || a->empty() || regiven(k))
      continue;
    throw ConfigError(source_of(*a->get(0)) + "qoi." + k +
                      ": its points lie on the geometry of mesh.family \"" +
                      family_of(root) + "\", which this case changes to \"" +
                      family + "\": give the case its own [[qoi." + k +
                      "]] or drop them with qoi." + k + " = []");
  }
}

/// A finite positive number from [mesh.geometry] or [mesh.sizes].
std::map<std::string, double>
named_numbers(TableReader r, const std::vector<std::string>& allowed)
{
  std::map<std::string, double> out;
  for (const std::string& k : allowed)
    r.declare(k);
  for (const std::string& k : r.keys())
  {
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end())
    {
      std::string list;
      for (auto& a : allowed)
        list += (list.empty() ? "" : ", ") + a;
      r.fail(k, "unknown key (known: " + list + ")");
    }
    out[k] = r.positive(k, r.number(k));
  }
  return out;
}

/// Family "surface": the file, the level and [mesh.surface].
void read_surface(TableReader& r, const fs::path& base, MeshSection& m)
{
  std::string f = r.string("file");
  m.file = fs::path(f).is_absolute() ? fs::path(f) : base / f;
  std::string ext = m.file.extension().string();
  if (ext == ".gz")
    ext = m.file.stem().extension().string();
  if (ext != ".stl" && ext != ".vtp")
    r.fail("file",
           "expected a surface .stl or .vtp (optionally .gz), got '" + f + "'");
  if (!fs::exists(m.file))
    r.fail("file", "no such file: " + m.file.string());
  m.level = r.choice("level", "coarse", {"coarse", "medium", "fine"});
  TableReader s = r.table("surface");
  MeshSection::Surface& o = m.surface;
  auto point = [&](const char* key) -> std::optional<std::array<double, 3>>
  {
    if (!s.has(key))
      return std::nullopt;
    auto v = s.numbers(key, {}, 3);
    return std::array<double, 3>{v[0], v[1], v[2]};
  };
  o.inlet_near = point("inlet_near");
  o.flow_extension = s.number("flow_extension", o.flow_extension);
  if (!(o.flow_extension > 0))
    s.fail("flow_extension", "must be > 0 (the sections need a straight "
                             "vessel end)");
  o.boundary_layer = s.boolean("boundary_layer", o.boundary_layer);
  o.wall_thickness = s.number("wall_thickness", o.wall_thickness);
  if (!(o.wall_thickness >= 0))
    s.fail("wall_thickness", "must be >= 0 (0: no wall)");
  for (auto [key, value] :
       {std::pair{"wall_thickness_aneurysm", &o.wall_thickness_aneurysm},
        std::pair{"wall_thickness_radius_fraction",
                  &o.wall_thickness_radius_fraction}})
  {
    *value = s.number(key, *value);
    if (!(*value >= 0))
      s.fail(key, "must be >= 0 (0: wall_thickness)");
    if (*value > 0 && !(o.wall_thickness > 0))
      s.fail(key, "needs a wall: wall_thickness > 0");
  }
  o.wall_layers = s.integer("wall_layers", o.wall_layers);
  if (o.wall_layers < 1)
    s.fail("wall_layers", "must be >= 1");
  o.aneurysm_centre = point("aneurysm_centre");
  o.aneurysm_radius = s.number("aneurysm_radius", 0.0);
  if (o.aneurysm_centre.has_value() != (o.aneurysm_radius != 0))
    s.fail(o.aneurysm_centre ? "aneurysm_centre" : "aneurysm_radius",
           "aneurysm_centre and aneurysm_radius go together");
  if (o.aneurysm_radius < 0)
    s.fail("aneurysm_radius", "must be > 0");
  o.aneurysm_auto = s.choice("aneurysm", "ball", {"ball", "auto"}) == "auto";
  if (o.aneurysm_auto && o.aneurysm_centre)
    s.fail("aneurysm", "\"auto\" finds the region: give no "
                       "aneurysm_centre and aneurysm_radius with it");
  o.aneurysm_ratio = s.number("aneurysm_ratio", o.aneurysm_ratio);
  o.aneurysm_grow_ratio =
      s.number("aneurysm_grow_ratio", o.aneurysm_grow_ratio);
  if (!(o.aneurysm_grow_ratio >= 1 &&
        o.aneurysm_ratio >= o.aneurysm_grow_ratio))
    s.fail("aneurysm_ratio", "must be >= aneurysm_grow_ratio >= 1");
  if (s.present())
    s.finish();
}

MeshSection read_mesh(TableReader r, const fs::path& base)
{
  MeshSection m;
  m.family =
      r.choice("family", m.family, {"aneurysm", "tube", "file", "surface"});
  if (m.family == "surface")
    read_surface(r, base, m);
  else if (m.family == "file")
  {
    std::string f = r.string("file");
    m.file = fs::path(f).is_absolute() ? fs::path(f) : base / f;
    std::string ext = m.file.extension().string();
    if (ext != ".msh" && ext != ".xdmf")
      r.fail("file", "expected a gmsh .msh or an .xdmf file, got '" + f + "'");
    if (!fs::exists(m.file))
      r.fail("file", "no such file: " + m.file.string());
  }
  else
  {
    m.level = r.choice("level", m.family == "tube" ? "C" : "coarse",
                       m.family == "tube" ? tube_levels : aneurysm_levels);
    m.geometry =
        named_numbers(r.table("geometry"),
                      m.family == "tube" ? tube_geometry : aneurysm_geometry);
    m.sizes =
        named_numbers(r.table("sizes"),
                      m.family == "aneurysm" ? graded_size_keys : size_keys);
    if (m.sizes.count("bl_growth") && m.sizes["bl_growth"] < 1)
      r.table("sizes").fail("bl_growth", "must be >= 1");
    if (m.sizes.count("solid_layers") &&
        m.sizes["solid_layers"] != std::floor(m.sizes["solid_layers"]))
      r.table("sizes").fail("solid_layers", "must be an integer");
    if (m.family == "aneurysm")
    {
      m.dome = r.string("dome", "");
      bool synthetic = m.dome.empty() || m.dome == "ellipsoid" ||
                       m.dome == "tilted" || m.dome == "bleb";
      if (!synthetic)
      {
        fs::path p =
            fs::path(m.dome).is_absolute() ? fs::path(m.dome) : base / m.dome;
        if (p.extension() != ".stl" || !fs::exists(p))
          r.fail("dome", "expected \"ellipsoid\", \"tilted\", \"bleb\" or an "
                         "existing .stl file, got \"" +
                             m.dome + "\"");
        m.dome = p.string();
      }
      // STL domes are remeshed triangulations, not OCC surfaces that can be
      // split along a curve: they keep the per-cell centroid rule.
      m.weak_region =
          r.choice("weak_region", m.dome.empty() ? "conforming" : "centroid",
                   {"conforming", "centroid"});
      if (!m.dome.empty() && m.weak_region == "conforming")
        r.fail("weak_region", "\"conforming\" needs the sphere dome; domes"
                              " use \"centroid\"");
      const bool graded = m.level.front() == 'L' || m.sizes.count("sac_size");
      if (!m.dome.empty() && graded)
        r.fail("dome", "the graded levels (L1-L4, sac_size) refine the"
                       " sphere's ball: they need the sphere dome");
      const double lumen_radius = m.geometry.count("lumen_radius")
                                      ? m.geometry.at("lumen_radius")
                                      : 1.4;
      if (m.geometry.count("weak_region_distance") &&
          !(m.geometry.at("weak_region_distance") > lumen_radius))
        r.table("geometry")
            .fail("weak_region_distance", "must exceed the lumen radius (" +
                                              std::to_string(lumen_radius) +
                                              ")");
    }
  }
  m.length_unit = r.choice("length_unit", "mm", {"m", "cm", "mm"});
  m.length_scale = m.length_unit == "m"    ? 1.0
                   : m.length_unit == "cm" ? 1e-2
                                           : 1e-3;
  m.cache_dir = r.string("cache_dir", "");
  r.finish();
  return m;
}

PhysicsSection read_physics(TableReader r)
{
  PhysicsSection p;
  p.fluid = r.boolean("fluid", p.fluid);
  p.solid = r.boolean("solid", p.solid);
  p.coupling = r.boolean("coupling", p.fluid && p.solid);
  p.mesh_motion = r.boolean("mesh_motion", p.coupling);
  if (!p.fluid && !p.solid)
    r.fail("fluid", "at least one of physics.fluid and physics.solid must be "
                    "true");
  if (p.coupling && !(p.fluid && p.solid))
    r.fail("coupling", "coupling needs physics.fluid and physics.solid");
  if (p.fluid && p.solid && !p.coupling)
    r.fail("coupling", "fluid and solid without coupling: run them as two "
                       "cases");
  if (p.coupling && !p.mesh_motion)
    r.fail("mesh_motion", "a coupled case needs mesh_motion = true (the "
                          "fluid domain follows the wall)");
  if (p.mesh_motion && !p.coupling)
    r.fail("mesh_motion", "mesh motion is driven by the coupling; set "
                          "physics.coupling = true or mesh_motion = false");
  r.finish();
  return p;
}

Waveform read_waveform(TableReader r, const fs::path& base)
{
  Waveform w;
  w.kind = r.choice("kind", w.kind, {"ica_fourier", "csv", "constant"});
  if (w.kind == "csv")
  {
    // A table is used as given (InflowWaveform::from_csv has no ramp).
    const fs::path file = r.string("file");
    w.csv = file.is_relative() ? base / file : file;
    if (!fs::exists(w.csv))
      r.fail("file", "no such file: " + w.csv.string());
    try
    {
      fluid::InflowWaveform::from_csv(w.csv, 1.0, true); // as the run reads it
    }
    catch (const std::exception& e)
    {
      r.fail("file", e.what());
    }
  }
  else if (w.kind == "constant")
  {
    w.flow_rate = r.number("flow_rate");
    w.fourier.ramp =
        r.non_negative("ramp_time", r.number("ramp_time", w.fourier.ramp));
  }
  else
    w.fourier = fluid::InflowWaveform::Fourier::read(r); // the solver's keys
  r.finish();
  return w;
}

/// The conditions the solvers implement on each facet: the fluid's inflow
/// is its inlet and its outlet law its outlet (fluid_parameters), and the
/// wall is loaded on Γ_FSI only (solid_run_settings, FsiRun).
std::vector<std::string> condition_types(std::int32_t tag)
{
  if (tag == tags::fsi)
    return {"fsi", "no_slip", "pressure", "traction_free"};
  if (tag == tags::inlet)
    return {"parabolic_inflow", "pressure"};
  if (tags::is_outlet(tag))
    return {"resistance", "windkessel", "pressure"};
  return {"clamped", "traction_free"};
}

/// Γ_FSI's condition must be the one of the enabled physics.
void check_fsi_type(TableReader& b, const std::string& type,
                    const PhysicsSection& physics)
{
  const bool coupled = type == "fsi";
  if (coupled != physics.coupling)
    b.fail("type", physics.coupling
                       ? "a coupled case needs type = \"fsi\" on Γ_FSI"
                       : "type \"fsi\" needs physics.coupling = true");
  if (type == "no_slip" && !physics.fluid)
    b.fail("type", "\"no_slip\" is a fluid condition but physics.fluid "
                   "is false");
  if ((type == "pressure" || type == "traction_free") && !physics.solid)
    b.fail("type", "\"" + type +
                       "\" on fsi is a solid load but physics.solid is "
                       "false");
  if (type != "fsi" && physics.fluid && physics.solid)
    b.fail("type", "unexpected for a coupled case");
}

/// The values of a condition of type bc.type on facet bc.tag_value.
void read_condition_values(TableReader& b, BoundaryCondition& bc,
                           const fs::path& base)
{
  if (tags::is_outlet(bc.tag_value))
  {
    bc.resistance_given = b.has("resistance");
    bc.outlet_law = fluid::OutletLaw::read(b, bc.type); // the fluid's keys
  }
  else if (bc.type == "parabolic_inflow")
  {
    TableReader w = b.table("waveform");
    bc.waveform = read_waveform(w, base);
    static const std::vector<std::pair<std::string, fluid::InletProfile>>
        profiles{{"parabola", fluid::InletProfile::parabola},
                 {"poisson", fluid::InletProfile::poisson}};
    bc.inlet_profile = b.choice("profile", bc.inlet_profile, profiles);
  }
  else if (bc.type == "pressure")
  {
    bc.pressure = b.number("pressure", bc.pressure);
    // Only the inlet pressure is switched off (FsiRun's inlet pressure);
    // the outlet's and the wall's hold for all time.
    if (bc.tag_value == tags::inlet)
      bc.pressure_end_time = b.number("end_time", bc.pressure_end_time);
  }
}

/// [boundary.<name>].
BoundaryCondition read_boundary(TableReader& r, const std::string& name,
                                const PhysicsSection& physics,
                                const fs::path& base)
{
  auto tag = tags::facet_tag(name);
  if (!tag)
    r.fail(name, "no facet tag of that name (known: inlet, outlet, "
                 "outlet_1, outlet_2, ..., fsi, exterior, clamp_inlet, "
                 "clamp_outlet)");
  TableReader b = r.table(name);
  if (!b.present())
    r.fail(name, "expected a table [boundary." + name + "]");
  BoundaryCondition bc;
  bc.tag = name;
  bc.tag_value = *tag;
  bc.where = b.file();
  bc.type = b.choice("type", "", condition_types(*tag));
  if (*tag == tags::fsi)
    check_fsi_type(b, bc.type, physics);
  read_condition_values(b, bc, base);
  b.finish();
  return bc;
}

/// The outlets are outlet_1 ... outlet_n, each once ("outlet" is
/// outlet_1).
void check_outlets(TableReader& r, const std::vector<BoundaryCondition>& bcs)
{
  std::map<int, std::string> numbers; // outlet number -> section name
  for (const BoundaryCondition& bc : bcs)
  {
    if (!tags::is_outlet(bc.tag_value))
      continue;
    const int k = tags::outlet_number(bc.tag_value);
    if (numbers.count(k))
      r.fail(bc.tag, "the same outlet as [boundary." + numbers[k] + "]");
    numbers[k] = bc.tag;
  }
  int expected = 1;
  for (const auto& [k, name] : numbers)
    if (k != expected++)
      r.fail(name, "outlets are numbered 1, 2, ... without gaps: there is "
                   "no [boundary.outlet_" +
                       std::to_string(expected - 1) + "]");
  // Several outlets are met implicitly with a velocity inlet only: the
  // pressure inlet's outlet iteration is the single outlet's.
  const bool pressure_inlet =
      std::any_of(bcs.begin(), bcs.end(),
                  [](const BoundaryCondition& bc) {
                    return bc.tag_value == tags::inlet && bc.type == "pressure";
                  });
  if (numbers.size() > 1 && pressure_inlet)
    r.fail(numbers.rbegin()->second,
           "several outlets need a velocity inlet (boundary.inlet.type = "
           "\"parabolic_inflow\")");
}

std::vector<BoundaryCondition> read_boundaries(TableReader r,
                                               const PhysicsSection& physics,
                                               const fs::path& base)
{
  std::vector<BoundaryCondition> out;
  for (const std::string& name : r.keys())
    out.push_back(read_boundary(r, name, physics, base));
  check_outlets(r, out);
  return out;
}

/// [outlet_split]: present, it sets the resistance of every "resistance"
/// outlet, which then gives none of its own.
OutletSplit read_outlet_split(TableReader r, const Case& c)
{
  OutletSplit split;
  split.enabled = true;
  split.total_resistance =
      r.positive("total_resistance", r.number("total_resistance"));
  split.exponent = r.positive("exponent", r.number("exponent", split.exponent));
  r.finish();
  for (const BoundaryCondition* bc : c.outlets())
    if (bc->type == "resistance" && bc->resistance_given)
      throw ConfigError(bc->where + ": boundary." + bc->tag +
                        ".resistance: [outlet_split] sets it; give one or "
                        "the other");
  return split;
}

std::array<double, 3> point(TableReader& r, const std::string& key)
{
  if (!r.has(key))
    r.fail(key, "required point [x, y, z] is missing");
  auto v = r.numbers(key, {}, 3);
  return {v[0], v[1], v[2]};
}

QoiSection read_qoi(TableReader r, const PhysicsSection& physics)
{
  QoiSection q;
  q.wss = r.boolean("wss", q.wss);
  q.tawss_osi = r.boolean("tawss_osi", q.tawss_osi);
  auto w = r.numbers("window", {q.window[0], q.window[1]}, 2);
  if (!(w[0] >= 0 && w[1] > w[0]))
    r.fail("window", "needs 0 <= start < end");
  q.window = {w[0], w[1]};
  q.snapshot_times = r.numbers("snapshot_times", q.snapshot_times);
  q.time_series = r.boolean("time_series", q.time_series);
  q.sac_volume = r.boolean("sac_volume", q.sac_volume);
  q.wall_displacement = r.boolean("wall_displacement", q.wall_displacement);
  if ((q.wss || q.tawss_osi) && !physics.fluid)
    r.fail(q.wss ? "wss" : "tawss_osi", "needs physics.fluid = true");
  if ((q.sac_volume || q.wall_displacement) && !physics.solid)
    r.fail(q.sac_volume ? "sac_volume" : "wall_displacement",
           "needs physics.solid = true");
  for (TableReader p : r.tables("line_probe"))
  {
    LineProbe l;
    l.name = p.string("name");
    l.start = point(p, "start");
    l.end = point(p, "end");
    l.points = static_cast<int>(p.integer("points", l.points));
    if (l.points < 2)
      p.fail("points", "must be >= 2");
    l.times = p.numbers("times", {});
    p.finish();
    q.line_probes.push_back(l);
  }
  for (TableReader p : r.tables("point_probe"))
  {
    PointProbe pp;
    pp.name = p.string("name");
    pp.x = point(p, "x");
    p.finish();
    q.point_probes.push_back(pp);
  }
  r.finish();
  return q;
}

/// [case]: name (default: the file's stem) and description.
void read_head(TableReader r, Case& c, const std::string& name)
{
  c.name = r.string("name", fs::path(name).stem().string());
  c.description = r.string("description", "");
  r.finish();
}

/// [fluid] and [solid]: each parameter type reads, defaults and checks its
/// own keys.
void read_material_sections(TableReader& r, Case& c)
{
  TableReader fluid = r.table("fluid");
  c.fluid = fluid::FluidParameters::read(fluid);
  fluid.finish();
  TableReader solid = r.table("solid");
  c.solid = solid::SolidParameters::read(solid);
  // A law that needs fields (the fibre direction) needs a mesh family the
  // program computes them on.
  const std::string why = solid::unavailable_wall_fields(
      c.solid.wall_law(),
      {solid::wall_shape(c.mesh.family, c.mesh.dome), c.mesh.family});
  if (c.physics.solid && !why.empty())
    solid.fail("material", why);
  c.solid_analysis = solid::SolidAnalysis::read(solid);
  solid.finish();
}

TimeSection read_time(TableReader t)
{
  TimeSection time;
  time.dt = t.positive("dt", t.number("dt", time.dt));
  time.t_end = t.positive("t_end", t.number("t_end", time.t_end));
  if (time.dt > time.t_end)
    t.fail("dt", "is larger than time.t_end");
  t.finish();
  return time;
}

/// [coupling] and [mesh_motion], read by their parameter types.
void read_coupling_sections(TableReader& r, Case& c)
{
  TableReader coupling = r.table("coupling");
  c.coupling = coupling::CouplingParameters::read(coupling);
  coupling.finish();
  TableReader mesh_motion = r.table("mesh_motion");
  c.mesh_motion = motion::MeshMotionParameters::read(mesh_motion);
  mesh_motion.finish();
}

OutputSection read_output(TableReader o, const std::string& case_name)
{
  OutputSection out;
  out.directory = o.string("directory", "results/" + case_name);
  out.interval = static_cast<int>(o.integer("interval", out.interval));
  if (out.interval < 1)
    o.fail("interval", "must be >= 1");
  out.fields = o.strings("fields", out.fields);
  for (const std::string& f : out.fields)
  {
    // Window QoIs, not fields of every output step: say where they are.
    if (f == "tawss" || f == "osi")
      o.fail("fields", "\"" + f +
                           "\" is a QoI of the window, written once at its "
                           "end: set [qoi] tawss_osi = true");
    if (std::find(output_fields.begin(), output_fields.end(), f) ==
        output_fields.end())
      o.fail("fields", "unknown field \"" + f +
                           "\" (velocity, pressure, displacement, "
                           "mesh_displacement, wss)");
  }
  o.finish();
  return out;
}

CheckpointSection read_checkpoint(TableReader ck)
{
  CheckpointSection c;
  c.interval = static_cast<int>(ck.integer("interval", c.interval));
  if (c.interval < 0)
    ck.fail("interval", "must be >= 0 (0: no checkpoints)");
  c.keep = static_cast<int>(ck.integer("keep", c.keep));
  if (c.keep < 1)
    ck.fail("keep", "must be >= 1");
  ck.finish();
  return c;
}

/// [petsc.<prefix>] tables of options.
std::map<std::string, std::map<std::string, std::string>>
read_petsc(TableReader petsc)
{
  std::map<std::string, std::map<std::string, std::string>> options;
  for (const std::string& prefix : petsc.keys())
  {
    TableReader p = petsc.table(prefix);
    if (!p.present())
      petsc.fail(prefix,
                 "expected a table of options for prefix '" + prefix + "'");
    for (const std::string& k : p.keys())
      options[prefix][k] = p.has(k) ? p.string(k) : "";
    p.finish();
  }
  return options;
}

/// Every boundary the enabled physics needs must be given.
void require_boundaries(TableReader& r, const Case& c)
{
  auto need = [&](const char* tag, const char* why)
  {
    if (!c.boundary(tag))
      r.fail("boundary",
             std::string("missing [boundary.") + tag + "] (" + why + ")");
  };
  if (c.physics.fluid)
  {
    need("inlet", "the fluid needs an inflow");
    need("outlet", "the fluid needs an outflow");
    need("fsi", "the fluid needs a wall condition");
  }
  if (c.physics.solid)
    need("fsi", "the solid needs a load on Γ_FSI");
}

Case parse_tree(toml::table& root, const std::string& name,
                const std::vector<std::string>& overrides, const fs::path& base)
{
  // --set mesh.family=... changes the family before any override: the
  // overrides that follow may then give the new family's keys.
  for (const std::string& o : overrides)
    if (o.rfind("mesh.family=", 0) == 0)
    {
      toml::table family;
      apply_override(family, o);
      change_family(root, family["mesh"]["family"].value_or(std::string()),
                    [&](const std::string& k)
                    {
                      const std::string key = "qoi." + k + "=";
                      return std::any_of(overrides.begin(), overrides.end(),
                                         [&](const std::string& x)
                                         { return x.rfind(key, 0) == 0; });
                    });
    }
  for (const std::string& o : overrides)
    apply_override(root, o);

  // Section by section; the first bad value fails at its source.
  Case c;
  TableReader r(&root, "", name, &c.effective, &c.keys);
  read_head(r.table("case"), c, name);
  c.physics = read_physics(r.table("physics"));
  c.mesh = read_mesh(r.table("mesh"), base);
  read_material_sections(r, c);
  c.boundaries = read_boundaries(r.table("boundary"), c.physics, base);
  if (root.contains("outlet_split")) // an absent one stays out of effective
    c.outlet_split = read_outlet_split(r.table("outlet_split"), c);
  c.time = read_time(r.table("time"));
  read_coupling_sections(r, c);
  c.output = read_output(r.table("output"), c.name);
  c.checkpoint = read_checkpoint(r.table("checkpoint"));
  c.qoi = read_qoi(r.table("qoi"), c.physics);
  c.petsc = read_petsc(r.table("petsc"));
  require_boundaries(r, c);
  r.finish();
  return c;
}
} // namespace

const BoundaryCondition* Case::boundary(const std::string& tag) const
{
  const std::optional<std::int32_t> value = tags::facet_tag(tag);
  for (auto& b : boundaries)
    if (b.tag == tag || (value && b.tag_value == *value))
      return &b;
  return nullptr;
}

std::vector<const BoundaryCondition*> Case::outlets() const
{
  std::vector<const BoundaryCondition*> out;
  for (int k = 1;
       const BoundaryCondition* bc = boundary("outlet_" + std::to_string(k));
       ++k)
    out.push_back(bc);
  return out;
}

namespace
{
toml::table parse_toml(const std::string& text, const std::string& name)
{
  if (int line = line_of_deep_key(text))
    throw ConfigError(name + ":" + std::to_string(line) +
                      ": a key with more than " +
                      std::to_string(max_key_parts) + " parts");
  try
  {
    return toml::parse(text, name);
  }
  catch (const toml::parse_error& e)
  {
    std::ostringstream s;
    s << name << ":" << e.source().begin.line << ":" << e.source().begin.column
      << ": TOML syntax error: " << e.description();
    throw ConfigError(s.str());
  }
}

/// The `type` of a table ("" without one).
std::string type_of(const toml::table& t)
{
  return t["type"].value_or(std::string());
}

/// Move `child` over `base`: tables merge key by key, anything else
/// replaces. A table that changes its `type` (a boundary condition of
/// another kind: "resistance" to "windkessel") replaces the base's, whose
/// keys mean nothing to the new type. Moved, not copied: a copied toml++
/// node loses its source, and an error in the value would no longer name
/// its file and line.
void merge_into(toml::table& base, toml::table&& child)
{
  for (auto&& [key, value] : child)
  {
    toml::node* existing = base.get(key);
    const bool same_kind =
        existing && existing->is_table() && value.is_table() &&
        (!value.as_table()->contains("type") ||
         type_of(*value.as_table()) == type_of(*existing->as_table()));
    if (same_kind)
      merge_into(*existing->as_table(), std::move(*value.as_table()));
    else
      base.insert_or_assign(key, std::move(value));
  }
}

/// Longest [case] extends chain accepted (ours have 3 files).
constexpr std::size_t max_extends_depth = 32;

/// The text of a case file. Only regular files of sane size: a device such
/// as /dev/zero would be read forever. `where` prefixes the messages.
std::string read_case_text(const fs::path& file, const std::string& where)
{
  std::error_code error;
  const fs::file_status status = fs::status(file, error);
  if (status.type() == fs::file_type::not_found)
    throw ConfigError(where + "cannot open " + file.string() +
                      " (no such file)");
  if (status.type() == fs::file_type::directory)
    throw ConfigError(where + file.string() + " is a folder, not a file");
  if (status.type() != fs::file_type::regular)
    throw ConfigError(where + file.string() + " is not a regular file");
  constexpr std::uintmax_t max_bytes = 16 << 20;
  if (fs::file_size(file, error) > max_bytes)
    throw ConfigError(where + file.string() +
                      " is larger than 16 MB: not a case file");
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw ConfigError(where + "cannot open " + file.string());
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Resolve `[case] extends = "base.toml"` chains (relative to the file that
/// names them): the base is read first and the file's own values win.
toml::table resolve_extends(toml::table root, const fs::path& base_dir,
                            std::vector<fs::path>& chain)
{
  toml::node* ext = root.at_path("case.extends").node();
  if (!ext)
    return root;
  auto name = ext->value_exact<std::string>();
  const auto& src = ext->source();
  std::string where = (src.path ? *src.path : std::string("case")) + ":" +
                      std::to_string(src.begin.line) + ":" +
                      std::to_string(src.begin.column) + ": case.extends: ";
  if (!name)
    throw ConfigError(where + "expected a file name");
  fs::path file =
      fs::path(*name).is_absolute() ? fs::path(*name) : base_dir / *name;
  for (auto& seen : chain)
    if (fs::exists(file) && fs::equivalent(seen, file))
      throw ConfigError(where + "circular extends through " + file.string());
  if (chain.size() >= max_extends_depth)
    throw ConfigError(where + "more than " + std::to_string(max_extends_depth) +
                      " files in the extends chain");
  chain.push_back(file);
  toml::table base =
      resolve_extends(parse_toml(read_case_text(file, where), file.string()),
                      file.parent_path(), chain);
  root["case"].as_table()->erase("extends");
  if (const toml::node* family = root.at_path("mesh.family").node())
    change_family(base, family->value_or(std::string()),
                  [&](const std::string& k)
                  { return root.at_path("qoi." + k).node() != nullptr; });
  merge_into(base, std::move(root));
  return base;
}
} // namespace

Case parse_case_text(const std::string& text, const std::string& name,
                     const std::vector<std::string>& overrides,
                     const fs::path& base_dir)
{
  std::vector<fs::path> chain;
  if (fs::exists(name))
    chain.push_back(name);
  toml::table root = resolve_extends(parse_toml(text, name), base_dir, chain);
  return parse_tree(root, name, overrides, base_dir);
}

Case parse_case(const fs::path& file, const std::vector<std::string>& overrides)
{
  const std::string text = read_case_text(file, file.string() + ": ");
  Case c = parse_case_text(text, file.string(), overrides,
                           file.has_parent_path() ? file.parent_path()
                                                  : fs::path("."));
  c.file = file;
  return c;
}

void check_tags(const Case& c, const std::vector<std::int32_t>& cell_tags,
                const std::vector<std::int32_t>& fluid_facet_tags,
                const std::vector<std::int32_t>& solid_facet_tags)
{
  auto has = [](const std::vector<std::int32_t>& v, std::int32_t t)
  { return std::find(v.begin(), v.end(), t) != v.end(); };
  const std::string file = c.file.empty() ? c.name : c.file.string();
  for (const BoundaryCondition& bc : c.boundaries)
  {
    const bool fluid_side =
        tags::is_fluid_facet(bc.tag_value) && c.physics.fluid;
    const bool solid_side =
        tags::is_solid_facet(bc.tag_value) && c.physics.solid;
    if ((fluid_side && !has(fluid_facet_tags, bc.tag_value)) ||
        (solid_side && !has(solid_facet_tags, bc.tag_value)))
    {
      throw ConfigError(file + ": boundary." + bc.tag +
                        ": the mesh has no facets tagged '" + bc.tag + "'");
    }
  }
  if (c.physics.fluid)
    for (std::int32_t t : fluid_facet_tags)
      if (!c.boundary(tags::facet_name(t)))
        throw ConfigError(file +
                          ": boundary: the mesh's fluid facets tagged '" +
                          tags::facet_name(t) + "' have no [boundary." +
                          tags::facet_name(t) + "]");
  if (c.physics.solid)
  {
    for (std::int32_t t : cell_tags)
    {
      if (tags::is_fluid_cell(t))
        continue;
      std::string name(tags::name_of(tags::cell_names, t));
      const solid::WallLaw& law = c.solid.wall_law();
      for (const LawConstant& k : law.constants)
        if (!k.fixed && (!c.solid.material_constants.count(k.key) ||
                         !c.solid.material_constants.at(k.key).count(t)))
          throw ConfigError(file + ": solid." +
                            solid::wall_constant_key(law, k.key) +
                            ": no value for the mesh's '" + name +
                            "' cells (wall law \"" + law.name + "\")");
    }
    if (!has(cell_tags, tags::artery) && !has(cell_tags, tags::aneurysm))
      throw ConfigError(file + ": physics.solid: the mesh has no solid cells");
  }
  if (c.physics.fluid && !has(cell_tags, tags::fluid) &&
      !has(cell_tags, tags::sac))
    throw ConfigError(file + ": physics.fluid: the mesh has no fluid cells");
}

std::string to_toml(const Case& c)
{
  std::ostringstream s;
  s << "# Effective configuration of case '" << c.name
    << "' (every value used, defaults included)\n"
    << toml::toml_formatter(c.effective,
                            toml::toml_formatter::default_flags |
                                toml::format_flags::relaxed_float_precision)
    << "\n";
  return s.str();
}

std::string restart_identity(const Case& c)
{
  toml::table solution = c.effective;
  for (const char* section :
       {"case", "output", "qoi", "coupling", "petsc", "checkpoint"})
    solution.erase(section);
  if (toml::table* time = solution["time"].as_table())
    time->erase("t_end");
  if (toml::table* mesh = solution["mesh"].as_table())
    mesh->erase("cache_dir");
  // The default wall law and mesh-motion law leave the identity as it was
  // before laws were files (older checkpoints restart).
  static const solid::SolidParameters solid_defaults;
  static const motion::MeshMotionParameters motion_defaults;
  if (toml::table* solid = solution["solid"].as_table())
    if (c.solid.material == solid_defaults.material)
      solid->erase("material");
  if (toml::table* motion = solution["mesh_motion"].as_table())
    if (c.mesh_motion.stiffening == motion_defaults.stiffening)
      motion->erase("stiffening");
  if (toml::table* fluid = solution["fluid"].as_table())
  {
    // None changes the solution beyond the solvers' tolerances: a restart
    // may choose them anew.
    fluid->erase("schur_preconditioner");
    fluid->erase("wss_recovery");
    fluid->erase("mass_balance_rtol");
  }
  std::ostringstream s;
  s << toml::toml_formatter(solution,
                            toml::toml_formatter::default_flags |
                                toml::format_flags::relaxed_float_precision);
  return s.str();
}
} // namespace anxfsi::config
