// Typed, validated access to one TOML table of a case file.
#include "anxfsi/core/table_reader.h"
#include <cctype>
#include <cmath>
#include <limits>
#include <sstream>

namespace anxfsi::config
{
TableReader::TableReader(const toml::table* table, std::string prefix,
                         std::string file, toml::table* effective,
                         std::set<std::string>* declared)
    : _table(table), _effective(effective), _declared(declared),
      _prefix(std::move(prefix)), _file(std::move(file))
{
}

void TableReader::declare(const std::string& key) const
{
  if (!_declared)
    return;
  // qoi.line_probe[0].name -> qoi.line_probe[].name
  std::string name;
  const std::string f = full(key);
  for (std::size_t i = 0; i < f.size(); ++i)
  {
    name += f[i];
    if (f[i] == '[')
      while (i + 1 < f.size() &&
             std::isdigit(static_cast<unsigned char>(f[i + 1])))
        ++i;
  }
  _declared->insert(name);
}

template <typename T>
void TableReader::record(const std::string& key, const T& value) const
{
  declare(key);
  if (!_effective)
    return;
  if constexpr (std::is_same_v<T, std::vector<double>> ||
                std::is_same_v<T, std::vector<std::string>>)
  {
    toml::array a;
    for (auto& v : value)
      a.push_back(v);
    _effective->insert_or_assign(key, std::move(a));
  }
  else
    _effective->insert_or_assign(key, value);
}

bool TableReader::has(const std::string& key) const
{
  return node(key) != nullptr;
}

const toml::node* TableReader::node(const std::string& key) const
{
  _read.insert(key);
  return _table ? _table->get(key) : nullptr;
}

std::string TableReader::full(const std::string& key) const
{
  return _prefix.empty() ? key : _prefix + "." + key;
}

std::string TableReader::where(const toml::node* n) const
{
  // Every node has a source: case files and their bases name their own
  // file (values inherited through [case] extends are moved, not copied:
  // a copy would lose it), and overrides are parsed from "--set KEY=VALUE"
  // (case_config.cpp), whose text is then the location.
  const toml::node* at = n ? n : _table;
  if (!at)
    return _file;
  const toml::source_region& source = at->source();
  const auto& path = source.path;
  if (path && path->rfind("--set", 0) == 0)
    return *path;
  if (source.begin.line == 0)
    return _file;
  std::ostringstream s;
  s << (path && !path->empty() ? *path : _file) << ":" << source.begin.line
    << ":" << source.begin.column;
  return s.str();
}

void TableReader::fail(const std::string& key, const std::string& what) const
{
  const toml::node* n = nullptr;
  if (_table && !key.empty())
    n = key.find('.') == std::string::npos ? _table->get(key)
                                           : _table->at_path(key).node();
  throw ConfigError(where(n) + ": " + full(key) + ": " + what);
}

void TableReader::wrong_type(const std::string& key,
                             const std::string& expected) const
{
  const toml::node* n = _table->get(key);
  std::ostringstream got;
  got << n->type();
  fail(key, "expected " + expected + ", got " + got.str());
}

double TableReader::number(const std::string& key, double fallback)
{
  if (has(key))
    return number(key);
  record(key, fallback);
  return fallback;
}

double TableReader::number(const std::string& key)
{
  const toml::node* n = node(key);
  if (!n)
    fail(key, "required number is missing");
  double v;
  if (auto f = n->value_exact<double>())
    v = *f;
  else if (auto i = n->value_exact<std::int64_t>())
    v = static_cast<double>(*i);
  else
    wrong_type(key, "a number");
  if (!std::isfinite(v))
    fail(key, "must be finite");
  record(key, v);
  return v;
}

std::int64_t TableReader::integer(const std::string& key, std::int64_t fallback)
{
  const toml::node* n = node(key);
  std::int64_t v = fallback;
  if (n)
  {
    auto i = n->value_exact<std::int64_t>();
    if (!i)
      wrong_type(key, "an integer");
    v = *i;
  }
  record(key, v);
  return v;
}

int TableReader::integer(const std::string& key, int fallback)
{
  const std::int64_t v = integer(key, static_cast<std::int64_t>(fallback));
  if (v < std::numeric_limits<int>::min() ||
      v > std::numeric_limits<int>::max())
    fail(key, "is out of range (got " + std::to_string(v) + ")");
  return static_cast<int>(v);
}

bool TableReader::boolean(const std::string& key, bool fallback)
{
  const toml::node* n = node(key);
  bool v = fallback;
  if (n)
  {
    auto b = n->value_exact<bool>();
    if (!b)
      wrong_type(key, "true or false");
    v = *b;
  }
  record(key, v);
  return v;
}

std::string TableReader::string(const std::string& key,
                                const std::string& fallback)
{
  if (has(key))
    return string(key);
  record(key, fallback);
  return fallback;
}

std::string TableReader::string(const std::string& key)
{
  const toml::node* n = node(key);
  if (!n)
    fail(key, "required string is missing");
  auto s = n->value_exact<std::string>();
  if (!s)
    wrong_type(key, "a string");
  record(key, *s);
  return *s;
}

std::string TableReader::choice(const std::string& key,
                                const std::string& fallback,
                                const std::vector<std::string>& choices)
{
  std::string v = string(key, fallback);
  for (auto& c : choices)
    if (c == v)
      return v;
  std::string list;
  for (auto& c : choices)
    list += (list.empty() ? "" : ", ") + ("\"" + c + "\"");
  fail(key, "\"" + v + "\" is not one of " + list);
}

std::vector<double> TableReader::numbers(const std::string& key,
                                         const std::vector<double>& fallback,
                                         std::size_t length)
{
  const toml::node* n = node(key);
  if (!n)
  {
    record(key, fallback);
    return fallback;
  }
  const toml::array* a = n->as_array();
  if (!a)
    wrong_type(key, "an array of numbers");
  std::vector<double> v;
  for (const toml::node& e : *a)
  {
    if (auto f = e.value_exact<double>())
      v.push_back(*f);
    else if (auto i = e.value_exact<std::int64_t>())
      v.push_back(static_cast<double>(*i));
    else
      fail(key, "every entry must be a number");
    if (!std::isfinite(v.back()))
      fail(key, "every entry must be finite");
  }
  if (length > 0 && v.size() != length)
    fail(key, "expected " + std::to_string(length) + " numbers, got " +
                  std::to_string(v.size()));
  record(key, v);
  return v;
}

std::vector<std::string>
TableReader::strings(const std::string& key,
                     const std::vector<std::string>& fallback)
{
  const toml::node* n = node(key);
  if (!n)
  {
    record(key, fallback);
    return fallback;
  }
  const toml::array* a = n->as_array();
  if (!a)
    wrong_type(key, "an array of strings");
  std::vector<std::string> v;
  for (const toml::node& e : *a)
  {
    auto s = e.value_exact<std::string>();
    if (!s)
      fail(key, "every entry must be a string");
    v.push_back(*s);
  }
  record(key, v);
  return v;
}

TableReader TableReader::table(const std::string& key)
{
  const toml::node* n = node(key);
  if (n && !n->is_table())
    wrong_type(key, "a table");
  toml::table* sub = nullptr;
  if (_effective)
  {
    auto [it, inserted] = _effective->insert(key, toml::table{});
    sub = it->second.as_table();
  }
  return TableReader(n ? n->as_table() : nullptr, full(key), _file, sub,
                     _declared);
}

std::vector<TableReader> TableReader::tables(const std::string& key)
{
  const toml::node* n = node(key);
  std::vector<TableReader> out;
  if (!n)
    return out;
  const toml::array* a = n->as_array();
  // `key = []` is none (a case drops the tables of the file it extends).
  if (a && a->empty())
  {
    if (_effective)
      _effective->insert_or_assign(key, toml::array{});
    return out;
  }
  if (!a || !a->is_array_of_tables())
    wrong_type(key, "an array of tables ([[" + full(key) + "]])");
  toml::array* effective = nullptr;
  if (_effective)
  {
    _effective->insert_or_assign(key, toml::array{});
    effective = _effective->get(key)->as_array();
    for (std::size_t i = 0; i < a->size(); ++i)
      effective->push_back(toml::table{});
  }
  for (std::size_t i = 0; i < a->size(); ++i)
    out.emplace_back(
        a->get(i)->as_table(), full(key) + "[" + std::to_string(i) + "]", _file,
        effective ? effective->get(i)->as_table() : nullptr, _declared);
  return out;
}

std::vector<std::string> TableReader::keys() const
{
  std::vector<std::string> k;
  if (_table)
    for (auto& [key, value] : *_table)
      k.emplace_back(key.str());
  return k;
}

double TableReader::positive(const std::string& key, double value) const
{
  if (!(value > 0))
    fail(key, "must be > 0 (got " + std::to_string(value) + ")");
  return value;
}

double TableReader::non_negative(const std::string& key, double value) const
{
  if (!(value >= 0))
    fail(key, "must be >= 0 (got " + std::to_string(value) + ")");
  return value;
}

double TableReader::in_range(const std::string& key, double value, double lo,
                             double hi) const
{
  if (!(value > lo && value < hi))
  {
    std::ostringstream s;
    s << "must lie in (" << lo << ", " << hi << ") (got " << value << ")";
    fail(key, s.str());
  }
  return value;
}

void TableReader::finish() const
{
  if (!_table)
    return;
  for (auto& [key, value] : *_table)
  {
    std::string k(key.str());
    if (_read.count(k))
      continue;
    // Point at the key itself, not at its value.
    std::string at = where(&value);
    const auto& src = key.source();
    if (src.begin.line > 0 && !(src.path && src.path->rfind("--set", 0) == 0))
      at = (src.path && !src.path->empty() ? *src.path : _file) + ":" +
           std::to_string(src.begin.line) + ":" +
           std::to_string(src.begin.column);
    throw ConfigError(at + ": " + full(k) + ": unknown key");
  }
}
} // namespace anxfsi::config
