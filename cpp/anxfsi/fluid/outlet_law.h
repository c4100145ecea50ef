// The outflow boundary condition of the fluid: the pressure law of the
// outlet (prescribed, resistance or three-element Windkessel) and its
// backflow stabilisation, read from the case's [boundary.outlet].
#pragma once

#include <string>

namespace anxfsi::config
{
class TableReader;
}

namespace anxfsi::fluid
{
/// The outlet's mean pressure P against its outflow Q_out. All SI.
/// A resistance outlet is P = p0 + R Q_out; a Windkessel (capacitance > 0)
/// is P = P_c + R Q_out with C dP_c/dt = Q_out - (P_c - p0)/R_d, R the
/// proximal resistance, p0 the distal pressure (ramped as below), C the
/// capacitance, R_d the distal resistance and P_c(0) = initial_pressure.
/// P_c is integrated with the flow's BDF coefficients, so the step's P is
/// affine in its Q_out and is met implicitly as the resistance is
/// (NavierStokes::outlet_law_pressure). A prescribed pressure is p0 with
/// R = 0. The defaults (all zero) are a zero-pressure outlet.
struct OutletLaw
{
  double backflow_beta = 1.0; ///< backflow stabilisation [-]
  double p0 = 0.0;            ///< [Pa]
  double resistance = 0.0;    ///< R [Pa s/m^3]
  /// p0 ramped linearly from 0 over [0, p0_ramp] s (0: no ramp).
  double p0_ramp = 0.0;
  double capacitance = 0.0;       ///< C [m^3/Pa]
  double distal_resistance = 0.0; ///< R_d [Pa s/m^3]
  double initial_pressure = 0.0;  ///< P_c(0) [Pa]

  bool windkessel() const { return capacitance > 0; }
  /// The outlet pressure depends on the outflow (resistance or Windkessel).
  bool flow_dependent() const { return resistance != 0 || windkessel(); }

  /// The keys of a [boundary.outlet] table of type `type` ("resistance",
  /// "windkessel" or "pressure"; docs/case-files.md), checked at their
  /// source. Finishing the table (unknown keys) is the caller's.
  static OutletLaw read(config::TableReader& outlet, const std::string& type);

  /// @throws ParameterError ("[boundary.outlet] KEY: ...") naming the key
  /// of the first invalid value
  void validate() const;
};
} // namespace anxfsi::fluid
