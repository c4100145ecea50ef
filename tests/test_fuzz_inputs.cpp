// Hostile input at the command line: a few hundred randomly mutated case
// files and damaged mesh files go to `anxfsi run --dry-run` and `anxfsi
// info` as subprocesses. Each must end within its time limit, by itself (no
// signal, no abort), with exit code 0 (accepted) or 2 (rejected); a
// rejection prints "anxfsi: error: " and names the file at fault. The
// mutations are seeded, so every run throws the same inputs; a failure
// prints the input's description and keeps its files under
// build/tests/fuzz.
// ctest-timeout: 900
// ctest-processors: 2
#include "anxfsi/core/mesh_io.h"
#include "meshing/benchmark_family.h"
#include "meshing/gmsh_model.h"
#include "test_subprocess.h"
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <fcntl.h>
#include <fstream>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <random>
#include <spawn.h>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

extern char** environ;

namespace
{
using namespace anxfsi;
namespace fs = std::filesystem;

const fs::path source_dir = ANXFSI_SOURCE_DIR;
const fs::path work = fs::path(ANXFSI_BINARY_DIR) / "tests" / "fuzz";
const fs::path cli = fs::path(ANXFSI_BINARY_DIR) / "bin" / "anxfsi";
constexpr double time_limit = 60; // s per call (the machine may be loaded)

std::string read_file(const fs::path& p)
{
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}
void write_file(const fs::path& p, const std::string& s)
{
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << s;
}

/// One hostile input: the command, and a name its rejection must mention
/// (the folder holding the damaged files).
struct Input
{
  std::string description;
  std::vector<std::string> args;
  std::string must_name;
};

using test::Outcome;

/// Runs the inputs as subprocesses, `jobs` at a time.
std::vector<Outcome> run_all(const std::vector<Input>& inputs, int jobs)
{
  std::vector<std::vector<std::string>> commands;
  for (const Input& in : inputs)
  {
    commands.push_back({cli.string()});
    commands.back().insert(commands.back().end(), in.args.begin(),
                           in.args.end());
  }
  return test::run_all(commands, jobs, work, time_limit);
}

/// Why an outcome is not acceptable ("" if it is).
std::string verdict(const Input& in, const Outcome& o)
{
  if (o.timed_out)
    return "no answer within " + std::to_string(int(time_limit)) + " s";
  if (o.signal)
    return "killed by signal " + std::to_string(o.signal);
  if (o.code == 0)
    return "";
  if (o.code != 2)
    return "exit code " + std::to_string(o.code);
  const auto at = o.output.find("anxfsi: error: ");
  const auto cli_error = o.output.find("Run with --help");
  if (at == std::string::npos && cli_error == std::string::npos)
    return "rejected without an error message";
  const std::string message =
      at == std::string::npos ? o.output : o.output.substr(at);
  if (message.size() < 25)
    return "the error message is empty";
  if (message.find(in.must_name) == std::string::npos &&
      message.find("--set") == std::string::npos &&
      message.find("output folder") == std::string::npos)
    return "the error message does not name " + in.must_name;
  return "";
}

//-----------------------------------------------------------------------------
// Mutations of text files

/// Seeded random mutations; each call describes what it did.
class Mutator
{
public:
  explicit Mutator(std::uint64_t seed) : _random(seed) {}

  std::size_t below(std::size_t n) { return n == 0 ? 0 : _random() % n; }
  template <typename T>
  const T& pick(const std::vector<T>& v)
  {
    return v[below(v.size())];
  }

  /// One to three line-level or character-level mutations of a TOML file.
  std::string mutate_toml(std::string text, std::string& what)
  {
    const int count = 1 + below(3);
    for (int k = 0; k < count; ++k)
      text = mutate_once(text, what);
    return text;
  }

  /// Byte damage to a binary file: truncate, overwrite a range with junk
  /// or zeros, or cut out a block.
  std::string damage_bytes(std::string bytes, std::string& what)
  {
    const std::size_t n = bytes.size();
    switch (below(4))
    {
    case 0:
    {
      const std::size_t at = below(n);
      what += "truncated to " + std::to_string(at) + " bytes; ";
      return bytes.substr(0, at);
    }
    case 1:
    {
      const std::size_t at = below(n), len = 1 + below(64);
      for (std::size_t i = at; i < std::min(n, at + len); ++i)
        bytes[i] = static_cast<char>(_random());
      what += "junk at byte " + std::to_string(at) + "; ";
      return bytes;
    }
    case 2:
    {
      const std::size_t at = below(n), len = 1 + below(4096);
      for (std::size_t i = at; i < std::min(n, at + len); ++i)
        bytes[i] = 0;
      what += "zeros at byte " + std::to_string(at) + "; ";
      return bytes;
    }
    default:
    {
      const std::size_t at = below(n), len = 1 + below(512);
      what += "cut " + std::to_string(len) + " bytes at " + std::to_string(at) +
              "; ";
      return bytes.erase(at, len);
    }
    }
  }

private:
  std::string mutate_once(const std::string& text, std::string& what)
  {
    std::vector<std::string> lines;
    std::stringstream in(text);
    for (std::string l; std::getline(in, l);)
      lines.push_back(l);
    if (lines.empty())
      lines.push_back("");
    const std::size_t i = below(lines.size()), j = below(lines.size());
    static const std::vector<std::string> values = {
        "nan",
        "+inf",
        "-inf",
        "1e308",
        "-1e308",
        "1e-320",
        "0",
        "-0.0",
        "-1",
        "9223372036854775807",
        "-9223372036854775808",
        "99999999999999999999",
        "0x7fffffff",
        "1_000",
        "true",
        "\"\"",
        "\"text\"",
        "\"\\u0000\"",
        "\"\xf0\x9f\x98\x80\xe2\x9c\x93\"",
        "[]",
        "[1, \"a\"]",
        "[[1], [2]]",
        "{}",
        "{ a = 1 }",
        "1979-05-27T07:32:00Z",
        "07:32:00",
        "\"\"\"\nmulti\nline\"\"\"",
        "[1e300, -1e300, nan]",
        "\"/dev/zero\"",
        "\"../../../../../../etc/passwd\"",
        "\"base\"",
        "\"missing.toml\"",
        "\"/\"",
        "2.5",
        "-3",
        "1e-30"};
    static const std::vector<std::string> junk_lines = {
        "[boundary.nowhere]",
        "[solid.youngs_modulus]\nfluid = 1.0",
        "[boundary.inlet]\ntype = \"fsi\"",
        "unknown_key = 1",
        "[[qoi.point_probe]]\nname = \"p\"\nx = [0, 0]",
        "[case]\nname = 5",
        "[case]\nextends = \"missing.toml\"",
        "[mesh]\nfamily = \"file\"",
        "[physics]\nfluid = false\nsolid = false",
        "\xef\xbb\xbf",
        "k\xff\xfe = 1",
        "[\xe2\x9c\x93]",
        "x = \"\xed\xa0\x80\"",
        "[time]\ndt = 1e-300",
        "[output]\ndirectory = \"/proc/none\"",
        "[qoi]\nwindow = [2.0, 1.0]",
        "a.b.c.d.e.f.g = 1",
        "[petsc.fluid_]\nksp_type = \"nonsense\""};
    std::string& l = lines[i];
    switch (below(9))
    {
    case 0:
      what += "delete line " + std::to_string(i + 1) + "; ";
      lines.erase(lines.begin() + i);
      break;
    case 1:
      what += "duplicate line " + std::to_string(i + 1) + "; ";
      lines.insert(lines.begin() + i, l);
      break;
    case 2:
      what += "swap lines " + std::to_string(i + 1) + " and " +
              std::to_string(j + 1) + "; ";
      std::swap(lines[i], lines[j]);
      break;
    case 3:
    {
      const std::size_t at = below(l.size() + 1);
      const char c = static_cast<char>(_random());
      what += "byte " + std::to_string(static_cast<unsigned char>(c)) +
              " into line " + std::to_string(i + 1) + "; ";
      if (at < l.size() && below(2))
        l[at] = c;
      else
        l.insert(l.begin() + at, c);
      break;
    }
    case 4:
    case 5:
    case 6:
    {
      // A new value for a key: another type, an extreme number.
      const auto eq = l.find('=');
      const std::string v = pick(values);
      what += "line " + std::to_string(i + 1) + " value -> " + v + "; ";
      if (eq != std::string::npos)
        l = l.substr(0, eq + 1) + " " + v;
      else
        l += " = " + v;
      break;
    }
    case 7:
    {
      const std::string& junk = pick(junk_lines);
      what += "insert '" + junk.substr(0, 30) + "' at line " +
              std::to_string(i + 1) + "; ";
      lines.insert(lines.begin() + i, junk);
      break;
    }
    default:
      what += "cut line " + std::to_string(i + 1) + " short; ";
      l = l.substr(0, below(l.size() + 1));
    }
    std::string out;
    for (auto& x : lines)
      out += x + "\n";
    return out;
  }

  std::mt19937_64 _random;
};

//-----------------------------------------------------------------------------
// The inputs

/// The shipped case files, copied into `dir` with the layout their
/// `extends` chains expect.
void copy_cases(const fs::path& dir)
{
  fs::create_directories(dir / "base");
  for (auto& e : fs::directory_iterator(source_dir / "cases"))
    if (e.path().extension() == ".toml")
      fs::copy_file(e.path(), dir / e.path().filename(),
                    fs::copy_options::overwrite_existing);
  for (auto& e : fs::directory_iterator(source_dir / "cases" / "base"))
    fs::copy_file(e.path(), dir / "base" / e.path().filename(),
                  fs::copy_options::overwrite_existing);
}

/// Mutated case files at `run --dry-run`: each in its own folder with a
/// copy of cases/, one file of the chain mutated.
std::vector<Input> case_inputs(Mutator& m, int count)
{
  std::vector<std::string> tops;
  for (auto& e : fs::directory_iterator(source_dir / "cases"))
    if (e.path().extension() == ".toml")
      tops.push_back(e.path().filename().string());
  std::sort(tops.begin(), tops.end());
  // A top-level case through which each base file is read.
  const std::vector<std::pair<std::string, std::string>> bases = {
      {"base/aneurysm_common.toml", "R2_rigid.toml"},
      {"base/aneurysm_fsi.toml", "R1.toml"},
      {"base/aneurysm_rigid.toml", "S_bleb_rigid.toml"},
      {"base/pressure_wave.toml", "pressure_wave_M.toml"}};
  static const std::vector<std::string> overrides = {
      "time.dt=-1",
      "=",
      "...=1",
      "time.dt=[",
      "mesh.level=\x01",
      "case.extends=missing.toml",
      "fluid=1",
      "fluid.density.x=1",
      "boundary.inlet.waveform.kind=csv",
      "time.t_end=nan",
      "coupling.max_iterations=99999999999",
      "output.fields=[\"nothing\"]"};

  std::vector<Input> inputs;
  for (int k = 0; k < count; ++k)
  {
    const std::string id = "case" + std::to_string(k);
    const fs::path dir = work / "cases" / id;
    copy_cases(dir);
    std::string target = m.pick(tops), mutated = target;
    if (m.below(4) == 0)
    {
      const auto& b = m.pick(bases);
      mutated = b.first;
      target = b.second;
    }
    std::string what = mutated + ": ";
    write_file(dir / mutated, m.mutate_toml(read_file(dir / mutated), what));
    Input in{what, {"run", (dir / target).string(), "--dry-run"}, id};
    if (m.below(5) == 0)
    {
      const std::string o = m.pick(overrides);
      in.args.push_back("--set");
      in.args.push_back(o);
      in.description += " --set " + o;
    }
    inputs.push_back(in);
  }

  // Hand-made hostile files, the same every run.
  const fs::path dir = work / "cases" / "special";
  copy_cases(dir);
  auto special = [&](const std::string& name, const std::string& text)
  {
    write_file(dir / name, text);
    inputs.push_back({"special " + name,
                      {"run", (dir / name).string(), "--dry-run"},
                      "special/"});
  };
  auto repeat = [](const std::string& s, int n)
  {
    std::string r;
    for (int i = 0; i < n; ++i)
      r += s;
    return r;
  };
  std::mt19937_64 bytes(7);
  std::string junk(4096, '\0');
  for (char& c : junk)
    c = static_cast<char>(bytes());
  special("empty.toml", "");
  special("comment.toml", "# nothing\n");
  special("junk.toml", junk);
  special("nul.toml", std::string("[case]\nname = \"a\0b\"\n", 21));
  special("crlf_bom.toml", "\xef\xbb\xbf[case]\r\nextends = "
                           "\"base/aneurysm_rigid.toml\"\r\n");
  special("deep_array.toml",
          "a = " + repeat("[", 100000) + repeat("]", 100000) + "\n");
  special("deep_inline.toml",
          "a = " + repeat("{b = ", 20000) + "1" + repeat("}", 20000) + "\n");
  special("deep_header.toml", "[x" + repeat(".x", 100000) + "]\n");
  special("deep_dotted.toml", "x" + repeat(".x", 100000) + " = 1\n");
  special("deep_inline_key.toml", "a = {x" + repeat(".x", 100000) + " = 1}\n");
  special("long_string.toml", "s = \"" + std::string(5 << 20, 'a') + "\"\n");
  special("many_keys.toml",
          [&]
          {
            std::string s;
            for (int i = 0; i < 100000; ++i)
            {
              const std::string n = std::to_string(i);
              s.append("k").append(n).append(" = ").append(n).append("\n");
            }
            return s;
          }());
  special("extends_missing.toml", "[case]\nextends = \"missing.toml\"\n");
  special("extends_self.toml", "[case]\nextends = \"extends_self.toml\"\n");
  special("cycle_a.toml", "[case]\nextends = \"cycle_b.toml\"\n");
  write_file(dir / "cycle_b.toml", "[case]\nextends = \"./cycle_a.toml\"\n");
  special("extends_folder.toml", "[case]\nextends = \"base\"\n");
  special("extends_empty.toml", "[case]\nextends = \"\"\n");
  special("extends_zero.toml", "[case]\nextends = \"/dev/zero\"\n");
  special("extends_junk.toml", "[case]\nextends = \"junk.toml\"\n");
  special("extends_number.toml", "[case]\nextends = 3\n");
  special("case_not_table.toml", "case = 5\n");
  special("case_array.toml", "[[case]]\nextends = \"R2.toml\"\n");
  for (int i = 0; i < 40; ++i)
    write_file(dir / ("chain" + std::to_string(i) + ".toml"),
               "[case]\nextends = \"chain" + std::to_string(i + 1) +
                   ".toml\"\n");
  special("chain40.toml", "[case]\nextends = \"chain0.toml\"\n");
  special("unknown_tags.toml",
          "[case]\nextends = \"base/aneurysm_rigid.toml\"\n"
          "[boundary.wall]\ntype = \"no_slip\"\n"
          "[solid.youngs_modulus]\nsac = 1.0\n");
  return inputs;
}

/// A damaged copy of the domain `stem` in its own folder: `edit` changes
/// the files; the command is `info <folder>/tube.xdmf`.
Input domain_input(const fs::path& stem, const std::string& id,
                   const std::string& what,
                   const std::function<void(const fs::path&)>& edit)
{
  const fs::path dir = work / "meshes" / id;
  fs::create_directories(dir);
  for (const char* suffix : {".xdmf", ".h5", ".mesh.toml"})
    fs::copy_file(stem.string() + suffix, dir / ("tube" + std::string(suffix)),
                  fs::copy_options::overwrite_existing);
  edit(dir / "tube");
  return {what, {"info", (dir / "tube.xdmf").string()}, id};
}

fs::path with(const fs::path& stem, const char* suffix)
{
  return stem.string() + suffix;
}

/// Replace an HDF5 dataset by another of the given shape and type, filled
/// with the leading values of the old one (or `fill` if the old runs out).
void reshape_dataset(const fs::path& h5, const std::string& path,
                     std::vector<hsize_t> dims, bool as_float, double fill)
{
  hid_t f = H5Fopen(h5.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  hid_t d = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
  hid_t space = H5Dget_space(d);
  std::vector<double> old(H5Sget_simple_extent_npoints(space));
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, old.data());
  H5Sclose(space);
  H5Dclose(d);
  H5Ldelete(f, path.c_str(), H5P_DEFAULT);
  hsize_t n = 1;
  for (hsize_t x : dims)
    n *= x;
  std::vector<double> data(n, fill);
  std::copy_n(old.begin(), std::min<std::size_t>(n, old.size()), data.begin());
  hid_t s = H5Screate_simple(dims.size(), dims.data(), nullptr);
  hid_t type = as_float ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64;
  d = H5Dcreate2(f, path.c_str(), type, s, H5P_DEFAULT, H5P_DEFAULT,
                 H5P_DEFAULT);
  H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
  H5Dclose(d);
  H5Sclose(s);
  H5Fclose(f);
}

std::string replace_all(std::string s, const std::string& from,
                        const std::string& to)
{
  for (auto at = s.find(from); at != std::string::npos;
       at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
  return s;
}

/// Damaged meshes at `info`: byte damage to each file of a domain, XDMF
/// edits, datasets of the wrong shape and type, consistent files that
/// describe broken meshes, and damaged gmsh files.
std::vector<Input> mesh_inputs(Mutator& m, const DomainMeshes& domain,
                               const TetMesh& whole)
{
  const fs::path stem = work / "meshes" / "pristine" / "tube";
  write_domain(stem, domain);
  std::vector<Input> inputs;
  int n = 0;
  auto id = [&] { return "mesh" + std::to_string(n++); };

  for (int k = 0; k < 24; ++k)
  {
    const char* suffix = k % 3 == 0   ? ".xdmf"
                         : k % 3 == 1 ? ".h5"
                                      : ".mesh.toml";
    std::string what = std::string("tube") + suffix + ": ";
    const std::string bytes = read_file(with(stem, suffix));
    std::string damaged = std::string(suffix) == ".mesh.toml"
                              ? m.mutate_toml(bytes, what)
                              : m.damage_bytes(bytes, what);
    inputs.push_back(domain_input(stem, id(), what,
                                  [&](const fs::path& s)
                                  { write_file(with(s, suffix), damaged); }));
  }
  for (int k = 0; k < 10; ++k)
  {
    // Several blows to the HDF5 file at once.
    std::string what = "tube.h5: ";
    std::string bytes = read_file(with(stem, ".h5"));
    for (int j = 0; j < 3; ++j)
      bytes = m.damage_bytes(bytes, what);
    inputs.push_back(domain_input(stem, id(), what,
                                  [&](const fs::path& s)
                                  { write_file(with(s, ".h5"), bytes); }));
  }
  for (const char* suffix : {".xdmf", ".h5", ".mesh.toml"})
  {
    inputs.push_back(domain_input(stem, id(), std::string("empty ") + suffix,
                                  [&](const fs::path& s)
                                  { write_file(with(s, suffix), ""); }));
    inputs.push_back(domain_input(stem, id(), std::string("missing ") + suffix,
                                  [&](const fs::path& s)
                                  { fs::remove(with(s, suffix)); }));
  }

  // XDMF text edits: shapes, types, paths, references.
  const std::string xdmf = read_file(with(stem, ".xdmf"));
  const std::string nc = std::to_string(domain.fluid.num_cells());
  const std::vector<std::pair<std::string, std::string>> edits = {
      {"Dimensions=\"" + nc + " 4\"", "Dimensions=\"" + nc + " 3\""},
      {"Dimensions=\"" + nc + " 4\"", "Dimensions=\"99999999999 4\""},
      {"Dimensions=\"" + nc + " 4\"", "Dimensions=\"-1 4\""},
      {"Dimensions=\"" + nc + " 4\"", "Dimensions=\"0 4\""},
      {"Dimensions=\"" + nc + " 4\"", "Dimensions=\"" + nc + "\""},
      {"NumberOfElements=\"" + nc + "\"", "NumberOfElements=\"7\""},
      {"NumberType=\"Int\"", "NumberType=\"Float\""},
      {"Precision=\"8\"", "Precision=\"3\""},
      {"TopologyType=\"Tetrahedron\"", "TopologyType=\"Hexahedron\""},
      {"TopologyType=\"Tetrahedron\"", "TopologyType=\"Mixed\""},
      {"TopologyType=\"Triangle\"", "TopologyType=\"Tetrahedron\""},
      {"GeometryType=\"XYZ\"", "GeometryType=\"XY\""},
      {"Format=\"HDF\"", "Format=\"XML\""},
      {"Format=\"HDF\"", "Format=\"Binary\""},
      {"tube.h5:", "nowhere.h5:"},
      {"tube.h5:", "/etc/passwd:"},
      {"/Mesh/fluid/topology", "/Mesh/fluid/none"},
      {"/Mesh/fluid/geometry", "/MeshTags/fluid_cells/values"},
      {"Grid Name=\"fluid\"", "Grid Name=\"other\""},
      {"Grid Name=\"fluid_facets\"", "Grid Name=\"x\""},
      {"xpointer(", "xpointer(/nothing"},
      {"<Domain>", "<Domain><Domain>"},
      {"</Xdmf>", ""},
      {"<?xml", "<!DOCTYPE x [<!ENTITY a \"aaaaaaaaaa\"><!ENTITY b "
                "\"&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;\">]><?xml"},
  };
  for (auto& [from, to] : edits)
    inputs.push_back(domain_input(
        stem, id(), "tube.xdmf: '" + from + "' -> '" + to + "'",
        [&](const fs::path& s)
        { write_file(with(s, ".xdmf"), replace_all(xdmf, from, to)); }));

  // Datasets that disagree with the XDMF in shape or type.
  const std::int64_t cells = domain.fluid.num_cells();
  const std::int64_t nodes = domain.fluid.num_nodes();
  struct Reshape
  {
    std::string path;
    std::vector<hsize_t> dims;
    bool as_float;
  };
  const std::vector<Reshape> reshapes = {
      {"/Mesh/fluid/topology", {hsize_t(cells), 3}, false},
      {"/Mesh/fluid/topology", {hsize_t(4 * cells)}, false},
      {"/Mesh/fluid/topology", {hsize_t(cells / 2), 4}, false},
      {"/Mesh/fluid/topology", {hsize_t(cells), 4}, true},
      {"/Mesh/fluid/geometry", {hsize_t(nodes), 2}, true},
      {"/Mesh/fluid/geometry", {hsize_t(nodes / 3), 3}, true},
      {"/Mesh/fluid/geometry", {hsize_t(nodes), 3}, false},
      {"/MeshTags/fluid_cells/values", {hsize_t(cells / 2), 1}, false},
      {"/MeshTags/fluid_facets/topology",
       {hsize_t(domain.fluid.num_facets()), 2},
       false},
      {"/Mesh/fluid/topology", {0, 4}, false},
  };
  for (auto& r : reshapes)
  {
    std::string shape;
    for (hsize_t d : r.dims)
      shape += std::to_string(d) + " ";
    inputs.push_back(domain_input(
        stem, id(),
        "tube.h5: " + r.path + " reshaped to (" + shape + ")" +
            (r.as_float ? " float" : " int"),
        [&](const fs::path& s)
        { reshape_dataset(with(s, ".h5"), r.path, r.dims, r.as_float, 0); }));
  }

  // Consistent files describing broken meshes.
  auto broken = [&](const std::string& what,
                    const std::function<void(DomainMeshes&)>& change)
  {
    DomainMeshes d = domain;
    change(d);
    const std::string i = id();
    const fs::path dir = work / "meshes" / i;
    write_domain(dir / "tube", d);
    inputs.push_back({what, {"info", (dir / "tube.xdmf").string()}, i});
  };
  const double nan = std::nan("");
  broken("no fluid cells", [](DomainMeshes& d)
         { d.fluid.cells.clear(), d.fluid.cell_tags.clear(); });
  broken("no cells at all", [](DomainMeshes& d)
         { d.fluid = {}, d.solid = {}, d.num_interface_nodes = 0; });
  broken("a cell referencing a missing node",
         [](DomainMeshes& d) { d.fluid.cells[5] = d.fluid.num_nodes() + 10; });
  broken("a cell referencing node -1",
         [](DomainMeshes& d) { d.fluid.cells[2] = -1; });
  broken("a cell referencing node 2^40",
         [](DomainMeshes& d) { d.solid.cells[7] = std::int64_t(1) << 40; });
  broken("a NaN coordinate", [&](DomainMeshes& d) { d.fluid.x[4] = nan; });
  broken("all coordinates NaN", [&](DomainMeshes& d)
         { std::fill(d.solid.x.begin(), d.solid.x.end(), nan); });
  broken("an infinite coordinate",
         [](DomainMeshes& d) { d.fluid.x[10] = -INFINITY; });
  broken("huge coordinates",
         [](DomainMeshes& d)
         {
           for (double& x : d.fluid.x)
             x *= 1e300;
         });
  broken("inverted cells",
         [](DomainMeshes& d)
         {
           for (std::size_t c = 0; c < d.fluid.cells.size(); c += 4)
             std::swap(d.fluid.cells[c], d.fluid.cells[c + 1]);
         });
  broken("a flat mesh (all z = 0)",
         [](DomainMeshes& d)
         {
           for (std::size_t i = 2; i < d.fluid.x.size(); i += 3)
             d.fluid.x[i] = 0;
         });
  broken("a cell with a repeated node",
         [](DomainMeshes& d) { d.fluid.cells[1] = d.fluid.cells[0]; });
  broken("unreferenced extra nodes",
         [](DomainMeshes& d) {
           d.fluid.x.insert(d.fluid.x.end(), {1e3, 1e3, 1e3, 2e3, 2e3, 2e3});
         });
  broken("unknown cell tag 99",
         [](DomainMeshes& d) { d.fluid.cell_tags[0] = 99; });
  broken("negative facet tag",
         [](DomainMeshes& d) { d.fluid.facet_tags[0] = -7; });
  broken("a facet that is no cell's face",
         [](DomainMeshes& d)
         {
           d.fluid.facets[0] = d.fluid.cells[0],
           d.fluid.facets[1] = d.fluid.cells[5],
           d.fluid.facets[2] = d.fluid.cells[10];
         });
  broken("a facet referencing a missing node",
         [](DomainMeshes& d) { d.fluid.facets[4] = d.fluid.num_nodes() + 3; });
  broken("more interface nodes than nodes", [](DomainMeshes& d)
         { d.num_interface_nodes = d.fluid.num_nodes() * 5; });
  broken("fewer cell tags than cells",
         [](DomainMeshes& d) { d.fluid.cell_tags.resize(3); });
  broken("interface nodes but no solid", [](DomainMeshes& d) { d.solid = {}; });

  // gmsh files: the tiny tube as .msh, damaged.
  const fs::path msh = work / "meshes" / "pristine" / "tube.msh";
  meshing::write_gmsh(whole, msh);
  const std::string msh_text = read_file(msh);
  auto msh_input = [&](const std::string& what, const std::string& text)
  {
    const std::string i = id();
    const fs::path f = work / "meshes" / i / "tube.msh";
    write_file(f, text);
    inputs.push_back({what, {"info", f.string()}, i});
  };
  for (int k = 0; k < 12; ++k)
  {
    std::string what = "tube.msh: ";
    msh_input(what, k % 2 ? m.damage_bytes(msh_text, what)
                          : m.mutate_toml(msh_text, what));
    inputs.back().description = what;
  }
  msh_input("tube.msh: empty", "");
  msh_input("tube.msh: nan coordinates", replace_all(msh_text, "0.5 ", "nan "));
  msh_input("tube.msh: no physical names",
            msh_text.substr(0, msh_text.find("$PhysicalNames")) +
                msh_text.substr(msh_text.find("$EndPhysicalNames") + 18));
  return inputs;
}
} // namespace

TEST(FuzzInputs, HostileFilesAreRejectedCleanly)
{
  int rank;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank != 0)
    return;
  const auto start = std::chrono::steady_clock::now();
  fs::remove_all(work);
  Mutator m(20261212);
  std::vector<Input> inputs = case_inputs(m, 200);
  const std::size_t num_case_inputs = inputs.size();

  // The tiny tube (a few thousand cells) as a domain and as a gmsh file.
  meshing::TubeGeometry g;
  const TetMesh whole = meshing::mesh_tube(g, meshing::tube_sizes("tiny"));
  const DomainMeshes domain = split_fluid_solid(whole);
  for (Input& in : mesh_inputs(m, domain, whole))
    inputs.push_back(in);

  const std::vector<Outcome> outcomes = run_all(inputs, 2);
  int accepted = 0, rejected = 0, bad = 0;
  for (std::size_t i = 0; i < inputs.size(); ++i)
  {
    const std::string why = verdict(inputs[i], outcomes[i]);
    accepted += why.empty() && outcomes[i].code == 0;
    rejected += why.empty() && outcomes[i].code == 2;
    if (why.empty())
      continue;
    ++bad;
    std::string args;
    for (auto& a : inputs[i].args)
      args.append(" ").append(a.substr(0, 200));
    ADD_FAILURE() << why << "\n  input: " << inputs[i].description
                  << "\n  command: anxfsi" << args
                  << "\n  output: " << outcomes[i].output.substr(0, 2000);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  std::cout << inputs.size() << " hostile inputs (" << num_case_inputs
            << " case files at run --dry-run, "
            << inputs.size() - num_case_inputs
            << " meshes at info): " << accepted << " accepted, " << rejected
            << " rejected with a message, " << bad << " failures, in "
            << seconds << " s\n";
  EXPECT_GE(num_case_inputs, 200u);
}
