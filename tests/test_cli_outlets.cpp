// ctest-timeout: 300
// ctest-libs: anxfsi_meshing anxfsi_core
//
// Several outlets through the command line (issue #34, item 4), on the Y
// bifurcation of y_bifurcation.h written as a .msh with named physical
// groups (mesh.family = "file"): two Windkessel outlets continued from a
// checkpoint bit for bit, each outlet's P_out_k the 0D recursion of its
// own Q_out_k; [outlet_split]'s Murray resistances; and a mesh and a case
// that do not name the same outlets: exit code 2 naming the outlet.
#include "test_subprocess.h"
#include "y_bifurcation.h"
#include <cmath>
#include <gtest/gtest.h>
#include <map>
#include <sstream>

using namespace anxfsi;
namespace fs = std::filesystem;

namespace
{
const fs::path work = fs::path(ANXFSI_BINARY_DIR) / "tests" / "cli_outlets";
const fs::path cli = fs::path(ANXFSI_BINARY_DIR) / "bin" / "anxfsi";

/// The Y mesh as `name`.msh (once per set of outlet group names).
fs::path y_msh(const std::string& name,
               std::array<std::string, 2> outlets = {"outlet_1", "outlet_2"})
{
  const fs::path file = work / (name + ".msh");
  if (!fs::exists(file))
  {
    test::YBifurcation y;
    y.cell_size = 0.4;
    y.outlet_names = outlets;
    y.write(file);
  }
  return file;
}

const std::string windkessels = R"(
[boundary.outlet_1]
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
)";

/// A rigid case on `mesh` with the outlet sections `outlets`.
fs::path write_case(const std::string& name, const fs::path& mesh,
                    const std::string& outlets)
{
  const fs::path file = work / (name + ".toml");
  std::ofstream(file) << "[mesh]\nfamily = \"file\"\nfile = \"" << mesh.string()
                      << R"("
[physics]
fluid = true
solid = false
[fluid]
viscosity_model = "newtonian"
viscosity = 0.0035
bdf_order = 2
[boundary.inlet]
type = "parabolic_inflow"
[boundary.inlet.waveform]
kind = "constant"
flow_rate = 2e-8
ramp_time = 0.05
[boundary.fsi]
type = "no_slip"
[time]
dt = 0.01
t_end = 0.04
[output]
interval = 1
[checkpoint]
interval = 2
[qoi]
wss = false
tawss_osi = false
)" << outlets;
  return file;
}

test::Outcome run(const std::vector<std::string>& args)
{
  std::vector<std::string> command{cli.string()};
  command.insert(command.end(), args.begin(), args.end());
  return test::run_all({command}, 1, work, 240).at(0);
}

/// The columns of a CSV by name.
std::map<std::string, std::vector<double>> read_csv(const fs::path& file)
{
  std::ifstream in(file);
  std::string line, cell;
  std::getline(in, line);
  std::vector<std::string> names;
  for (std::stringstream s(line); std::getline(s, cell, ',');)
    names.push_back(cell);
  std::map<std::string, std::vector<double>> columns;
  while (std::getline(in, line))
  {
    std::stringstream s(line);
    for (const std::string& n : names)
    {
      std::getline(s, cell, ',');
      columns[n].push_back(std::stod(cell));
    }
  }
  return columns;
}

} // namespace

TEST(CliOutlets, TwoWindkesselsRestartBitForBit)
{
  fs::create_directories(work);
  const fs::path c = write_case("windkessels", y_msh("y"), windkessels);
  const fs::path full = work / "full", part = work / "part";
  fs::remove_all(full);
  fs::remove_all(part);
  auto o = run({"run", c.string(), "-o", full.string()});
  ASSERT_EQ(o.code, 0) << o.output;
  o = run({"run", c.string(), "-o", part.string(), "--set", "time.t_end=0.02"});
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
  // The time series too, but for the wall times.
  auto continued = read_csv(part / "time_series.csv");
  auto uninterrupted = read_csv(full / "time_series.csv");
  for (const char* time : {"time_assemble", "time_solve", "time_step"})
  {
    continued.erase(time);
    uninterrupted.erase(time);
  }
  EXPECT_EQ(continued, uninterrupted);

  // Each outlet's P_out_k is its own 0D recursion (BDF1, then BDF2) of
  // its Q_out_k: C (b0 P_c + b1 P_c^n + b2 P_c^n-1) = Q - (P_c - P_d)/R_d.
  auto series = read_csv(full / "time_series.csv");
  ASSERT_EQ(series["t"].size(), 4u);
  const double r_p[2] = {1e8, 2e8}, cap[2] = {1e-11, 2e-11},
               r_d[2] = {4e8, 8e8}, p_d[2] = {0.0, 1.0}, p_c0[2] = {0.0, 3.0};
  for (int k = 0; k < 2; ++k)
  {
    const std::string n = std::to_string(k + 1);
    double pc_n = p_c0[k], pc_nm1 = p_c0[k], worst = 0, scale = 0;
    for (std::size_t i = 0; i < series["t"].size(); ++i)
    {
      const double dt = 0.01, q = series["Q_out_" + n][i];
      const double b0 = i == 0 ? 1 / dt : 1.5 / dt;
      const double history =
          i == 0 ? -pc_n / dt : (-2 * pc_n + 0.5 * pc_nm1) / dt;
      const double pc =
          (q + p_d[k] / r_d[k] - cap[k] * history) / (cap[k] * b0 + 1 / r_d[k]);
      const double law = pc + r_p[k] * q;
      worst = std::max(worst, std::abs(series["P_out_" + n][i] - law));
      scale = std::max(scale, std::abs(law));
      pc_nm1 = pc_n;
      pc_n = pc;
    }
    std::printf("outlet_%d: max |P_out - 0D recursion| = %.2e Pa of %.3g Pa\n",
                k + 1, worst, scale);
    EXPECT_LT(worst, 1e-7 * scale); // the CSV's 10 digits
  }
  // Q_out is the outlets' sum, P_out outlet_1's.
  for (std::size_t i = 0; i < series["t"].size(); ++i)
  {
    EXPECT_NEAR(series["Q_out"][i], series["Q_out_1"][i] + series["Q_out_2"][i],
                1e-9 * series["Q_out"][i]);
    EXPECT_EQ(series["P_out"][i], series["P_out_1"][i]);
  }
}

TEST(CliOutlets, MurraySplitOfATotalResistance)
{
  fs::create_directories(work);
  const double total = 5e8;
  const fs::path c = write_case("split", y_msh("y"), R"(
[outlet_split]
total_resistance = 5e8
exponent = 3.0
[boundary.outlet_1]
type = "resistance"
p0 = 0.0
[boundary.outlet_2]
type = "resistance"
p0 = 0.0
)");
  const fs::path out = work / "split_run";
  fs::remove_all(out);
  auto o =
      run({"run", c.string(), "-o", out.string(), "--set", "time.t_end=0.02"});
  ASSERT_EQ(o.code, 0) << o.output;
  // Equal branch radii (0.8 mm): R_k = 2 R_total, up to the polygonal
  // sections' equivalent radii.
  double r[2] = {0, 0}, radius[2] = {0, 0};
  for (int k = 0; k < 2; ++k)
  {
    const std::string key = "outlet_split: outlet_" + std::to_string(k + 1);
    const auto at = o.output.find(key);
    ASSERT_NE(at, std::string::npos) << o.output;
    std::sscanf(o.output.c_str() + at + key.size(), ": radius %lf m, R = %lf",
                &radius[k], &r[k]);
    EXPECT_NEAR(radius[k], 0.8e-3, 0.02 * 0.8e-3);
  }
  const double sum = std::pow(radius[0], 3) + std::pow(radius[1], 3);
  for (int k = 0; k < 2; ++k)
  {
    EXPECT_NEAR(r[k], total * sum / std::pow(radius[k], 3), 1e-6 * r[k]);
    EXPECT_NEAR(r[k], 2 * total, 0.1 * total);
  }
  EXPECT_NEAR(1 / (1 / r[0] + 1 / r[1]), total, 1e-6 * total);
  auto series = read_csv(out / "time_series.csv");
  for (int k = 0; k < 2; ++k)
  {
    const std::string n = std::to_string(k + 1);
    const double q = series["Q_out_" + n].back();
    EXPECT_NEAR(series["P_out_" + n].back(), r[k] * q, 1e-6 * r[k] * q);
  }
}

TEST(CliOutlets, MeshAndCaseMustNameTheSameOutlets)
{
  fs::create_directories(work);
  struct Bad
  {
    std::string what;
    fs::path mesh;
    std::string outlets, message;
  };
  const std::string one_outlet = R"(
[boundary.outlet_1]
type = "resistance"
)";
  const std::vector<Bad> bad = {
      {"a section whose outlet the mesh lacks",
       y_msh("y_one", {"outlet_1", ""}), windkessels,
       "boundary.outlet_2: the mesh has no facets tagged 'outlet_2'"},
      {"a mesh outlet without a section", y_msh("y"), one_outlet,
       "the mesh's fluid facets tagged 'outlet_2' have no "
       "[boundary.outlet_2]"},
      {"mesh outlets with a gap", y_msh("y_gap", {"outlet_1", "outlet_3"}),
       one_outlet, "physical group \"outlet_3\": outlets are numbered"},
      {"a mesh without its first outlet", y_msh("y_no_first", {"", "outlet_2"}),
       windkessels,
       "required facet physical group \"outlet\" (or \"outlet_1\") is "
       "missing"},
  };
  for (std::size_t i = 0; i < bad.size(); ++i)
  {
    const fs::path c =
        write_case("bad_" + std::to_string(i), bad[i].mesh, bad[i].outlets);
    const auto o = run({"run", c.string(), "-o",
                        (work / ("bad_run_" + std::to_string(i))).string()});
    EXPECT_EQ(o.code, 2) << bad[i].what << ":\n" << o.output;
    EXPECT_NE(o.output.find(bad[i].message), std::string::npos)
        << bad[i].what << ":\n"
        << o.output;
  }
}
