// Pressure-space approximation of the Schur complement of the
// time-discrete, VMS-stabilised Navier-Stokes Jacobian, as a PETSc shell
// preconditioner.
#pragma once

#include <dolfinx/fem/Constant.h>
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
/// the reaction dominates (low frequencies, small dt), like M_p / mu where
/// the viscosity does (steady flow, fine meshes) and like K_p D_p^-1 M_p
/// where the flow crosses cells within a step (D_p: the convection on the
/// pressure space). The inverse is approximated by
///
///     S^-1 ~ K_w^-1 + M_v^-1 + M^-1 D_w K_w^-1
///
/// (forms/_fluid_common.py): K_w the Laplacian weighted by
/// 1/(rho bdf0) + c_pspg tau_M / rho, inverted by one BoomerAMG V-cycle
/// with Dirichlet rows on the traction boundaries (where the traction sets
/// the pressure); M_v the lumped pressure mass weighted by
/// 1/(mu + c_lsic rho tau_C); D_w the pressure convection (weight c_conv),
/// M the lumped pressure mass. With all weights zero this is Cahouet and
/// Chabard's (1988) approximation; c_conv = 1 adds the pressure
/// convection-diffusion (PCD) term of Kay, Loghin and Wathen (2002);
/// c_pspg and c_lsic account for the stabilisation's pressure block and
/// grad-div term.
class PressureSchurPreconditioner
{
public:
  using T = PetscScalar;

  struct Weights
  {
    double pspg = 0;       ///< c_pspg: PSPG block in the Laplacian
    double lsic = 0;       ///< c_lsic: grad-div term in the mass
    double convection = 0; ///< c_conv: pressure convection (PCD)
  };

  /// @param[in] Q the pressure space (collapsed)
  /// @param[in] laplacian K_w; @param[in] viscous_mass row sums of M_v;
  /// @param[in] convection D_w; @param[in] mass row sums of M (forms on Q)
  /// @param[in] inv_reaction, weights the forms' constants 1/(rho bdf0) and
  /// (c_pspg, c_lsic, c_conv), set by this class
  /// @param[in] traction_bcs pressure dofs of Q with Dirichlet rows in K_w
  /// @param[in] schur_to_q local Q dof of each local entry of the Schur
  /// vector (the field-split ordering of the owned pressure dofs)
  PressureSchurPreconditioner(
      std::shared_ptr<const dolfinx::fem::FunctionSpace> Q,
      std::shared_ptr<const dolfinx::fem::Form<T>> laplacian,
      std::shared_ptr<const dolfinx::fem::Form<T>> viscous_mass,
      std::shared_ptr<const dolfinx::fem::Form<T>> convection,
      std::shared_ptr<const dolfinx::fem::Form<T>> mass,
      std::shared_ptr<dolfinx::fem::Constant<T>> inv_reaction,
      const std::shared_ptr<dolfinx::fem::Constant<T>>& weights,
      std::vector<std::shared_ptr<const dolfinx::fem::DirichletBC<T>>>
          traction_bcs,
      std::vector<std::int32_t> schur_to_q, Weights w);
  ~PressureSchurPreconditioner();
  PressureSchurPreconditioner(const PressureSchurPreconditioner&) = delete;
  PressureSchurPreconditioner&
  operator=(const PressureSchurPreconditioner&) = delete;

  /// Make pc (the Schur block's preconditioner) apply this approximation.
  void attach(PC pc);

  /// Reassemble the operators for the current iterate and mesh and set up
  /// the AMG; reaction = rho bdf0 [kg/(m^3 s)] (0 for steady problems).
  /// With reuse_laplacian, K_w and its AMG are kept when neither the
  /// reaction nor the mesh geometry changed since they were built (K_w
  /// depends on nothing else unless c_pspg != 0): the same operator a
  /// rebuild would give, bit for bit.
  /// @return whether K_w and its AMG were rebuilt
  bool update(double reaction);

  /// Keep K_w and its AMG while reaction and geometry are unchanged.
  void set_reuse_laplacian(bool reuse) { _reuse_laplacian = reuse; }

private:
  static PetscErrorCode apply(PC pc, Vec x, Vec y);
  void assemble(Mat A, const dolfinx::fem::Form<T>& form, bool with_bcs);
  void assemble_lumped(dolfinx::la::Vector<T>& m,
                       const dolfinx::fem::Form<T>& form);

  std::shared_ptr<const dolfinx::fem::FunctionSpace> _Q;
  std::shared_ptr<const dolfinx::fem::Form<T>> _laplacian, _viscous_mass,
      _convection, _mass;
  std::shared_ptr<dolfinx::fem::Constant<T>> _inv_reaction;
  std::vector<std::shared_ptr<const dolfinx::fem::DirichletBC<T>>> _bcs;
  std::vector<std::int32_t> _schur_to_q;
  Weights _weights;
  bool _use_laplacian = false; // K_w is not zero (transient, or PSPG)
  bool _reuse_laplacian = false;
  double _built_reaction = -1;         // reaction of the K_w in _K (-1: none)
  std::vector<double> _built_geometry; // mesh nodes when _K was built
  dolfinx::la::Vector<T> _m_viscous, _m;
  Mat _K = nullptr, _D = nullptr;
  PC _amg = nullptr;
  Vec _xq = nullptr, _yq = nullptr, _zq = nullptr;
};
} // namespace anxfsi::fluid
