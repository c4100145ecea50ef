// Reading a study file into its list of cases.
#include "anxfsi/study/study_file.h"
#include "anxfsi/config/case_config.h"
#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <unistd.h>

namespace anxfsi::study
{
namespace
{
namespace fs = std::filesystem;
using config::ConfigError;
using config::TableReader;

std::string location(const toml::node& n, const std::string& file)
{
  const auto& src = n.source();
  return (src.path && !src.path->empty() ? *src.path : file) + ":" +
         std::to_string(src.begin.line) + ":" +
         std::to_string(src.begin.column);
}

toml::table parse_study_toml(const fs::path& file)
{
  std::ifstream in(file);
  if (!in)
    throw ConfigError(file.string() + ": cannot open the study file");
  std::stringstream text;
  text << in.rdbuf();
  try
  {
    return toml::parse(text.str(), file.string());
  }
  catch (const toml::parse_error& e)
  {
    std::ostringstream s;
    s << file.string() << ":" << e.source().begin.line << ":"
      << e.source().begin.column << ": TOML syntax error: " << e.description();
    throw ConfigError(s.str());
  }
}

/// One varied key of a [grid.vary] table: its override texts (TOML values)
/// and the short labels that go into case names.
struct Variation
{
  std::string key;
  std::vector<std::string> values, labels;
  std::pair<int, int> at; ///< line and column in the file
};

/// Shortest text that reads back as the same double: 350000, 0.35, 1e-05.
std::string shortest(double d)
{
  char text[32];
  return std::string(text, std::to_chars(text, text + sizeof(text), d).ptr);
}

std::string label(const toml::node& v)
{
  if (auto str = v.value_exact<std::string>())
    return *str;
  if (auto d = v.value_exact<double>())
    return shortest(*d);
  if (auto i = v.value_exact<std::int64_t>())
    return std::to_string(*i);
  return *v.value_exact<bool>() ? "true" : "false";
}

std::string toml_value(const toml::node& v)
{
  if (auto str = v.value_exact<std::string>())
  {
    std::string quoted = "\"";
    for (char ch : *str)
      quoted +=
          ch == '"' || ch == '\\' ? std::string("\\") + ch : std::string(1, ch);
    return quoted + "\"";
  }
  return label(v);
}

/// Flatten [grid.vary] (quoted dotted keys or nested tables) into
/// variations, in file order.
void read_variations(const toml::table& t, const std::string& prefix,
                     const std::string& file, std::vector<Variation>& out)
{
  for (auto& [k, v] : t)
  {
    const std::string key =
        (prefix.empty() ? "" : prefix + ".") + std::string(k.str());
    if (const toml::table* sub = v.as_table())
    {
      read_variations(*sub, key, file, out);
      continue;
    }
    const toml::array* a = v.as_array();
    if (!a || a->empty())
      throw ConfigError(location(v, file) + ": " + key +
                        ": expected a non-empty array of values");
    Variation var{
        key, {}, {}, {v.source().begin.line, v.source().begin.column}};
    for (const toml::node& e : *a)
    {
      if (!(e.is_number() || e.is_string() || e.is_boolean()))
        throw ConfigError(location(e, file) + ": " + key +
                          ": every value must be a number, a string or a "
                          "boolean");
      var.values.push_back(toml_value(e));
      var.labels.push_back(label(e));
    }
    out.push_back(std::move(var));
  }
}

/// Folder-safe case name.
std::string sanitise(std::string name)
{
  for (char& ch : name)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' ||
          ch == '_' || ch == '.' || ch == '+'))
      ch = '_';
  return name;
}

int positive_integer(TableReader& r, const std::string& key, int fallback)
{
  const std::int64_t v = r.integer(key, fallback);
  if (v < 1)
    r.fail(key, "must be >= 1");
  return static_cast<int>(v);
}

class StudyBuilder
{
public:
  StudyBuilder(Study& study, std::vector<std::string> common)
      : _study(study), _common(std::move(common))
  {
  }

  /// Parse the case (a bad one fails here, naming its own file) and add it.
  void add(TableReader& entry, const std::string& file_key,
           const std::string& file, std::vector<std::string> overrides,
           const std::string& name, const std::string& suffix, int ranks)
  {
    StudyCase sc;
    sc.case_file = fs::absolute(_study.file.parent_path() / file);
    if (!fs::exists(sc.case_file))
      entry.fail(file_key,
                 "case file " + sc.case_file.string() + " does not exist");
    sc.case_file = fs::canonical(sc.case_file);
    sc.overrides = _common;
    sc.overrides.insert(sc.overrides.end(), overrides.begin(), overrides.end());
    sc.ranks = ranks;
    sc.where = entry.file() + " " + entry.prefix();
    config::Case c;
    try
    {
      c = config::parse_case(sc.case_file, sc.overrides);
    }
    catch (const ConfigError& e)
    {
      throw ConfigError(std::string(e.what()) + " (in study entry " + sc.where +
                        ")");
    }
    sc.name = sanitise(name.empty() ? c.name + suffix : name + suffix);
    if (!_names.insert(sc.name).second)
      entry.fail(entry.has("name") ? "name" : file_key,
                 "case name \"" + sc.name +
                     "\" is used twice (give [[case]] entries a name)");
    sc.output = _study.output / sc.name;
    sc.dt = c.time.dt;
    sc.t_end = c.time.t_end;
    sc.effective_toml = config::to_toml(c);
    _study.cases.push_back(std::move(sc));
  }

private:
  Study& _study;
  std::vector<std::string> _common;
  std::set<std::string> _names;
};

/// [study]: the name, output, parallel and launcher into `s`; the default
/// ranks and the common overrides returned.
struct StudyHead
{
  int ranks = 1;
  std::vector<std::string> common;
};

StudyHead read_head(TableReader& r, const fs::path& file, Study& s)
{
  TableReader head = r.table("study");
  s.name = head.string("name", file.stem().string());
  s.output = fs::absolute(head.string("output", "results/" + s.name));
  StudyHead h;
  h.ranks = positive_integer(head, "ranks", 1);
  s.parallel = positive_integer(head, "parallel", 1);
  s.launcher = head.strings("launcher", {});
  h.common = head.strings("set", {});
  head.finish();
  return h;
}

/// The [[case]] entries.
void add_listed_cases(TableReader& r, StudyBuilder& builder, int ranks)
{
  for (TableReader e : r.tables("case"))
  {
    const std::string case_file = e.string("file");
    const std::string name = e.string("name", "");
    const std::vector<std::string> sets = e.strings("set", {});
    const int case_ranks = positive_integer(e, "ranks", ranks);
    e.finish();
    builder.add(e, "file", case_file, sets, name, "", case_ranks);
  }
}

/// The varied keys of one [[grid]] (`grid`, its TOML table), in the
/// file's order.
std::vector<Variation> grid_variations(TableReader& g, const toml::table& grid,
                                       const fs::path& file)
{
  std::vector<Variation> vary;
  if (!g.has("vary"))
    return vary;
  const toml::node* v = grid.get("vary");
  if (!v->is_table())
    g.fail("vary", "expected a table of key = [values]");
  read_variations(*v->as_table(), "", file.string(), vary);
  // toml++ tables iterate in key order; the file's order is the user's.
  std::sort(vary.begin(), vary.end(),
            [](const Variation& a, const Variation& b) { return a.at < b.at; });
  return vary;
}

/// Every combination of the variations, the last key varying fastest:
/// `add(overrides, case-name suffix)` for each.
template <typename Add>
void for_each_combination(const std::vector<Variation>& vary,
                          const std::vector<std::string>& sets, Add add)
{
  std::vector<std::size_t> at(vary.size(), 0);
  while (true)
  {
    std::vector<std::string> o = sets;
    std::string suffix;
    for (std::size_t k = 0; k < vary.size(); ++k)
    {
      o.push_back(vary[k].key + "=" + vary[k].values[at[k]]);
      const std::string& key = vary[k].key;
      suffix += '_';
      suffix += key.substr(key.rfind('.') + 1);
      suffix += '-';
      suffix += vary[k].labels[at[k]];
    }
    add(o, suffix);
    std::size_t k = vary.size();
    while (k > 0 && ++at[k - 1] == vary[k - 1].values.size())
      at[--k] = 0;
    if (k == 0)
      break;
  }
}

/// The [[grid]] entries (`grids`, their TOML array; null if none): each
/// file with every combination of the varied values.
void add_grid_cases(TableReader& r, const toml::array* grids,
                    const fs::path& file, StudyBuilder& builder, int ranks)
{
  std::size_t g_index = 0;
  for (TableReader g : r.tables("grid"))
  {
    const std::vector<std::string> files = g.strings("files", {});
    if (files.empty())
      g.fail("files", "a [[grid]] needs a non-empty files = [...]");
    const std::vector<std::string> sets = g.strings("set", {});
    const int grid_ranks = positive_integer(g, "ranks", ranks);
    const std::vector<Variation> vary =
        grid_variations(g, *grids->get(g_index)->as_table(), file);
    g.finish();
    ++g_index;
    for (const std::string& f : files)
      for_each_combination(
          vary, sets,
          [&](const std::vector<std::string>& o, const std::string& suffix)
          { builder.add(g, "files", f, o, "", suffix, grid_ranks); });
  }
}

/// [slurm]: the settings of `anxfsi study --emit slurm`.
void read_slurm(TableReader& r, SlurmSettings& slurm)
{
  TableReader t = r.table("slurm");
  slurm.partition = t.string("partition", slurm.partition);
  slurm.time = t.string("time", slurm.time);
  slurm.account = t.string("account", slurm.account);
  slurm.launcher = t.strings("launcher", slurm.launcher);
  slurm.directives = t.strings("directives", {});
  slurm.setup = t.strings("setup", {});
  slurm.python = t.string("python", slurm.python);
  t.finish();
}
} // namespace

long StudyCase::steps() const { return dt > 0 ? std::lround(t_end / dt) : 0; }

Study read_study(const fs::path& file,
                 const std::vector<std::string>& overrides)
{
  toml::table root = parse_study_toml(file);
  Study s;
  s.file = fs::absolute(file);
  TableReader r(&root, "", file.string());
  const StudyHead head = read_head(r, file, s);
  std::vector<std::string> common = head.common;
  common.insert(common.end(), overrides.begin(), overrides.end());
  StudyBuilder builder(s, common);
  add_listed_cases(r, builder, head.ranks);
  add_grid_cases(r, root["grid"].as_array(), file, builder, head.ranks);
  read_slurm(r, s.slurm);
  r.finish();
  if (s.cases.empty())
    throw ConfigError(file.string() +
                      ": the study names no case (add [[case]] or [[grid]])");
  return s;
}

void set_output(Study& study, const fs::path& output)
{
  study.output = fs::absolute(output);
  for (StudyCase& c : study.cases)
    c.output = study.output / c.name;
}

std::vector<std::string> launcher_command(const Study& study,
                                          const StudyCase& c)
{
  std::vector<std::string> line = study.launcher;
  if (line.empty())
  {
    if (c.ranks == 1)
      return {};
    // Concurrent mpiruns must not pin their ranks to the same cores.
    line = {"mpirun", "--bind-to", "none", "--oversubscribe"};
    if (geteuid() == 0)
      line.push_back("--allow-run-as-root");
    line.insert(line.end(), {"-n", "{ranks}"});
  }
  return with_ranks(std::move(line), c.ranks);
}

std::vector<std::string> with_ranks(std::vector<std::string> line, int ranks)
{
  for (std::string& token : line)
    for (auto at = token.find("{ranks}"); at != std::string::npos;
         at = token.find("{ranks}"))
      token.replace(at, 7, std::to_string(ranks));
  return line;
}
} // namespace anxfsi::study
