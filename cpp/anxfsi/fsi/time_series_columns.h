// The columns of the coupled run's time_series.csv, listed once: the header
// and every row are made from the same table, so they cannot drift apart.
// postprocess/, bench/ and the tests read the columns by name.
#pragma once

#include "anxfsi/fsi/fsi_run.h"
#include <functional>
#include <string>
#include <vector>

namespace anxfsi::fsi
{
/// One column: its name in the header, its unit ("-": a count or a ratio)
/// and its value in a step's record.
struct TimeSeriesColumn
{
  std::string name;
  std::string unit;
  std::function<double(const FsiStepRecord&)> value;
};

/// The columns in file order: step, t, the coupling, the wall motion, the
/// flow, the mesh and the phase times; the three displacement components of
/// every probe (<name>_ux, _uy, _uz); then min_shape, the solver counts and
/// dome_volume_change (added after the probes, so older files keep their
/// column positions); with several outlets (num_outlets > 1) Q_out_k,
/// P_out_k of each outlet k = 1, 2, ... last, as the rigid run's file has
/// them (Q_out is then their sum, P_out outlet_1's).
std::vector<TimeSeriesColumn>
time_series_columns(const std::vector<DisplacementProbe>& probes,
                    int num_outlets = 1);

/// The header line (no newline).
std::string time_series_header(const std::vector<TimeSeriesColumn>& columns);

/// The row of one step (no newline). Counts are exact as doubles and print
/// as integers.
std::string time_series_row(const std::vector<TimeSeriesColumn>& columns,
                            const FsiStepRecord& record);
} // namespace anxfsi::fsi
