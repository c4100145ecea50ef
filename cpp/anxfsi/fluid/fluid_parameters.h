// Physical and numerical parameters of the incompressible fluid solver, and
// the [fluid] section of a case file that sets them (read, defaults and
// checks in this one place).
#pragma once

#include "anxfsi/fluid/outlet_law.h"
#include "anxfsi/fluid/viscosity_laws.h"
#include <map>
#include <string>
#include <vector>

namespace anxfsi::config
{
class TableReader;
}

namespace anxfsi::fluid
{
/// Linear solver defaults for the Newton systems; any `fluid_` PETSc option
/// given by the user overrides them.
enum class LinearSolver
{
  /// GMRES + Schur-complement fieldsplit (velocity | pressure): ILU(0) on
  /// the velocity block of a time step (BoomerAMG if steady), the Schur
  /// block as SchurPreconditioner says.
  fieldsplit_amg,
  /// MUMPS LU: robust reference for small problems.
  direct,
};

/// Approximation of the pressure Schur complement in fieldsplit_amg.
/// Cahouet-Chabard's iterations are cheaper (no B diag(A)^-1 B^T product, a
/// Laplacian AMG) and grow more slowly under refinement than selfp's;
/// steady solves (no reaction term) favour selfp. The iteration counts and
/// times: docs/reproducing.md, "Fluid linear solver"
/// (bench/bench_fluid_solvers.sh).
enum class SchurPreconditioner
{
  /// BoomerAMG on C - B diag(A)^-1 B^T (PETSc's "selfp"): diag(A) carries
  /// the viscous and convective terms at the mesh scale, so the
  /// approximation degrades under refinement.
  selfp,
  /// rho bdf0 AMG(K_p)^-1 + M_v^-1, M_v the lumped pressure mass weighted
  /// by 1/(mu + rho tau_C) (PressureSchurPreconditioner): Cahouet-Chabard
  /// with the grad-div term of the stabilisation.
  cahouet_chabard,
  /// cahouet_chabard plus the pressure convection term of PCD
  /// (PressureSchurPreconditioner): more iterations here.
  pcd,
};

/// Time discretisation of the nonlinear terms (the time derivative is BDF
/// either way, see FluidParameters::bdf_order).
enum class FluidScheme
{
  /// Fully implicit: Newton on the residual of the step (reference).
  newton,
  /// The convective velocity, the viscosity, the VMS parameters and the
  /// backflow switch from the velocity extrapolated from the two previous
  /// levels, u* = (1 + w) u_n - w u_nm1 (w = dt / dt_prev; u* = u_n in the
  /// first BDF1 step and with bdf_order 1), ALE convective velocity u* - w_m:
  /// one linear solve per step (per coupling sub-iteration). The resistance
  /// outlet stays implicit (NavierStokes::solve_step).
  semi_implicit,
};

/// How NavierStokes::compute_wall_shear_stress recovers the WSS on Γ_FSI.
enum class WssRecovery
{
  /// Lumped boundary L2 projection of the tangential viscous traction of
  /// each wall facet's cell (cellwise-constant P1 gradient).
  projection,
  /// Boundary flux (variationally consistent): the nodal wall force (minus
  /// the momentum residual at the wall dofs, as NavierStokes::wall_force)
  /// over the lumped nodal wall area, its part along the nodal normal
  /// removed (Brunatova, Dokken, Valen-Sendstad and Hron, IJNMBE 41 (2025)
  /// e70086). Nodes on the inlet/outlet rims keep the projected value.
  boundary_flux,
};

/// The shape of a velocity inlet's Poiseuille profile (NavierStokes::
/// set_inflow_rate).
enum class InletProfile
{
  /// ParabolicInlet: the parabola on the disc measured from the inlet
  /// facets (exact for the benchmark's circular sections).
  parabola,
  /// SectionPoissonInlet: -Δ_Γ φ = 1 on the inlet facets, zero on their
  /// rim, for a section of any form.
  poisson,
};

/// Parameters of NavierStokes. All SI. The defaults are those of a case
/// file (docs/case-files.md): members named by a case key in their comment
/// are read from [fluid] by read(); the others are set by the program
/// (app/solver_settings.cpp: the outlet law [boundary.outlet] read, the
/// Newton settings of a coupled run).
struct FluidParameters
{
  double rho = 1000.0; ///< density [kg/m^3]; key `density`
  /// Key `viscosity_model`: the name of a law file of forms/laws/fluid/
  /// (viscosity_laws(); `anxfsi info --laws` lists them).
  std::string viscosity_model = "carreau_yasuda";
  /// The chosen law's constants by key, from its table [fluid.<law>] (the
  /// Newtonian `viscosity` is a key of [fluid] itself); a constant not
  /// given takes the law file's default.
  std::map<std::string, double> viscosity_constants;
  /// Choose `law` with these constants (the others at their defaults).
  void set_viscosity_law(const std::string& law,
                         std::map<std::string, double> constants = {});
  /// The chosen law (@throws ParameterError if no law has that name).
  const ViscosityLaw& viscosity_law() const;
  /// The chosen law's constant `key`: as given, else its default.
  /// @throws ParameterError if it has neither
  double viscosity_constant(const std::string& key) const;

  /// 1 or 2 (BDF2 starts with one BDF1 step); key `bdf_order`.
  int bdf_order = 2;
  /// Key `velocity_degree`: 1 (P1-P1 with residual-based VMS, the default)
  /// or 2 (P2-P1 Taylor-Hood with SUPG and grad-div; semi_implicit scheme
  /// only, rigid and solid-free runs: forms/_fluid_common.py,
  /// discretisation()).
  int velocity_degree = 1;
  /// Key `scheme`: "semi_implicit" or "newton". The default is the one
  /// bench/bench_fluid_scheme.sh selects (docs/reproducing.md, "Fluid time
  /// scheme").
  FluidScheme scheme = FluidScheme::semi_implicit;
  /// Time scale in the transient part of tau_M, (2/dt_stab)^2 [s]; 0 means
  /// the current dt. A fixed value makes the discrete space problem
  /// independent of dt (time-order studies).
  double stabilisation_dt = 0.0;

  /// The outlet's pressure law and backflow stabilisation (from
  /// [boundary.outlet], or [boundary.outlet_1] of several outlets).
  OutletLaw outlet;
  /// The laws of outlets 2, 3, ... (tags::outlet_tag(k); from
  /// [boundary.outlet_k]), each met implicitly (NavierStokes). Empty: one
  /// outlet. The backflow stabilisation is outlet's for all (one form).
  std::vector<OutletLaw> further_outlets;
  /// All outlets' laws, outlet 1 first.
  std::vector<OutletLaw> outlet_laws() const;
  bool windkessel_outlet() const { return outlet.windkessel(); }
  bool flow_dependent_outlet() const { return outlet.flow_dependent(); }
  /// Inflow driven by a pressure (set_inlet_pressure) instead of a
  /// Dirichlet velocity: the inlet gets (mu grad u - p I) n = -P_in n.
  bool pressure_inlet = false;
  /// A velocity inlet's profile shape (from [boundary.inlet] `profile`).
  InletProfile inlet_profile = InletProfile::parabola;

  /// Newton: converged when |F| <= max(atol, rtol |F_0|) (F_0: residual of
  /// the step's first iterate from the previous level, Dirichlet values
  /// imposed; a warm-started re-solve of the same step keeps that F_0) or
  /// when the update |dx| <= stol |x|.
  double newton_rtol = 1e-8;
  double newton_atol = 1e-14;
  double newton_stol = 1e-12;
  int newton_max_iterations = 20;
  /// Key `mass_balance_rtol`: the semi-implicit step conserves mass to
  /// |int div u| <= mass_balance_rtol max(|Q_in|, |Q_out|) (int div u =
  /// Q_out + Q_wall - Q_in: the residual's pressure rows summed); a solve
  /// that leaves more is continued (NavierStokes). 0: off.
  double mass_balance_rtol = 1e-6;
  int mass_balance_max_solves = 3; ///< continued solves per step, at most
  /// A warm-started re-solve of the same step (a coupling sub-iteration)
  /// keeps the Jacobian (semi_implicit: the system matrix) and
  /// preconditioner of the step's previous solve (chord iterations), as
  /// the solid's SolidParameters::reuse_jacobian. They are rebuilt for the
  /// next iteration when one contracts |F| by less than reuse_contraction.
  /// The residual is always the current one (current geometry and wall
  /// velocity), so the tolerances are met as with a fresh matrix.
  bool reuse_jacobian = false;
  double reuse_contraction = 0.1;

  /// Set-up reuse (NavierStokes): keep the field-split preconditioner
  /// while a solve takes at most this factor times the Krylov iterations of
  /// the preconditioner's first solve (0: rebuild for every new matrix, as
  /// before). Experiments: -<prefix>reuse_growth.
  double preconditioner_reuse_growth = 1.5;
  /// Rebuild the Schur approximation's pressure Laplacian and AMG only when
  /// dt or the geometry change (false: for every preconditioner set-up).
  /// Experiments: -<prefix>reuse_laplacian 0.
  bool reuse_laplacian = true;

  /// Key `wss_recovery`: "projection" or "boundary_flux". The projection is
  /// the default since 2026-12-24: on the aneurysm it is the closer to the
  /// Richardson values of the Table 2 spots at L1-L3 and 40x cheaper per
  /// call; the flux wins in thin Stokes layers of a tube
  /// (docs/results/haemodynamics/README.md, section 7).
  WssRecovery wss_recovery = WssRecovery::projection;

  LinearSolver linear_solver = LinearSolver::fieldsplit_amg;
  /// Key `schur_preconditioner`: "cahouet_chabard", "selfp" or "pcd".
  SchurPreconditioner schur_preconditioner =
      SchurPreconditioner::cahouet_chabard;
  /// Default -fluid_ksp_rtol (semi_implicit: min(krylov_rtol, newton_rtol),
  /// so its one solve meets Newton's residual tolerance).
  double krylov_rtol = 1e-8;
  std::string options_prefix = "fluid_"; ///< PETSc options prefix
  bool verbose = false; ///< log every Newton iteration on rank 0

  /// The keys of a case file's [fluid] section with the defaults above,
  /// validated: a bad value fails at its source (FILE:LINE:COL or the
  /// --set override). Finishing the section (unknown keys) is the
  /// caller's.
  static FluidParameters read(config::TableReader& fluid);

  /// @throws ParameterError naming the case key of the first invalid value
  void validate() const;
};

/// The case-file names of the choices.
const char* to_string(FluidScheme scheme);
const char* to_string(SchurPreconditioner schur);
const char* to_string(WssRecovery recovery);
} // namespace anxfsi::fluid
