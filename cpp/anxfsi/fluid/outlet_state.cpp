// OutletState: the outlet law's pressure, slope and Windkessel history.
#include "anxfsi/fluid/outlet_state.h"
#include "anxfsi/checkpoint/checkpoint.h"
#include <algorithm>
#include <array>

namespace anxfsi::fluid
{
OutletState::OutletState(const OutletLaw& law)
    : _law(law), _capacitor_n(law.initial_pressure),
      _capacitor_nm1(law.initial_pressure)
{
}

double OutletState::capacitor_pressure(double q, double t,
                                       std::span<const double> b) const
{
  // C (b0 P_c + b1 P_c^n + b2 P_c^n-1) = Q - (P_c - P_d)/R_d with the
  // flow's BDF coefficients b (all 0 for a steady solve: P_c = P_d + R_d Q).
  const double c = _law.capacitance, r_d = _law.distal_resistance;
  const double history = b[1] * _capacitor_n + b[2] * _capacitor_nm1;
  return (q + distal_pressure(t) / r_d - c * history) / (c * b[0] + 1.0 / r_d);
}

double OutletState::distal_pressure(double t) const
{
  const double ramp = _law.p0_ramp > 0 ? std::min(t / _law.p0_ramp, 1.0) : 1.0;
  return ramp * _law.p0;
}

double OutletState::pressure(double q, double t,
                             std::span<const double> bdf) const
{
  const double proximal = _law.resistance * q;
  if (_law.windkessel())
    return capacitor_pressure(q, t, bdf) + proximal;
  return distal_pressure(t) + proximal;
}

double OutletState::slope(std::span<const double> bdf) const
{
  if (!_law.windkessel())
    return _law.resistance;
  return _law.resistance +
         1.0 / (_law.capacitance * bdf[0] + 1.0 / _law.distal_resistance);
}

void OutletState::advance(double q, double t, std::span<const double> bdf)
{
  if (!_law.windkessel())
    return;
  const double committed = capacitor_pressure(q, t, bdf);
  _capacitor_nm1 = _capacitor_n;
  _capacitor_n = committed;
}

void OutletState::charge(double q, double t)
{
  if (_law.windkessel())
    _capacitor_n = _capacitor_nm1 =
        capacitor_pressure(q, t, std::array<double, 3>{0.0, 0.0, 0.0});
}

void OutletState::write_checkpoint(checkpoint::Writer& out,
                                   const std::string& key) const
{
  if (!_law.windkessel())
    return;
  out.add_scalar(key + "capacitor_n", _capacitor_n);
  out.add_scalar(key + "capacitor_nm1", _capacitor_nm1);
}

void OutletState::read_checkpoint(const checkpoint::Reader& in,
                                  const std::string& key)
{
  if (!_law.windkessel())
    return;
  _capacitor_n = in.scalar(key + "capacitor_n");
  _capacitor_nm1 = in.scalar(key + "capacitor_nm1");
}
} // namespace anxfsi::fluid
