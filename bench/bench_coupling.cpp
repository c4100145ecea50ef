// Benchmark of the coupling component: set-up and transfer times of the
// Γ_FSI map on the aneurysm meshes, the cost of an IQN-ILS update (its QR
// rebuilt from all kept columns) at their interface sizes, and
// sub-iterations of the accelerators on model maps over a sweep of the
// added-mass strength.
//
// Run: mpirun -n <ranks> build/bench/bench_coupling [level ...]
// (levels of meshing::aneurysm_sizes; default: coarse medium).
#include "anxfsi/core/tagged_mesh.h"
#include "anxfsi/core/tet_mesh.h"
#include "anxfsi/coupling/coupling_errors.h"
#include "anxfsi/coupling/coupling_loop.h"
#include "anxfsi/coupling/interface_map.h"
#include "anxfsi/coupling/iqn_ils.h"
#include "anxfsi/coupling/model_fixed_point.h"
#include "meshing/benchmark_family.h"
#include <basix/finite-element.h>
#include <dolfinx/common/IndexMap.h>
#include <dolfinx/common/log.h>
#include <dolfinx/fem/DofMap.h>
#include <dolfinx/fem/utils.h>
#include <iomanip>
#include <iostream>
#include <mpi.h>
#include <petscsys.h>
#include <sstream>

using namespace anxfsi;

namespace
{
int rank()
{
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

/// Slowest rank's time of f(), best of `repeats` (seconds per call).
template <typename F>
double time_max(F&& f, int calls, int repeats = 10)
{
  double best = 1e300;
  for (int k = 0; k < repeats; ++k)
  {
    MPI_Barrier(MPI_COMM_WORLD);
    const double t0 = MPI_Wtime();
    for (int c = 0; c < calls; ++c)
      f();
    double t = (MPI_Wtime() - t0) / calls, slowest = 0;
    MPI_Allreduce(&t, &slowest, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    best = std::min(best, slowest);
  }
  return best;
}

/// Seconds per IQN-ILS update (slowest rank, best of 10) with `columns`
/// kept columns on an interface vector of `local` entries per rank: every
/// next() adds a column and drops the oldest, so each timed call rebuilds
/// the QR of `columns` columns (no filter: the columns are independent).
double iqn_update_time(std::size_t local, int columns)
{
  coupling::IqnIls iqn(MPI_COMM_WORLD, 0.1, 1000, 0.0, columns);
  iqn.start_step();
  std::vector<double> x(local, 0.0), r(local);
  int call = 0;
  auto update = [&]
  {
    ++call;
    for (std::size_t j = 0; j < local; ++j)
      r[j] = std::sin(0.37 * j * call + rank() + call);
    x = iqn.next(x, r);
  };
  for (int k = 0; k <= columns; ++k)
    update();
  return time_max(update, 3);
}

std::shared_ptr<dolfinx::fem::FunctionSpace> p1_vector(const TaggedMesh& m)
{
  const basix::FiniteElement e = basix::create_element(
      basix::element::family::P, basix::cell::type::tetrahedron, 1,
      basix::element::lagrange_variant::equispaced, false);
  return std::make_shared<dolfinx::fem::FunctionSpace>(
      dolfinx::fem::create_functionspace(m.mesh, e, 3));
}

std::int64_t global_nodes(const dolfinx::fem::FunctionSpace& V)
{
  return V.dofmap()->index_map->size_global();
}

void interface_map_table(const std::vector<std::string>& levels)
{
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (rank() == 0)
    std::cout << "\nInterfaceMap on R (" << size << " ranks; times of the "
              << "slowest rank, best of 10)\n"
              << std::left << std::setw(8) << "level" << std::right
              << std::setw(9) << "N_fsi" << std::setw(10) << "fluid"
              << std::setw(10) << "solid" << std::setw(12) << "set-up ms"
              << std::setw(12) << "f->s us" << std::setw(12) << "s->f us"
              << std::setw(12) << "f->i us" << std::setw(12) << "i->f us"
              << "\n";
  for (const std::string& level : levels)
  {
    DomainMeshes serial;
    if (rank() == 0)
      serial = split_fluid_solid(
          meshing::mesh_aneurysm({}, meshing::aneurysm_sizes(level)));
    std::int64_t n = serial.num_interface_nodes;
    MPI_Bcast(&n, 1, MPI_INT64_T, 0, MPI_COMM_WORLD);
    const TaggedMesh fluid = distribute(MPI_COMM_WORLD, serial.fluid, 1e-3);
    const TaggedMesh solid = distribute(MPI_COMM_WORLD, serial.solid, 1e-3);
    serial = {};
    auto Vf = p1_vector(fluid);
    auto Vs = p1_vector(solid);
    const double setup =
        time_max([&] { coupling::InterfaceMap map(*Vf, *Vs, n); }, 1);
    const coupling::InterfaceMap map(*Vf, *Vs, n);
    auto blocks = [](const dolfinx::fem::FunctionSpace& V)
    {
      const auto im = V.dofmap()->index_map;
      return 3 * std::size_t(im->size_local() + im->num_ghosts());
    };
    std::vector<double> f(blocks(*Vf), 1.0), s(blocks(*Vs), 2.0),
        i(map.interface_size(3), 3.0);
    const int calls = 200;
    const double f2s = time_max([&] { map.fluid_to_solid(f, s, 3); }, calls);
    const double s2f = time_max([&] { map.solid_to_fluid(s, f, 3); }, calls);
    const double f2i =
        time_max([&] { map.fluid_to_interface(f, i, 3); }, calls);
    const double i2f =
        time_max([&] { map.interface_to_fluid(i, f, 3); }, calls);
    if (rank() == 0)
      std::cout << std::left << std::setw(8) << level << std::right
                << std::setw(9) << n << std::setw(10) << global_nodes(*Vf)
                << std::setw(10) << global_nodes(*Vs) << std::fixed
                << std::setprecision(2) << std::setw(12) << 1e3 * setup
                << std::setprecision(1) << std::setw(12) << 1e6 * f2s
                << std::setw(12) << 1e6 * s2f << std::setw(12) << 1e6 * f2i
                << std::setw(12) << 1e6 * i2f << "\n"
                << std::defaultfloat << std::setprecision(6);
  }
}

/// IQN-ILS update times at the interface sizes of the tiny tube, R2 coarse
/// and R2 medium (Γ_FSI nodes of their meshes), against the fluid + wall
/// solve of a sub-iteration (0.07 s on the tiny tube, ~0.3 s on R2 coarse,
/// 2 ranks: docs/reproducing.md, "IQN-ILS: cost of the QR rebuild").
void iqn_update_table()
{
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const std::vector<int> all_columns{10, 25, 50, 100, 200};
  if (rank() == 0)
  {
    std::cout << "\nIQN-ILS update ms (QR of all kept columns rebuilt; " << size
              << " ranks, slowest, best of 10)\n"
              << std::left << std::setw(22) << "interface" << std::right
              << std::setw(8) << "3N";
    for (int columns : all_columns)
      std::cout << std::setw(9) << columns;
    std::cout << "\n";
  }
  const std::vector<std::pair<std::string, std::int64_t>> interfaces{
      {"tube tiny", 321}, {"R2 coarse", 1065}, {"R2 medium", 3365}};
  for (const auto& [name, nodes] : interfaces)
  {
    const std::int64_t begin = nodes * rank() / size,
                       end = nodes * (rank() + 1) / size;
    std::ostringstream line;
    line << std::left << std::setw(22) << name << std::right << std::setw(8)
         << 3 * nodes << std::fixed << std::setprecision(2);
    for (int columns : all_columns)
      line << std::setw(9) << 1e3 * iqn_update_time(3 * (end - begin), columns);
    if (rank() == 0)
      std::cout << line.str() << "\n";
  }
}

/// Sub-iterations to |r|/sqrt(N) < 1e-8, or "div" / "max" on failure.
std::string iterations(const coupling::ModelFixedPoint& model,
                       const std::string& method, double omega)
{
  coupling::CouplingParameters p;
  p.method = coupling::coupling_method(method);
  p.omega = omega;
  p.tolerance = 1e-8;
  p.max_iterations = 1000;
  coupling::CouplingLoop loop(MPI_COMM_WORLD, p, model.num_nodes());
  std::vector<double> x(model.local_size(), 0.0);
  try
  {
    return std::to_string(
        loop.solve(1, x, [&model](auto x, auto y) { model.apply(x, y); })
            .iterations);
  }
  catch (const coupling::CouplingError& e)
  {
    return e.residuals().back() > e.residuals().front() ? "div" : "max";
  }
}

void accelerator_table(double beta)
{
  const int n = 300; // 100 interface nodes
  if (rank() == 0)
  {
    std::cout << "\nSub-iterations to |r|/sqrt(N) < 1e-8 on y = G x + b"
              << (beta > 0
                      ? " + " + std::to_string(beta).substr(0, 4) + " tanh(x)"
                      : "")
              << ", n = " << n << ", eig(G) in [-rho, -rho/20]"
              << " (max 1000; div: diverged)\n"
              << std::setw(6) << "rho" << std::setw(10) << "plain"
              << std::setw(12) << "const 0.1" << std::setw(12) << "const 0.5"
              << std::setw(10) << "aitken" << std::setw(10) << "iqn_ils"
              << "\n";
  }
  for (double rho : {0.5, 0.7, 0.9, 0.95, 0.99, 1.1, 1.3, 1.5})
  {
    const coupling::ModelFixedPoint model(
        MPI_COMM_WORLD, coupling::ModelFixedPoint::added_mass(n, rho), beta);
    const std::string row[5] = {
        iterations(model, "constant", 1.0), iterations(model, "constant", 0.1),
        iterations(model, "constant", 0.5), iterations(model, "aitken", 0.1),
        iterations(model, "iqn_ils", 0.1)};
    if (rank() == 0)
      std::cout << std::setw(6) << rho << std::setw(10) << row[0]
                << std::setw(12) << row[1] << std::setw(12) << row[2]
                << std::setw(10) << row[3] << std::setw(10) << row[4] << "\n";
  }
}
} // namespace

int main(int argc, char** argv)
{
  PetscInitialize(&argc, &argv, nullptr, nullptr);
  loguru::g_stderr_verbosity = loguru::Verbosity_WARNING;
  {
    std::vector<std::string> levels(argv + 1, argv + argc);
    if (levels.empty())
      levels = {"coarse", "medium"};
    interface_map_table(levels);
    iqn_update_table();
    accelerator_table(0.0);
    accelerator_table(0.05);
  }
  PetscFinalize();
  return 0;
}
