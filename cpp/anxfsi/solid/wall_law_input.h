// The wall law of a case: `solid.material` and the law's constants, one
// table per constant by wall region, read by the names the law file
// declares and checked against its admissible ranges
// (cpp/anxfsi/solid/wall_laws.h).
#pragma once

#include "anxfsi/core/parameter_error.h"
#include "anxfsi/solid/solid_parameters.h"

namespace anxfsi::config
{
class TableReader;
}

namespace anxfsi::solid
{
/// Reads `material` and the chosen law's constants from [solid] (`solid`
/// is that table's reader) into p. Each case constant is a table by wall
/// region ([solid.mooney_rivlin] c1 = {artery = ..., aneurysm = ...}; the
/// neo-Hookean's youngs_modulus is [solid.youngs_modulus] itself). A
/// constant without defaults that the case omits, a key the law does not
/// declare, a fixed constant and a region that is not a wall region are
/// refused naming the law, the constant and the position. Tables of the
/// other laws are accepted when present (a case can switch laws by one
/// key): their values are checked, not used.
void read_wall_law(config::TableReader& solid, SolidParameters& p);

/// The checks of SolidParameters::validate for the law: a known law, only
/// its case keys given, every case constant given for some region, each
/// value in its admissible interval (bounds by other constants of the same
/// region included).
void validate_wall_law(const ParameterChecks& check, const SolidParameters& p);
} // namespace anxfsi::solid
