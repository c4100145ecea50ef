// ctest-libs: anxfsi_fsi
// The coupled run's time_series.csv columns: postprocess/, bench/ and the
// stored runs of tests/data read them by name, so the header keeps its
// names and order, and every row has one value per header column (counts
// print as integers, the rest to 10 digits).
#include "anxfsi/fsi/time_series_columns.h"
#include <algorithm>
#include <gtest/gtest.h>

using namespace anxfsi::fsi;

TEST(TimeSeriesColumns, HeaderKeepsItsNamesAndOrder)
{
  EXPECT_EQ(time_series_header(time_series_columns({})),
            "step,t,sub_iterations,residual,max_displacement,"
            "sac_volume_change,Q_in,Q_out,P_out,min_volume_ratio,"
            "time_fluid,time_solid,time_motion,min_shape,fluid_newton,"
            "solid_newton,solid_factorisations,dome_volume_change");
  EXPECT_EQ(time_series_header(
                time_series_columns({{"A", {0, 0, 0}}, {"z05", {0, 0, 5e-3}}})),
            "step,t,sub_iterations,residual,max_displacement,"
            "sac_volume_change,Q_in,Q_out,P_out,min_volume_ratio,"
            "time_fluid,time_solid,time_motion,A_ux,A_uy,A_uz,z05_ux,z05_uy,"
            "z05_uz,min_shape,fluid_newton,solid_newton,solid_factorisations,"
            "dome_volume_change");
}

TEST(TimeSeriesColumns, RowHasAValuePerColumn)
{
  const auto columns = time_series_columns({{"A", {0, 0, 0}}});
  FsiStepRecord r;
  r.step = 12;
  r.t = 0.06;
  r.sub_iterations = 3;
  r.residual = 1.0 / 3;
  r.probe_values = {1e-6, -2e-6, 3e-6};
  r.solid_factorisations = 123456;
  r.dome_volume_change = 0.125;
  const std::string row = time_series_row(columns, r);
  EXPECT_EQ(std::count(row.begin(), row.end(), ','),
            static_cast<std::ptrdiff_t>(columns.size()) - 1);
  EXPECT_EQ(row.substr(0, row.find(",0,0,0,")), "12,0.06,3,0.3333333333");
  EXPECT_NE(row.find(",1e-06,-2e-06,3e-06,"), std::string::npos) << row;
  EXPECT_EQ(row.substr(row.rfind(",123456,")), ",123456,0.125");
  for (const TimeSeriesColumn& c : columns)
    EXPECT_FALSE(c.unit.empty()) << c.name;
}

TEST(TimeSeriesColumns, EachOutletLastWithSeveral)
{
  const auto columns = time_series_columns({}, 2);
  const std::string header = time_series_header(columns);
  EXPECT_EQ(header.substr(header.find(",dome_volume_change")),
            ",dome_volume_change,Q_out_1,P_out_1,Q_out_2,P_out_2");
  FsiStepRecord r;
  r.q_outlets = {1.5, 2.5};
  r.p_outlets = {10, 20};
  const std::string row = time_series_row(columns, r);
  EXPECT_EQ(row.substr(row.size() - 14), ",1.5,10,2.5,20") << row;
}
