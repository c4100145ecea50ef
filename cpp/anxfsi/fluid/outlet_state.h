// One outlet of the fluid during a run: its law (OutletLaw) with the
// Windkessel capacitor's pressure at the committed time levels, the pressure
// P(Q) the law gives at the level being solved and its slope dP/dQ, which
// the solver needs to meet the law implicitly.
#pragma once

#include "anxfsi/fluid/outlet_law.h"
#include <span>
#include <string>

namespace anxfsi::checkpoint
{
class Writer;
class Reader;
} // namespace anxfsi::checkpoint

namespace anxfsi::fluid
{
/// The 0D state of one outlet. `bdf` are the flow's BDF coefficients of
/// the level being solved (b0, b1, b2 [1/s]; all zero for a steady solve,
/// where a Windkessel's capacitor is charged: P_c = P_d + R_d Q), `t` its
/// time (the distal pressure's ramp).
class OutletState
{
public:
  explicit OutletState(const OutletLaw& law);

  /// P [Pa] for outflow q [m^3/s]: P_d(t) + R q, or P_c(q) + R q.
  double pressure(double q, double t, std::span<const double> bdf) const;
  /// dP/dQ [Pa s/m^3]: R, plus dP_c/dQ for a Windkessel.
  double slope(std::span<const double> bdf) const;
  /// Commit the solved level with outflow q: P_c^n-1 <- P_c^n <- P_c(q).
  void advance(double q, double t, std::span<const double> bdf);
  /// A steady solution with outflow q at time t: both levels charged.
  void charge(double q, double t);

  /// The capacitor pressure at the committed level n [Pa].
  double capacitor_pressure() const { return _capacitor_n; }
  const OutletLaw& law() const { return _law; }

  /// The Windkessel's levels as `<key>capacitor_n` and `_nm1` (nothing for
  /// the other laws), collective.
  void write_checkpoint(checkpoint::Writer& out, const std::string& key) const;
  void read_checkpoint(const checkpoint::Reader& in, const std::string& key);

private:
  /// P_c at the level being solved for outflow q.
  double capacitor_pressure(double q, double t,
                            std::span<const double> bdf) const;
  double distal_pressure(double t) const; ///< ramped p0

  OutletLaw _law;
  double _capacitor_n = 0, _capacitor_nm1 = 0;
};
} // namespace anxfsi::fluid
