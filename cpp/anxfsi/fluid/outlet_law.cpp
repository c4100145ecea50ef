// The [boundary.outlet] keys of the fluid's outlet law.
#include "anxfsi/fluid/outlet_law.h"
#include "anxfsi/core/parameter_error.h"
#include "anxfsi/core/table_reader.h"

namespace anxfsi::fluid
{
OutletLaw OutletLaw::read(config::TableReader& b, const std::string& type)
{
  OutletLaw law;
  if (type == "resistance")
  {
    // The benchmark's outlet (spec §3).
    law.p0 = b.number("p0", -3683.0);
    law.resistance =
        b.non_negative("resistance", b.number("resistance", 2.246e9));
    law.p0_ramp =
        b.non_negative("p0_ramp_time", b.number("p0_ramp_time", law.p0_ramp));
  }
  else if (type == "windkessel")
  {
    // No defaults: a Windkessel is the user's own model of the downstream
    // vessels. Its P_c -> P_d + R_d Q as C -> 0: p0 and R are the
    // Windkessel's P_d and R_p.
    law.resistance =
        b.non_negative("proximal_resistance", b.number("proximal_resistance"));
    law.capacitance = b.positive("capacitance", b.number("capacitance"));
    law.distal_resistance =
        b.positive("distal_resistance", b.number("distal_resistance"));
    law.p0 = b.number("distal_pressure", 0.0);
    law.initial_pressure = b.number("initial_pressure", law.p0);
    law.p0_ramp =
        b.non_negative("p0_ramp_time", b.number("p0_ramp_time", law.p0_ramp));
  }
  else if (type == "pressure")
    law.p0 = b.number("pressure", 0.0); // held for all time
  // Where backflow can enter.
  law.backflow_beta =
      b.non_negative("backflow_stabilisation",
                     b.number("backflow_stabilisation", law.backflow_beta));
  return law;
}

void OutletLaw::validate() const
{
  const ParameterChecks outlet("boundary.outlet");
  outlet.non_negative("capacitance", capacitance);
  if (windkessel())
  {
    outlet.non_negative("proximal_resistance", resistance);
    outlet.positive("distal_resistance", distal_resistance);
  }
}
} // namespace anxfsi::fluid
