// Typed, validated access to one TOML table of a case file: every error
// names the file, line and full key; keys nobody read are reported unknown.
// The solvers' parameter structs read their own sections through it.
#pragma once

#include "anxfsi/core/errors.h"
#include "anxfsi/core/parameter_error.h"
#include <functional>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <toml++/toml.h>
#include <type_traits>
#include <utility>
#include <vector>

namespace anxfsi::config
{
/// A case-file error. what() is "FILE:LINE:COL: KEY: problem".
class ConfigError : public InputError
{
public:
  using InputError::InputError;
};

/// Reads values from a toml::table under a dotted key prefix, checking type
/// and range, and remembering which keys were read so that `finish()` can
/// reject the rest as unknown (the usual cause: a typo).
class TableReader
{
public:
  /// @param[in] table the table (may be null: an absent section)
  /// @param[in] prefix dotted path of the table ("fluid.carreau_yasuda")
  /// @param[in] file the case file's name, for messages
  /// @param[in] effective where the values read (defaults included) are
  /// recorded: the effective configuration (may be null)
  /// @param[in] declared where the full name of every key asked for (set
  /// or not) is collected, array elements as `name[]` (may be null)
  TableReader(const toml::table* table, std::string prefix, std::string file,
              toml::table* effective = nullptr,
              std::set<std::string>* declared = nullptr);

  /// True if the table was present in the file.
  bool present() const { return _table != nullptr; }
  /// True if `key` is set.
  bool has(const std::string& key) const;

  double number(const std::string& key, double fallback);
  double number(const std::string& key); ///< required
  std::int64_t integer(const std::string& key, std::int64_t fallback);
  /// An integer that must fit an int (no silent narrowing).
  int integer(const std::string& key, int fallback);
  bool boolean(const std::string& key, bool fallback);
  std::string string(const std::string& key, const std::string& fallback);
  std::string string(const std::string& key); ///< required
  /// A string that must be one of `choices`.
  std::string choice(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& choices);
  /// One of the named values of an enumeration: `choices` pairs each
  /// case-file name with its value; `fallback` must be one of them.
  template <typename E>
  requires std::is_enum_v<E>
      E choice(const std::string& key, E fallback,
               const std::vector<std::pair<std::string, E>>& choices)
  {
    std::vector<std::string> names;
    std::string fallback_name;
    for (const auto& [name, value] : choices)
    {
      names.push_back(name);
      if (value == fallback)
        fallback_name = name;
    }
    const std::string chosen = choice(key, fallback_name, names);
    for (const auto& [name, value] : choices)
      if (name == chosen)
        return value;
    return fallback; // not reached: choice() accepted a listed name
  }
  /// An array of numbers of the given length (any length if 0).
  std::vector<double> numbers(const std::string& key,
                              const std::vector<double>& fallback,
                              std::size_t length = 0);
  std::vector<std::string> strings(const std::string& key,
                                   const std::vector<std::string>& fallback);

  /// A sub-table (absent sub-tables give a reader with present() false).
  TableReader table(const std::string& key);
  /// An array of tables ([[key]]), one reader each.
  std::vector<TableReader> tables(const std::string& key);
  /// The keys of this table, in file order (marks none as read).
  std::vector<std::string> keys() const;

  /// Mark `key` as one this table accepts although it was not read (a key
  /// of a family such as [mesh.geometry]): it goes into the declared keys.
  void declare(const std::string& key) const;

  /// Validate a parameter struct read from this table: the ParameterError
  /// of `p.validate()` fails as fail(key, problem), at the value's source.
  template <typename Parameters>
  void check(const Parameters& p) const
  {
    try
    {
      p.validate();
    }
    catch (const ParameterError& e)
    {
      fail(e.key(), e.problem());
    }
  }

  /// Range checks on a value already read; they fail naming `key`.
  double positive(const std::string& key, double value) const;
  double non_negative(const std::string& key, double value) const;
  double in_range(const std::string& key, double value, double lo,
                  double hi) const; ///< open interval (lo, hi)

  /// Fail with a message about `key` (at its line if it is set; a dotted
  /// key names a value of a sub-table, "carreau_yasuda.mu_0").
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  /// Reject every key that was not read.
  void finish() const;

  const std::string& prefix() const { return _prefix; }
  const std::string& file() const { return _file; }

private:
  const toml::node* node(const std::string& key) const;
  std::string where(const toml::node* n) const;
  std::string full(const std::string& key) const;
  [[noreturn]] void wrong_type(const std::string& key,
                               const std::string& expected) const;

  template <typename T>
  void record(const std::string& key, const T& value) const;

  const toml::table* _table;
  toml::table* _effective;
  std::set<std::string>* _declared;
  std::string _prefix;
  std::string _file;
  mutable std::set<std::string> _read;
};

/// The case-file name of an enumeration's value in `names` (the list its
/// TableReader::choice reads), "?" if it is not listed.
template <typename E>
requires std::is_enum_v<E>
const char* name_of(const std::vector<std::pair<std::string, E>>& names,
                    E value)
{
  for (const auto& [name, v] : names)
    if (v == value)
      return name.c_str();
  return "?";
}
} // namespace anxfsi::config
