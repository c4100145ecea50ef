// Checkpoints: what N ranks write, M ranks read back bit for bit (the
// solid's mixed u-p state, a P1 vector field, a DG0 field, keyed rows,
// scalars), and every damaged or mismatched file is refused with a message
// naming the cause. A write killed before its rename leaves the previous
// checkpoint readable.
// ctest-ranks: 1 2
#include "anxfsi/checkpoint/checkpoint.h"
#include "anxfsi/checkpoint/hdf5_file.h"
#include "anxfsi/solid/wall_laws.h"
#include <basix/finite-element.h>
#include <cmath>
#include <dolfinx/fem/utils.h>
#include <dolfinx/mesh/generation.h>
#include <fstream>
#include <gtest/gtest.h>

namespace
{
using namespace anxfsi;
namespace fs = std::filesystem;
using dolfinx::fem::Function;
using dolfinx::fem::FunctionSpace;

int rank_of(MPI_Comm comm)
{
  int r;
  MPI_Comm_rank(comm, &r);
  return r;
}

/// A box with integer node coordinates, so that nodal and cell-midpoint
/// coordinates (and the fields made from them) are exact on any partition.
std::shared_ptr<dolfinx::mesh::Mesh> box(MPI_Comm comm, std::size_t nx = 4)
{
  return std::make_shared<dolfinx::mesh::Mesh>(dolfinx::mesh::create_box(
      comm, {{{0, 0, 0}, {double(nx), 3, 3}}}, {nx, 3, 3},
      dolfinx::mesh::CellType::tetrahedron,
      dolfinx::mesh::GhostMode::shared_facet));
}

/// The field written: component c at point x. DOLFINx's dof coordinates
/// are the push-forward of reference points, off by rounding in a way that
/// depends on the cell used; the box's nodes, edge and cell midpoints lie
/// on a grid of 1/8, so rounding to it makes the field exact on any
/// partition.
double field(const double* x, int c)
{
  auto grid = [](double v) { return std::round(8 * v) / 8; };
  return std::sin(grid(x[0]) + 2.1 * grid(x[1]) + 3.3 * grid(x[2]) + c) +
         0.01 * c;
}

/// The solid's state spaces: mixed (u, p), P1 vector, DG0, and those of
/// the P2 wall (dofs on edges): mixed P2-P1, P2 vector.
struct Spaces
{
  std::shared_ptr<dolfinx::mesh::Mesh> mesh;
  std::shared_ptr<FunctionSpace> W, V, Q0, W2, V2;
  explicit Spaces(std::shared_ptr<dolfinx::mesh::Mesh> m) : mesh(m)
  {
    auto space = [&](auto form, const char* name)
    {
      return std::make_shared<FunctionSpace>(
          dolfinx::fem::create_functionspace(form, name, mesh));
    };
    const solid::WallLaw& law = *solid::find_wall_law("neo_hookean");
    W = space(law.p1.space, "w");
    V = space(law.p1.space, "u_n");
    Q0 = space(law.p1.space, "law_youngs_modulus");
    W2 = space(law.p2.space, "w");
    V2 = space(law.p2.space, "u_n");
  }
};

/// Set every dof (owned and ghost) of a collapsible space's Function from
/// DOLFINx's own dof coordinates; `offset` shifts the component index.
void fill(Function<double>& u, const FunctionSpace& space,
          const std::vector<std::int32_t>& to_parent, int offset)
{
  const std::vector<double> x = space.tabulate_dof_coordinates(false);
  const int bs = space.dofmap()->bs();
  std::span<double> a = u.x()->mutable_array();
  for (std::size_t d = 0; d < x.size() / 3; ++d)
    for (int c = 0; c < bs; ++c)
    {
      const std::size_t i = d * bs + c;
      a[to_parent.empty() ? i : to_parent[i]] = field(&x[3 * d], offset + c);
    }
}

/// The expected state on a mesh: w = (u, p), v, E, and w2, v2 of P2.
struct State
{
  std::shared_ptr<Function<double>> w, v, e, w2, v2;
  explicit State(const Spaces& s, bool filled)
      : w(std::make_shared<Function<double>>(s.W)),
        v(std::make_shared<Function<double>>(s.V)),
        e(std::make_shared<Function<double>>(s.Q0)),
        w2(std::make_shared<Function<double>>(s.W2)),
        v2(std::make_shared<Function<double>>(s.V2))
  {
    if (!filled)
      return;
    for (int i = 0; i < 2; ++i)
    {
      auto [sub, map] = s.W->sub({i})->collapse();
      fill(*w, sub, map, 3 * i);
      auto [sub2, map2] = s.W2->sub({i})->collapse();
      fill(*w2, sub2, map2, 11 + 3 * i);
    }
    fill(*v, *s.V, {}, 5);
    fill(*e, *s.Q0, {}, 9);
    fill(*v2, *s.V2, {}, 15);
  }
};

/// Rows keyed like an interface vector: this rank's keys and 2 columns.
std::vector<std::int64_t> my_keys(MPI_Comm comm, std::int64_t n)
{
  int size;
  MPI_Comm_size(comm, &size);
  std::vector<std::int64_t> keys;
  // Interleaved, so the keys of a rank are not a contiguous block.
  for (std::int64_t k = rank_of(comm); k < n; k += size)
    keys.push_back(3 * k + 1);
  return keys;
}
std::vector<double> row_values(std::span<const std::int64_t> keys)
{
  std::vector<double> v;
  for (std::int64_t k : keys)
  {
    v.push_back(0.5 * k);
    v.push_back(-1.0 / (k + 1));
  }
  return v;
}

fs::path scratch(MPI_Comm comm, const std::string& name)
{
  // One folder for the whole run, named on rank 0.
  fs::path dir = fs::path(ANXFSI_BINARY_DIR) / "tests" / "checkpoint" / name;
  if (rank_of(comm) == 0)
  {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  MPI_Barrier(comm);
  return dir;
}

void write_state(MPI_Comm comm, const fs::path& file, const std::string& id)
{
  Spaces s(box(comm));
  State state(s, true);
  checkpoint::Writer w(comm, file, id);
  w.add("solid/w", *state.w);
  w.add("solid/v", *state.v);
  w.add("modulus", *state.e);
  w.add("solid_p2/w", *state.w2);
  w.add("solid_p2/v", *state.v2);
  const auto keys = my_keys(comm, 40);
  w.add_rows("coupling/V", keys, row_values(keys), 2);
  w.add_scalar("time", 0.125);
  w.add_integer("step", 25);
  const std::vector<double> omega = {0.3, -0.7, 1e-300};
  w.add_vector("coupling/omega_history", omega);
  w.commit();
}

/// Read on `comm` and compare every value exactly.
void check_state(MPI_Comm comm, const fs::path& file, const std::string& id)
{
  Spaces s(box(comm));
  State expected(s, true), restored(s, false);
  checkpoint::Reader r(comm, file);
  r.require_identity(id);
  r.restore("solid/w", *restored.w);
  r.restore("solid/v", *restored.v);
  r.restore("modulus", *restored.e);
  r.restore("solid_p2/w", *restored.w2);
  r.restore("solid_p2/v", *restored.v2);
  for (auto [a, b] :
       {std::pair{expected.w, restored.w}, std::pair{expected.v, restored.v},
        std::pair{expected.e, restored.e}, std::pair{expected.w2, restored.w2},
        std::pair{expected.v2, restored.v2}})
  {
    auto x = a->x()->array(), y = b->x()->array();
    ASSERT_EQ(x.size(), y.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < x.size(); ++i)
      differ += x[i] != y[i];
    EXPECT_EQ(differ, 0u) << "of " << x.size() << " dofs (owned and ghost)";
  }
  // Each rank asks for keys that other ranks wrote, in another order.
  std::vector<std::int64_t> keys;
  for (std::int64_t k = 39 - rank_of(comm); k >= 0; k -= 2)
    keys.push_back(3 * k + 1);
  EXPECT_EQ(r.rows("coupling/V", keys), row_values(keys));
  EXPECT_EQ(r.row_width("coupling/V"), 2);
  EXPECT_EQ(r.scalar("time"), 0.125);
  EXPECT_EQ(r.integer("step"), 25);
  EXPECT_EQ(r.vector("coupling/omega_history"),
            (std::vector<double>{0.3, -0.7, 1e-300}));
  EXPECT_EQ(r.names(),
            (std::vector<std::string>{
                "coupling/V", "coupling/omega_history", "modulus", "solid/v",
                "solid/w", "solid_p2/v", "solid_p2/w", "step", "time"}));
}

/// The message of the CheckpointError `f` throws (on every rank alike).
template <typename F>
std::string error_of(MPI_Comm comm, F f)
{
  std::string message;
  try
  {
    f();
  }
  catch (const checkpoint::CheckpointError& e)
  {
    message = e.what();
  }
  // The failure must be collective: every rank got one.
  int got = !message.empty(), all;
  MPI_Allreduce(&got, &all, 1, MPI_INT, MPI_MIN, comm);
  EXPECT_EQ(all, 1) << "not every rank failed";
  return message;
}

MPI_Comm self_on_rank0(MPI_Comm comm)
{
  MPI_Comm sub;
  MPI_Comm_split(comm, rank_of(comm) == 0 ? 0 : MPI_UNDEFINED, 0, &sub);
  return sub;
}

std::string read_bytes(const fs::path& p)
{
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}
void write_bytes(const fs::path& p, const std::string& s)
{
  std::ofstream(p, std::ios::binary) << s;
}
} // namespace

TEST(Checkpoint, SameAndOtherNumberOfRanksReadBackExactly)
{
  MPI_Comm world = MPI_COMM_WORLD;
  const fs::path dir = scratch(world, "ranks");
  // N ranks write; N ranks and 1 rank read.
  write_state(world, dir / "world.h5", "case-A");
  check_state(world, dir / "world.h5", "case-A");
  MPI_Comm one = self_on_rank0(world);
  if (one != MPI_COMM_NULL)
  {
    check_state(one, dir / "world.h5", "case-A");
    // 1 rank writes; N ranks read.
    write_state(one, dir / "one.h5", "case-A");
    MPI_Comm_free(&one);
  }
  MPI_Barrier(world);
  check_state(world, dir / "one.h5", "case-A");
  if (rank_of(world) == 0)
  {
    EXPECT_FALSE(fs::exists(dir / "world.h5.tmp"));
  }
}

TEST(Checkpoint, CaseIdentitiesAreComparedKeyByKey)
{
  // A case's identity is a TOML document: the refusal names the key, and a
  // key only one side has (added to anxfsi since) reads as such.
  MPI_Comm comm = MPI_COMM_WORLD;
  const fs::path file = scratch(comm, "identity") / "state.h5";
  write_state(comm, file,
              "[fluid]\nviscosity = 0.00345\n\n[time]\ndt = 0.005\n");
  checkpoint::Reader r(comm, file);
  std::string m =
      error_of(comm,
               [&]
               {
                 r.require_identity("[fluid]\nvelocity_degree = 1\nviscosity = "
                                    "0.00345\n\n[time]\ndt = 0.005\n");
               });
  EXPECT_NE(m.find("'[fluid] velocity_degree = 1' in this run, not in the "
                   "checkpoint"),
            std::string::npos)
      << m;
  m = error_of(comm,
               [&] { r.require_identity("[fluid]\nviscosity = 0.00345\n"); });
  EXPECT_NE(m.find("'[time] dt = 0.005' in the checkpoint, not in this run"),
            std::string::npos)
      << m;
  m = error_of(comm,
               [&] {
                 r.require_identity(
                     "[fluid]\nviscosity = 0.004\n\n[time]\ndt = 0.005\n");
               });
  EXPECT_NE(m.find("'[fluid] viscosity = 0.00345' in the checkpoint, "
                   "'[fluid] viscosity = 0.004' in this run"),
            std::string::npos)
      << m;
  // The same keys and values in another order are the same case.
  EXPECT_NO_THROW(r.require_identity(
      "[time]\ndt = 0.005\n\n[fluid]\nviscosity = 0.00345\n"));
}

TEST(Checkpoint, MismatchedReadsAreRefusedNamingTheCause)
{
  MPI_Comm comm = MPI_COMM_WORLD;
  const fs::path dir = scratch(comm, "mismatch");
  const fs::path file = dir / "state.h5";
  write_state(comm, file, "case-A");
  checkpoint::Reader r(comm, file);
  Spaces s(box(comm));
  State state(s, false);

  EXPECT_NE(error_of(comm, [&] { r.require_identity("case-B"); })
                .find("written for another case: 'case-A' in the checkpoint, "
                      "'case-B' in this run"),
            std::string::npos);
  std::string m = error_of(comm, [&] { r.restore("fluid/u", *state.v); });
  EXPECT_NE(m.find("no entry 'fluid/u'"), std::string::npos) << m;
  EXPECT_NE(m.find("solid/w"), std::string::npos) << m; // lists what it has
  m = error_of(comm, [&] { r.restore("modulus", *state.v); });
  EXPECT_NE(m.find("holds element"), std::string::npos) << m;
  m = error_of(comm, [&] { r.scalar("step"); });
  EXPECT_NE(m.find("is a integer, not a scalar"), std::string::npos) << m;
  m = error_of(comm,
               [&] { r.rows("coupling/V", std::vector<std::int64_t>{2}); });
  EXPECT_NE(m.find("key 2 is missing"), std::string::npos) << m;

  Spaces other(box(comm, 5));
  State on_other(other, false);
  m = error_of(comm, [&] { r.restore("solid/v", *on_other.v); });
  EXPECT_NE(m.find("written on another mesh"), std::string::npos) << m;

  // Names that would break the layout are refused before anything is written.
  checkpoint::Writer w(comm, dir / "names.h5", "case-A");
  m = error_of(comm, [&] { w.add_scalar("../x", 1.0); });
  EXPECT_NE(m.find("use letters"), std::string::npos) << m;
  w.add_scalar("a/b", 1.0);
  m = error_of(comm, [&] { w.add_scalar("a", 1.0); });
  EXPECT_NE(m.find("clashes"), std::string::npos) << m;
}

TEST(Checkpoint, DamagedFilesAreRefusedNamingTheCause)
{
  MPI_Comm comm = MPI_COMM_WORLD;
  const fs::path dir = scratch(comm, "damaged");
  const fs::path good = dir / "good.h5";
  write_state(comm, good, "case-A");
  const std::string bytes = read_bytes(good);

  // Where the values of "solid/v" sit in the file (contiguous dataset).
  haddr_t offset = 0;
  {
    hid_t f = H5Fopen(good.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    hid_t d = H5Dopen2(f, "/data/solid/v/vertex/values", H5P_DEFAULT);
    offset = H5Dget_offset(d);
    H5Dclose(d);
    H5Fclose(f);
  }
  ASSERT_NE(offset, HADDR_UNDEF);
  ASSERT_LT(offset + 64, bytes.size());

  struct Damage
  {
    std::string name, content, message;
  };
  std::string flipped = bytes;
  flipped[offset + 20] ^= 0x10; // one bit of one value
  std::string header = bytes;
  for (int i = 0; i < 16; ++i)
    header[i + 40] ^= 0x5a; // the superblock (checksummed)
  const std::vector<Damage> damages = {
      {"truncated", bytes.substr(0, bytes.size() / 2), "truncated or corrupt"},
      {"cut_last_byte", bytes.substr(0, bytes.size() - 1),
       "truncated or corrupt"},
      {"empty", "", "truncated or corrupt"},
      {"garbage", std::string(4096, '\x7f'), "truncated or corrupt"},
      {"superblock", header, "truncated or corrupt"},
      {"flipped_value", flipped, "checksum mismatch"},
  };
  for (const Damage& d : damages)
  {
    const fs::path p = dir / (d.name + ".h5");
    if (rank_of(comm) == 0)
      write_bytes(p, d.content);
    MPI_Barrier(comm);
    const std::string m = error_of(comm,
                                   [&]
                                   {
                                     checkpoint::Reader r(comm, p);
                                     Spaces s(box(comm));
                                     State state(s, false);
                                     r.restore("solid/v", *state.v);
                                   });
    EXPECT_NE(m.find(d.message), std::string::npos) << d.name << ": " << m;
    EXPECT_NE(m.find(p.filename().string()), std::string::npos)
        << d.name << ": " << m;
  }

  // An HDF5 file that is not a checkpoint, and one from a future format.
  const fs::path foreign = dir / "foreign.h5", future = dir / "future.h5";
  {
    checkpoint::Hdf5File f = checkpoint::Hdf5File::create(comm, foreign);
    f.set_attribute("/", "something", "else");
    f.close();
    checkpoint::Hdf5File g = checkpoint::Hdf5File::create(comm, future);
    g.set_attribute("/", "format", "anxfsi-checkpoint");
    g.set_attribute("/", "version", std::int64_t(99));
    g.close();
  }
  std::string m = error_of(comm, [&] { checkpoint::Reader r(comm, foreign); });
  EXPECT_NE(m.find("not an anxfsi checkpoint"), std::string::npos) << m;
  m = error_of(comm, [&] { checkpoint::Reader r(comm, future); });
  EXPECT_NE(m.find("format version 99, this build reads 1"), std::string::npos)
      << m;
  m = error_of(comm, [&] { checkpoint::Reader r(comm, dir / "absent.h5"); });
  EXPECT_NE(m.find("absent.h5: no such checkpoint file"), std::string::npos)
      << m;
}

TEST(Checkpoint, InterruptedWritesLeaveThePreviousCheckpoint)
{
  MPI_Comm comm = MPI_COMM_WORLD;
  const fs::path dir = scratch(comm, "interrupted");
  write_state(comm, checkpoint::step_file(dir, 10), "case-A");

  // A write killed before its rename: a half-written temporary of step 20.
  const fs::path step20 = checkpoint::step_file(dir, 20);
  if (rank_of(comm) == 0)
    write_bytes(step20.string() + ".tmp",
                read_bytes(checkpoint::step_file(dir, 10)).substr(0, 3000));
  // A writer that fails (here: is abandoned) before commit leaves nothing.
  {
    Spaces s(box(comm));
    State state(s, true);
    checkpoint::Writer w(comm, checkpoint::step_file(dir, 30), "case-A");
    w.add("solid/v", *state.v);
  }
  // A later checkpoint damaged on disk after its commit.
  if (rank_of(comm) == 0)
  {
    const std::string b = read_bytes(checkpoint::step_file(dir, 10));
    write_bytes(checkpoint::step_file(dir, 40), b.substr(0, b.size() / 3));
  }
  MPI_Barrier(comm);
  EXPECT_FALSE(fs::exists(checkpoint::step_file(dir, 30)));
  EXPECT_FALSE(fs::exists(checkpoint::step_file(dir, 30).string() + ".tmp"));

  const fs::path found = checkpoint::latest(comm, dir);
  EXPECT_EQ(found, checkpoint::step_file(dir, 10));
  check_state(comm, found, "case-A");

  // Rewriting a checkpoint in place: until commit the old one stays valid.
  {
    checkpoint::Writer w(comm, found, "case-B");
    w.add_scalar("time", 9.0);
    check_state(comm, found, "case-A");
    w.commit();
  }
  checkpoint::Reader r(comm, found);
  EXPECT_EQ(r.identity(), "case-B");
  EXPECT_EQ(r.scalar("time"), 9.0);

  const fs::path empty = scratch(comm, "none");
  const std::string m =
      error_of(comm, [&] { checkpoint::latest(comm, empty); });
  EXPECT_NE(m.find("no readable checkpoint"), std::string::npos) << m;
}
