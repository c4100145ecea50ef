// ctest-timeout: 300
// ctest-libs: anxfsi_meshing anxfsi_core
//
// Several outlets in a coupled (FSI) run through the command line (issue
// #34, item 4): the open Y of open_y.h meshed by the surface pipeline with
// a wall, two Windkessel outlets, the base cases' ramped inflow;
// time_series.csv has each outlet's Q and P, and a run continued from a
// checkpoint ends bit for bit as the uninterrupted one (both Windkessel
// capacitors in the checkpoint).
#include "meshing/domes.h"
#include "open_y.h"
#include "test_subprocess.h"
#include <algorithm>
#include <gtest/gtest.h>
#include <map>
#include <sstream>

using namespace anxfsi;
namespace fs = std::filesystem;

namespace
{
const fs::path work =
    fs::path(ANXFSI_BINARY_DIR) / "tests" / "cli_outlets_coupled";
const fs::path cli = fs::path(ANXFSI_BINARY_DIR) / "bin" / "anxfsi";

fs::path write_case()
{
  const fs::path stl = work / "open_y.stl";
  meshing::write_stl(test::open_y(0.4).wall, stl, "wall");
  const fs::path file = work / "y_fsi.toml";
  std::ofstream(file) << "[case]\nextends = \"" ANXFSI_SOURCE_DIR
                         "/cases/base/aneurysm_fsi.toml\"\n"
                      << "[mesh]\nfamily = \"surface\"\nfile = \""
                      << stl.string() << R"("
level = "coarse"
length_unit = "mm"
[mesh.surface]
wall_thickness = 0.2
wall_layers = 2
boundary_layer = false
[fluid]
viscosity_model = "newtonian"
viscosity = 0.0035
[boundary.outlet]
type = "windkessel"
proximal_resistance = 1e8
capacitance = 1e-11
distal_resistance = 4e8
[boundary.outlet_2]
type = "windkessel"
proximal_resistance = 2e8
capacitance = 2e-11
distal_resistance = 8e8
distal_pressure = 1.0
initial_pressure = 3.0
[coupling]
tolerance = 1e-11              # m: the wall moves by ~1e-7 m in these steps
[time]
dt = 0.005
t_end = 0.02
[output]
interval = 4
[checkpoint]
interval = 2
[qoi]
line_probe = []
wss = false
tawss_osi = false
sac_volume = false
)";
  return file;
}

test::Outcome run(const std::vector<std::string>& args)
{
  std::vector<std::string> command{cli.string()};
  command.insert(command.end(), args.begin(), args.end());
  return test::run_all({command}, 1, work, 240).at(0);
}

/// The header of a CSV and the column `name`.
std::pair<std::string, std::vector<double>> column(const fs::path& file,
                                                   const std::string& name)
{
  std::ifstream in(file);
  std::string head, line, cell;
  std::getline(in, head);
  std::vector<std::string> names;
  for (std::stringstream s(head); std::getline(s, cell, ',');)
    names.push_back(cell);
  const auto k = std::find(names.begin(), names.end(), name) - names.begin();
  std::vector<double> values;
  while (std::getline(in, line))
  {
    std::stringstream s(line);
    for (std::ptrdiff_t i = 0; i <= k && std::getline(s, cell, ','); ++i)
      if (i == k)
        values.push_back(std::stod(cell));
  }
  return {head, values};
}
} // namespace

TEST(CliOutletsCoupled, TwoWindkesselsInAnFsiRunRestartBitForBit)
{
  fs::create_directories(work);
  const fs::path c = write_case();
  const fs::path full = work / "full", part = work / "part";
  fs::remove_all(full);
  fs::remove_all(part);
  auto o = run({"run", c.string(), "-o", full.string()});
  ASSERT_EQ(o.code, 0) << o.output;
  const auto [head, sub_iterations] =
      column(full / "time_series.csv", "sub_iterations");
  EXPECT_NE(head.find(",Q_out_1,P_out_1,Q_out_2,P_out_2"), std::string::npos)
      << head;
  // The wall is coupled: the interface takes sub-iterations to converge.
  ASSERT_EQ(sub_iterations.size(), 4u);
  EXPECT_GT(sub_iterations.back(), 1) << head;
  o = run({"run", c.string(), "-o", part.string(), "--set", "time.t_end=0.01"});
  ASSERT_EQ(o.code, 0) << o.output;
  o = run({"run", c.string(), "-o", part.string(), "--restart", "latest"});
  ASSERT_EQ(o.code, 0) << o.output;
  const std::string ck = "checkpoints/checkpoint_00000004.h5";
  o = test::run_all(
          {{"/usr/bin/python3",
            ANXFSI_SOURCE_DIR "/postprocess/compare_checkpoints.py",
            (full / ck).string(), (part / ck).string(), "--rtol", "0"}},
          1, work, 60)
          .at(0);
  EXPECT_EQ(o.code, 0) << o.output;
  EXPECT_NE(o.output.find("outlet_2_windkessel_capacitor_n"), std::string::npos)
      << o.output;
}
