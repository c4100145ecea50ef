// The table of time_series.csv's columns and the header and rows made from
// it.
#include "anxfsi/fsi/time_series_columns.h"
#include <iomanip>
#include <sstream>
#include <string>

namespace anxfsi::fsi
{
std::vector<TimeSeriesColumn>
time_series_columns(const std::vector<DisplacementProbe>& probes,
                    int num_outlets)
{
  using R = FsiStepRecord;
  std::vector<TimeSeriesColumn> columns = {
      {"step", "-", [](const R& r) { return r.step; }},
      {"t", "s", [](const R& r) { return r.t; }},
      {"sub_iterations", "-", [](const R& r) { return r.sub_iterations; }},
      {"residual", "m", [](const R& r) { return r.residual; }},
      {"max_displacement", "m", [](const R& r) { return r.max_displacement; }},
      {"sac_volume_change", "-",
       [](const R& r) { return r.sac_volume_change; }},
      {"Q_in", "m^3/s", [](const R& r) { return r.q_in; }},
      {"Q_out", "m^3/s", [](const R& r) { return r.q_out; }},
      {"P_out", "Pa", [](const R& r) { return r.p_out; }},
      {"min_volume_ratio", "-", [](const R& r) { return r.min_volume_ratio; }},
      {"time_fluid", "s", [](const R& r) { return r.time_fluid; }},
      {"time_solid", "s", [](const R& r) { return r.time_solid; }},
      {"time_motion", "s", [](const R& r) { return r.time_motion; }},
  };
  for (std::size_t i = 0; i < probes.size(); ++i)
    for (std::size_t k = 0; k < 3; ++k)
      columns.push_back({probes[i].name + "_u" + "xyz"[k], "m",
                         [j = 3 * i + k](const R& r)
                         { return r.probe_values.at(j); }});
  const std::vector<TimeSeriesColumn> counts = {
      {"min_shape", "-", [](const R& r) { return r.min_shape; }},
      {"fluid_newton", "-", [](const R& r) { return r.fluid_newton; }},
      {"solid_newton", "-", [](const R& r) { return r.solid_newton; }},
      {"solid_factorisations", "-",
       [](const R& r) { return r.solid_factorisations; }},
      {"dome_volume_change", "-",
       [](const R& r) { return r.dome_volume_change; }},
  };
  columns.insert(columns.end(), counts.begin(), counts.end());
  for (int k = 0; num_outlets > 1 && k < num_outlets; ++k)
  {
    const std::string number = std::to_string(k + 1);
    columns.push_back({"Q_out_" + number, "m^3/s",
                       [k](const R& r) { return r.q_outlets.at(k); }});
    columns.push_back({"P_out_" + number, "Pa",
                       [k](const R& r) { return r.p_outlets.at(k); }});
  }
  return columns;
}

std::string time_series_header(const std::vector<TimeSeriesColumn>& columns)
{
  std::string header;
  for (const TimeSeriesColumn& c : columns)
    header += (header.empty() ? "" : ",") + c.name;
  return header;
}

std::string time_series_row(const std::vector<TimeSeriesColumn>& columns,
                            const FsiStepRecord& record)
{
  std::ostringstream row;
  row << std::setprecision(10);
  for (std::size_t i = 0; i < columns.size(); ++i)
    row << (i ? "," : "") << columns[i].value(record);
  return row.str();
}
} // namespace anxfsi::fsi
