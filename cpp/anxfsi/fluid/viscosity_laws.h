// The fluid viscosity laws the build compiled from the law files of
// forms/laws/fluid/ (forms/laws/generate_laws.py writes viscosity_laws()): each
// law's forms per scheme and velocity degree, and its named constants with
// units and admissible ranges. A law file added there is compiled,
// registered and selectable by `fluid.viscosity_model` without C++ edits.
#pragma once

#include "anxfsi/core/law_constant.h"
#include <ostream>
#include <string>
#include <ufcx.h>
#include <vector>

namespace anxfsi::fluid
{
/// The compiled fluid forms of one law, scheme and velocity degree: the
/// names of forms/_fluid_common.py's SOLVER_FORMS, in its order.
struct CompiledForms
{
  ufcx_form *F, *J, *L_wss, *M_wall, *N_wall, *Q_in, *Q_out, *p_in, *area_in,
      *p_outlet, *area_out, *Q_in_data, *K_p, *m_p, *D_p, *m_lumped,
      *outlet_normal;
  ufcx_function_space* (*space)(const char*); ///< the spaces of F by name
};

using anxfsi::LawBound;
using anxfsi::LawConstant;

/// A viscosity law and its compiled forms.
struct ViscosityLaw
{
  std::string name;    ///< the law file's name: `fluid.viscosity_model`
  std::string title;   ///< one line
  std::string formula; ///< the law as text
  /// The case table of its constants: "fluid.<name>", or "fluid" for a law
  /// whose constants are keys of [fluid] itself (newtonian: `viscosity`).
  std::string table;
  std::string source; ///< the law file it was compiled from
  std::vector<LawConstant> constants;
  CompiledForms newton;           ///< P1-P1 VMS, fully implicit
  CompiledForms semi_implicit;    ///< P1-P1 VMS, semi-implicit
  CompiledForms p2_semi_implicit; ///< P2-P1 Taylor-Hood, semi-implicit

  /// The constant with this key, or nullptr.
  const LawConstant* constant(const std::string& key) const;
};

/// Every compiled law, sorted by name (generated at build time).
const std::vector<ViscosityLaw>& viscosity_laws();

/// The law of this name, or nullptr.
const ViscosityLaw* find_viscosity_law(const std::string& name);

/// Lists the laws, each with its formula, source file and constants (key,
/// unit, admissible interval, default or "required", "fixed").
void print_viscosity_laws(std::ostream& out);

/// The names of all laws, for messages ("carreau_yasuda", "casson", ...).
std::vector<std::string> viscosity_law_names();
} // namespace anxfsi::fluid
