// The wall's modified Newton in a coupling loop (reuse_jacobian): a P2-P1
// box under nodal forces that grow from step to step, each step solved
// three times with loads 2 % apart (what coupling sub-iterations do). The
// kept factorisation must serve them all (refactorised only when the
// increments stop contracting fast), and every solve must give full
// Newton's solution to the Newton tolerance.
// ctest-ranks: 1 2
// ctest-libs: anxfsi_solid
#include "anxfsi/core/tags.h"
#include "anxfsi/solid/hyperelasticity.h"
#include "test_solid_box.h"
#include <cmath>
#include <dolfinx/mesh/utils.h>
#include <gtest/gtest.h>
#include <xtensor/xmath.hpp>
#include <xtensor/xview.hpp>

using namespace anxfsi;

namespace
{
constexpr double tolerance = 1e-12; // m, the increment error of a solve
constexpr double dt = 1e-3;         // s

/// The artery box with its face X = 1 mm as Γ_FSI, where the loads act.
TaggedMesh loaded_box()
{
  TaggedMesh box = artery_box(MPI_COMM_WORLD, 3);
  const std::vector<std::int32_t> face = dolfinx::mesh::locate_entities(
      *box.mesh, 2,
      [](const xt::xtensor<double, 2>& x)
      { return xt::eval(xt::isclose(xt::row(x, 0), 1e-3)); });
  std::vector<std::int32_t> values(box.facet_tags->values().begin(),
                                   box.facet_tags->values().end());
  const auto facets = box.facet_tags->indices();
  for (std::size_t k = 0; k < facets.size(); ++k)
    if (std::binary_search(face.begin(), face.end(), facets[k]))
      values[k] = tags::fsi;
  std::vector<std::int32_t> indices(facets.begin(), facets.end());
  box.facet_tags = std::make_shared<dolfinx::mesh::MeshTags<std::int32_t>>(
      box.mesh, 2, std::move(indices), std::move(values));
  return box;
}

solid::SolidParameters wall(bool reuse)
{
  solid::SolidParameters p;
  p.displacement_degree = 2;
  p.clamped_facets.clear();
  p.newton_monitor = false;
  p.reuse_jacobian = reuse;
  p.reuse_contraction = 0.5; // as a coupled run sets them
  p.newton_increment_atol = tolerance;
  return p;
}

/// Nodal forces [N] on Γ_FSI pulling it outwards and sideways, `scale`
/// times a field that varies over the face.
void set_load(solid::Hyperelasticity& s, double scale)
{
  auto f = s.nodal_force();
  const auto& x = s.vertex_space()->tabulate_dof_coordinates(false);
  std::span<double> values = f->x()->mutable_array();
  for (std::size_t i = 0; i < values.size() / 3; ++i)
  {
    const double Y = x[3 * i + 1] / 1e-3, Z = x[3 * i + 2] / 1e-3;
    const bool on_face = std::abs(x[3 * i] - 1e-3) < 1e-9;
    values[3 * i] = on_face ? scale * (1 + Y * Z) : 0.0;
    values[3 * i + 1] = on_face ? 0.3 * scale * Y : 0.0;
    values[3 * i + 2] = 0;
  }
}

double max_difference(std::span<const double> a, std::span<const double> b)
{
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    m = std::max(m, std::abs(a[i] - b[i]));
  MPI_Allreduce(MPI_IN_PLACE, &m, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return m;
}
} // namespace

TEST(SolidChord, KeepsTheFactorisationAndFullNewtonsSolution)
{
  const TaggedMesh box = loaded_box();
  solid::Hyperelasticity chord(box, wall(true)), newton(box, wall(false));
  for (solid::Hyperelasticity* s : {&chord, &newton})
    for (int axis = 0; axis < 3; ++axis)
      s->add_symmetry_plane(axis);

  int factorisations = 0, chord_iterations = 0, newton_iterations = 0;
  double largest = 0, u_max = 0;
  for (int n = 0; n < 6; ++n)
  {
    for (int k = 0; k < 3; ++k)
    {
      // Up to 1.5 % strain at the last step: the tangent changes visibly.
      const double scale = 2e-3 * (n + 1) * (1 + 0.02 * k);
      set_load(chord, scale);
      set_load(newton, scale);
      const solid::NewtonReport a = chord.solve_step(n * dt, dt);
      const solid::NewtonReport b = newton.solve_step(n * dt, dt);
      factorisations += a.factorisations;
      chord_iterations += a.iterations;
      newton_iterations += b.iterations;
      largest = std::max(largest,
                         max_difference(chord.displacement()->x()->array(),
                                        newton.displacement()->x()->array()));
      u_max = max_difference(
          newton.displacement()->x()->array(),
          std::vector<double>(newton.displacement()->x()->array().size(), 0.0));
    }
    chord.advance();
    newton.advance();
  }
  std::cout << "18 solves: chord " << chord_iterations << " iterations, "
            << factorisations << " factorisations; full Newton "
            << newton_iterations << "; max |u| " << u_max
            << " m, max |u_chord - u_newton| " << largest << " m\n";
  EXPECT_GT(u_max, 1e-5);
  // Both stop at an estimated error of `tolerance`.
  EXPECT_LT(largest, 10 * tolerance);
  EXPECT_LE(factorisations, 2);
}
