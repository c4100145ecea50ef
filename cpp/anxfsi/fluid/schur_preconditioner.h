// Cahouet-Chabard approximation of the pressure Schur complement of the
// time-discrete Navier-Stokes Jacobian, as a PETSc shell preconditioner.
#pragma once

#include <dolfinx/fem/DirichletBC.h>
#include <dolfinx/fem/Form.h>
#include <dolfinx/fem/FunctionSpace.h>
#include <dolfinx/la/Vector.h>
#include <memory>
#include <petscpc.h>
#include <vector>

namespace anxfsi::fluid
{
/// For the velocity block A = rho bdf0 M + viscous + convective terms, the
/// Schur complement S = C + B A^-1 B^T behaves like K_p / (rho bdf0) where
/// the reaction dominates (low frequencies, small dt) and like M_p / mu
/// where the viscosity does (steady flow, fine meshes). Its inverse is
/// approximated by the inverse sum
///
///     S^-1 ~ rho bdf0 K_p^-1 + M_p^-1,
///
/// K_p the pressure Laplacian (Dirichlet on the traction boundaries, where
/// the pressure is set by the traction), inverted by one BoomerAMG V-cycle,
/// and M_p the lumped pressure mass weighted by 1/mu (Carreau viscosity of
/// the current iterate). Unlike "selfp" (B diag(A)^-1 B^T), whose
/// low-frequency spectrum is off by (k h)^2 in the viscous regime, this
/// keeps the growth of the Krylov iterations under refinement small.
class CahouetChabardPreconditioner
{
public:
  using T = PetscScalar;

  /// @param[in] Q the pressure space (collapsed)
  /// @param[in] laplacian bilinear form K_p on Q
  /// @param[in] weighted_mass linear form int q / mu on Q (row sums of M_p)
  /// @param[in] traction_bcs pressure dofs of Q held at zero in K_p
  /// @param[in] schur_to_q local Q dof of each local entry of the Schur
  /// vector (the field-split ordering of the owned pressure dofs)
  CahouetChabardPreconditioner(
      std::shared_ptr<const dolfinx::fem::FunctionSpace> Q,
      std::shared_ptr<const dolfinx::fem::Form<T>> laplacian,
      std::shared_ptr<const dolfinx::fem::Form<T>> weighted_mass,
      std::vector<std::shared_ptr<const dolfinx::fem::DirichletBC<T>>>
          traction_bcs,
      std::vector<std::int32_t> schur_to_q);
  ~CahouetChabardPreconditioner();
  CahouetChabardPreconditioner(const CahouetChabardPreconditioner&) = delete;
  CahouetChabardPreconditioner&
  operator=(const CahouetChabardPreconditioner&) = delete;

  /// Make pc (the Schur block's preconditioner) apply this approximation.
  void attach(PC pc);

  /// Reassemble K_p and M_p for the current iterate and mesh and set up
  /// the AMG; reaction = rho bdf0 [kg/(m^3 s)] (0 for steady problems).
  void update(double reaction);

private:
  static PetscErrorCode apply(PC pc, Vec x, Vec y);

  std::shared_ptr<const dolfinx::fem::FunctionSpace> _Q;
  std::shared_ptr<const dolfinx::fem::Form<T>> _laplacian, _weighted_mass;
  std::vector<std::shared_ptr<const dolfinx::fem::DirichletBC<T>>> _bcs;
  std::vector<std::int32_t> _schur_to_q;
  double _reaction = 0;
  dolfinx::la::Vector<T> _mass;
  Mat _K = nullptr;
  PC _amg = nullptr;
  Vec _xq = nullptr, _yq = nullptr;
};
} // namespace anxfsi::fluid
