// The error a parameter struct's validate() throws: it names the case key
// (relative to its section) so that a case reader can report the value's
// source (FILE:LINE:COL or --set), as deal.II's parse_parameters does.
#pragma once

#include "anxfsi/core/errors.h"
#include <cmath>
#include <sstream>
#include <string>

namespace anxfsi
{
/// A parameter out of range. what() is "[section] key: problem", for
/// callers that built the struct in code; config::TableReader::check turns
/// it into "FILE:LINE:COL: section.key: problem".
class ParameterError : public InputError
{
public:
  /// @param[in] section the case-file section ("fluid", "coupling")
  /// @param[in] key the key within it ("bdf_order", "carreau_yasuda.n")
  /// @param[in] problem what is wrong ("must be 1 or 2 (got 3)")
  ParameterError(const std::string& section, std::string key,
                 std::string problem)
      : InputError("[" + section + "] " + key + ": " + problem),
        _key(std::move(key)), _problem(std::move(problem))
  {
  }
  const std::string& key() const { return _key; }
  const std::string& problem() const { return _problem; }

private:
  std::string _key, _problem;
};

/// The range checks of a validate(): each throws ParameterError naming the
/// section and key. Non-finite numbers fail every check.
class ParameterChecks
{
public:
  explicit ParameterChecks(std::string section) : _section(std::move(section))
  {
  }

  [[noreturn]] void fail(const std::string& key,
                         const std::string& problem) const
  {
    throw ParameterError(_section, key, problem);
  }
  void require(bool ok, const std::string& key,
               const std::string& problem) const
  {
    if (!ok)
      fail(key, problem);
  }
  /// value > 0
  void positive(const std::string& key, double value) const
  {
    require(std::isfinite(value) && value > 0, key,
            "must be > 0 (got " + str(value) + ")");
  }
  /// value >= 0
  void non_negative(const std::string& key, double value) const
  {
    require(std::isfinite(value) && value >= 0, key,
            "must be >= 0 (got " + str(value) + ")");
  }
  /// lo < value < hi
  void in_open(const std::string& key, double value, double lo, double hi) const
  {
    require(value > lo && value < hi, key,
            "must lie in (" + str(lo) + ", " + str(hi) + ") (got " +
                str(value) + ")");
  }
  /// value >= least
  void at_least(const std::string& key, long value, long least) const
  {
    require(value >= least, key,
            "must be >= " + std::to_string(least) + " (got " +
                std::to_string(value) + ")");
  }
  /// value is 1 or 2
  void one_or_two(const std::string& key, int value) const
  {
    require(value == 1 || value == 2, key,
            "must be 1 or 2 (got " + std::to_string(value) + ")");
  }

  static std::string str(double value)
  {
    std::ostringstream s;
    s << value;
    return s.str();
  }

private:
  std::string _section;
};
} // namespace anxfsi
