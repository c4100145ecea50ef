// The viscosity law of a case: `fluid.viscosity_model` and the law's table
// of constants, read by the names the law file declares and checked
// against its admissible ranges (cpp/anxfsi/fluid/viscosity_laws.h).
#pragma once

#include "anxfsi/core/parameter_error.h"
#include "anxfsi/fluid/fluid_parameters.h"

namespace anxfsi::config
{
class TableReader;
}

namespace anxfsi::fluid
{
/// Reads `viscosity_model` and the chosen law's constants from [fluid]
/// (`fluid` is that table's reader) into p. The chosen law's table
/// [fluid.<law>] is read with the law's defaults; a constant without a
/// default that the case omits, a key the law does not declare and a key
/// of a fixed constant are refused naming the law, the constant and the
/// position. Tables of the other laws are accepted when present (a case
/// can switch laws by one key): their values are checked, not used; the
/// default law's (carreau_yasuda) is read, with its defaults, even when
/// absent (restart identities of older checkpoints).
void read_viscosity_law(config::TableReader& fluid, FluidParameters& p);

/// The checks of FluidParameters::validate for the law: a known law, only
/// its case keys given, every constant without a default given, each
/// value in its admissible interval (bounds by other constants included).
void validate_viscosity_law(const ParameterChecks& check,
                            const FluidParameters& p);
} // namespace anxfsi::fluid
