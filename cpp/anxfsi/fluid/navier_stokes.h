// Rigid- or moving-wall incompressible Navier-Stokes (P1-P1 VMS or P2-P1
// Taylor-Hood, ALE) on a tagged fluid mesh: one Newton solve
// (FluidScheme::newton) or one linear solve (FluidScheme::semi_implicit) per
// time step.
#pragma once

#include "anxfsi/core/tagged_mesh.h"
#include "anxfsi/fluid/fluid_parameters.h"
#include "anxfsi/fluid/outlet_state.h"
#include <dolfinx/fem/Constant.h>
#include <dolfinx/fem/DirichletBC.h>
#include <dolfinx/fem/Form.h>
#include <dolfinx/fem/Function.h>
#include <dolfinx/fem/FunctionSpace.h>
#include <dolfinx/la/Vector.h>
#include <functional>
#include <map>
#include <memory>
#include <petscksp.h>
#include <string>
#include <ufcx.h>
#include <vector>

namespace anxfsi::checkpoint
{
class Writer;
class Reader;
} // namespace anxfsi::checkpoint

namespace anxfsi::fluid
{
/// What one step (or steady solve) did, for logs and benchmarks.
struct StepReport
{
  double t = 0;                  ///< time level solved for [s]
  int newton_iterations = 0;     ///< linear solves (Newton or chord)
  int jacobian_assemblies = 0;   ///< Jacobians (system matrices) assembled
  int preconditioner_setups = 0; ///< velocity-block (field-split) set-ups
  int laplacian_setups = 0;      ///< pressure Laplacian + AMG rebuilds
  int krylov_iterations = 0;     ///< summed over the Newton iterations
  int mass_balance_solves = 0;   ///< of the linear solves: for mass balance
  /// |int div u| / max(|Q_in|, |Q_out|) of the solution (semi-implicit).
  double mass_defect = 0;
  double residual_initial = 0; ///< |F| at the first iterate
  double residual_final = 0;   ///< |F| at the accepted iterate
  bool converged = false;
  double q_in = 0;  ///< inlet flow rate [m^3/s], positive inwards
  double q_out = 0; ///< outflow [m^3/s] of all outlets, positive outwards
  double p_out = 0; ///< outlet (outlet_1's) pressure P [Pa] in the traction
  /// Per outlet (outlet_1 first): outflow [m^3/s] and law pressure P [Pa].
  std::vector<double> q_outlets, p_outlets;
  double time_assemble = 0; ///< wall time [s] in assembly
  double time_solve = 0;    ///< wall time [s] in the linear solver
  double time_setup = 0;    ///< of which preconditioner set-up [s]
  double time_total = 0;    ///< wall time [s] of the whole step
};

/// Incompressible Navier-Stokes on a fluid mesh with facet tags
/// tags::inlet, tags::outlet and tags::fsi (the wall), in ALE form with the
/// convective velocity u - w (w: mesh_velocity()).
///
/// Boundary conditions: Dirichlet velocity inlet_velocity() on the inlet
/// (filled each step by the inflow set with set_inflow_rate() or
/// set_inlet_velocity()), Dirichlet wall_velocity() on Γ_FSI (zero: no-slip),
/// and on the outlet the traction -P n with P = p0 + R Q_out plus backflow
/// stabilisation. Several outlets (tags::outlet_tag(k), laws
/// FluidParameters::outlet_laws()) each get their own P_k = P_k(Q_k).
/// P is re-evaluated from the current iterate before every
/// residual, so at convergence it satisfies the resistance law with the
/// step's own Q_out (implicit, not lagged). FluidScheme::semi_implicit
/// keeps it implicit too: with a velocity inlet the velocity of the linear
/// step does not depend on P (a change of P is exactly a change of the
/// pressure level), so after the solve the pressure is shifted by
/// P(Q_out) - P_used; with a pressure inlet the step iterates the solve
/// (same matrix and preconditioner) until |F| meets the Newton tolerances.
/// With several outlets no shift of the pressure level can meet all laws:
/// the residual carries sum_k P_k(Q_k) b_k (b_k = int_k n . v, and Q_k =
/// b_k . x), so the linear operator is J + sum_k (dP_k/dQ_k) b_k b_k^T,
/// a PETSc low-rank-corrected matrix (MATLRC) on the Krylov side, whose
/// preconditioner is built from J alone. Newton is then exact, and the
/// semi-implicit step (affine in x) is met in its one solve.
///
/// Set-up reuse: the pressure Laplacian of the Schur approximation and its
/// AMG are rebuilt only when rho bdf0 (dt, BDF order) or the mesh
/// geometry changed; the field-split preconditioner (velocity-block ILU,
/// blocks, M_v) is kept across linear solves while its Krylov iterations
/// stay below FluidParameters::preconditioner_reuse_growth times those of
/// its first solve (and rebuilt at once if a solve with it fails). A
/// coupling sub-iteration (solve_step with warm_start) keeps the step's
/// matrix too, with FluidParameters::reuse_jacobian: chord iterations on
/// the residual of the moved mesh, in both schemes.
///
/// The unknown is the mixed (velocity, pressure) function solution(); the
/// collapsed velocity() and pressure() are refreshed after every solve.
class NavierStokes
{
public:
  using T = PetscScalar;
  using Function = dolfinx::fem::Function<T>;

  /// @param[in] domain fluid mesh (cells tags::fluid/sac) with facet tags
  /// @param[in] parameters physics and solver settings
  /// @throws std::runtime_error if the inlet or outlet tag is missing
  NavierStokes(const TaggedMesh& domain, const FluidParameters& parameters);
  ~NavierStokes();
  NavierStokes(const NavierStokes&) = delete;
  NavierStokes& operator=(const NavierStokes&) = delete;

  /// Poiseuille-shaped inlet carrying the flow rate Q(t) [m^3/s] (shape:
  /// FluidParameters::inlet_profile), scaled so that the discrete inlet flux is
  /// exactly Q.
  void set_inflow_rate(std::function<double(double)> flow_rate);

  /// General inlet data: `fill(t, g)` writes the inlet velocity at time t
  /// into g (a P1 vector field; only its inlet values are used).
  void set_inlet_velocity(std::function<void(double, Function&)> fill);

  /// Inlet pressure P_in(t) [Pa] (needs parameters().pressure_inlet).
  void set_inlet_pressure(std::function<double(double)> pressure);

  /// Advance from the current time level by dt to time t (the last one
  /// becomes the previous level): solve_step() then advance().
  /// BDF2 is used once two levels exist.
  /// @throws std::runtime_error if Newton does not converge
  StepReport step(double t, double dt);

  /// Solve for the level at time t = t_n + dt without committing it, so a
  /// coupling loop can solve the same step again with new wall data.
  /// @param[in] warm_start start Newton from the last solution() instead of
  /// the previous level (the last sub-iterate is the better guess)
  StepReport solve_step(double t, double dt, bool warm_start = false);

  /// Commit solution() as the new current level (shift the BDF history).
  void advance(double dt);

  /// The consistent force [N] the fluid exerts on the wall at each Γ_FSI
  /// node: minus the momentum residual of solution() at the wall dofs
  /// (stabilisation included), into a field of velocity_space()
  /// (zero off the wall; owned and ghost values set).
  void wall_force(Function& force) const;

  /// The wall's velocity [m/s] at the mesh vertices (a field of
  /// vertex_velocity_space(), owned and ghost values) as the Dirichlet data
  /// on Γ_FSI: wall_velocity() = I v, with I the P1 -> velocity_space()
  /// interpolation (the identity for P1; for P2 an edge midpoint gets the
  /// mean of its ends, the velocity of that point of the affine wall).
  void set_wall_velocity(const Function& vertex_velocity);

  /// wall_force() at the vertices, I^T f with the I of set_wall_velocity()
  /// (wall_force() itself for P1), into a field of vertex_velocity_space()
  /// (owned and ghost values). The interface work is the same on both
  /// sides: sum over the wall dofs of f . (I v) = sum over the vertices of
  /// (I^T f) . v, for any vertex velocity v (collective).
  void vertex_wall_force(Function& force) const;

  /// Solve the steady problem (no time derivative), inlet data at time t.
  StepReport solve_steady(double t = 0.0);

  /// Set the velocity (a field of velocity_space()) of the current and the
  /// previous level, e.g. an initial condition; pressure is left unchanged.
  void set_velocity(const Function& u);

  /// Declare that solution_n() and solution_nm1() hold valid levels dt_prev
  /// apart (e.g. set from an exact solution), so the next step may be BDF2.
  void assume_history(double dt_prev);

  /// The committed time levels (solution_n(), solution_nm1(), their
  /// spacing and how many are valid) under `prefix` (collective).
  void write_checkpoint(checkpoint::Writer& out,
                        const std::string& prefix) const;
  /// Continue from write_checkpoint's levels: solution() starts as
  /// solution_n(), as after advance() (collective).
  void read_checkpoint(const checkpoint::Reader& in, const std::string& prefix);

  /// (velocity, pressure) at the current level.
  std::shared_ptr<Function> solution() const { return _up; }
  /// Previous and second previous levels (the BDF history).
  std::shared_ptr<Function> solution_n() const { return _up_n; }
  std::shared_ptr<Function> solution_nm1() const { return _up_nm1; }
  /// Velocity [m/s] (on velocity_space()) and pressure [Pa] (P1) of
  /// solution(), as separate fields.
  std::shared_ptr<Function> velocity() const { return _u; }
  std::shared_ptr<Function> pressure() const { return _p; }
  /// velocity() at the vertices (on vertex_velocity_space(); velocity()
  /// itself for P1): what XDMF output and vertex-based callers use.
  std::shared_ptr<Function> vertex_velocity() const { return _u_vertex; }
  /// Mesh velocity w [m/s] of the ALE formulation (zero for rigid walls), a
  /// field of vertex_velocity_space() (the P1 geometry's velocity).
  std::shared_ptr<Function> mesh_velocity() const { return _w; }
  /// Dirichlet velocity [m/s] on Γ_FSI (zero = no-slip), a field of
  /// velocity_space(); FSI sets the wall's du/dt with set_wall_velocity().
  std::shared_ptr<Function> wall_velocity() const { return _g_wall; }
  /// Dirichlet velocity [m/s] on the inlet.
  std::shared_ptr<Function> inlet_velocity() const { return _g_inlet; }

  /// Copy solution() into velocity()/pressure() (after editing solution()).
  void update_fields();

  /// Flow rates [m^3/s] of solution(): into the inlet, out of all outlets.
  double inlet_flow_rate() const;
  double outlet_flow_rate() const;
  /// Area-averaged pressure [Pa] on the inlet and on all outlets.
  double mean_inlet_pressure() const;
  double mean_outlet_pressure() const;
  /// The outlet (outlet_1's) pressure P [Pa] of the last solve.
  double outlet_pressure() const { return _outlet_p[0]; }
  /// The Windkessel outlet's capacitor pressure P_c at the current level.
  double outlet_capacitor_pressure() const
  {
    return _outlets[0].capacitor_pressure();
  }
  /// The number of outlets; outlet i + 1's outflow [m^3/s], law pressure
  /// P [Pa] of the last solve and area-averaged pressure [Pa] (i from 0).
  int num_outlets() const { return static_cast<int>(_outlets.size()); }
  double outlet_flow_rate(int i) const;
  double outlet_pressure(int i) const { return _outlet_p.at(i); }
  double mean_outlet_pressure(int i) const;

  /// Wall shear stress [Pa] of solution() on Γ_FSI, into a field of
  /// vertex_velocity_space() (zero off the wall; owned and ghost values
  /// set), recovered as
  /// parameters().wss_recovery says. WssRecovery::projection: the lumped
  /// boundary L2 projection of -(t - (t.n) n), t = 2 mu D(u) n.
  /// WssRecovery::boundary_flux: the nodal force of wall_force() over the
  /// lumped nodal wall area (P2: the force restricted to the vertices by
  /// the transpose of P1 -> P2 interpolation, i.e. against the P1 basis
  /// functions), minus its part along the normalised
  /// area-weighted nodal normal; it is the residual of the step solution()
  /// solved (after advance() too: the committed history is rebound), and
  /// on the inlet/outlet rims (where the reaction also carries the
  /// section's traction, tangential to the wall) the projection's value.
  /// Areas and normals are those of the current geometry (ALE).
  /// @throws std::runtime_error for boundary_flux if no step was solved
  /// since construction, set_velocity() or read_checkpoint()
  void compute_wall_shear_stress(Function& wss) const;
  /// The same with the recovery given (comparisons, benchmarks).
  void compute_wall_shear_stress(Function& wss, WssRecovery recovery) const;

  /// Spaces: mixed, velocity (P1 or P2 vector, velocity_degree), pressure
  /// (P1 scalar), and the P1 vector space of the vertex fields (the
  /// velocity space itself for P1).
  std::shared_ptr<const dolfinx::fem::FunctionSpace> mixed_space() const
  {
    return _W;
  }
  std::shared_ptr<const dolfinx::fem::FunctionSpace> velocity_space() const
  {
    return _V;
  }
  std::shared_ptr<const dolfinx::fem::FunctionSpace> pressure_space() const
  {
    return _Q;
  }
  std::shared_ptr<const dolfinx::fem::FunctionSpace>
  vertex_velocity_space() const
  {
    return _V1;
  }
  const TaggedMesh& domain() const { return _domain; }
  const FluidParameters& parameters() const { return _parameters; }
  /// Global number of unknowns (velocity and pressure).
  std::int64_t num_dofs() const;

private:
  /// The forms' constants (their values set per step), then the forms.
  void create_constants();
  void create_forms();
  void create_boundary_conditions();
  /// The Newton system and its Krylov solver, in phases: the vectors and
  /// matrix; the KSP and its defaults (then the user's options); the
  /// field split's velocity and pressure index sets; the pressure Schur
  /// approximation (all but selfp).
  void create_linear_solver();
  void create_newton_system();
  void configure_krylov_solver();
  void set_field_split_blocks(PC pc);
  void create_schur_preconditioner();
  void set_up_linear_solver(bool steady);
  void set_time_discretisation(double dt, bool steady);
  void apply_inlet(double t);
  /// P2: the inlet data zeroed at the wall's dofs (no-slip on the rim).
  void no_slip_on_inlet_rim(Function& g) const;
  StepReport solve_newton(double t, bool keep_reference);
  StepReport solve_semi_implicit(double t, bool keep_reference);
  /// The phases of a step, shared by both schemes. begin_step: the inlet
  /// data at t, the Dirichlet values on the first iterate and its |F|
  /// (returned; the step's reference for step_tolerance() unless
  /// keep_reference). finish_step: the fields, flow rates and outlet
  /// pressure into the report.
  double begin_step(double t, bool keep_reference, StepReport& report);
  void finish_step(StepReport& report);
  /// max(newton_atol, newton_rtol |F| of the step's first iterate).
  double step_tolerance() const;
  /// A kept matrix is too old when an iteration with it contracts |F| by
  /// less than reuse_contraction.
  bool contracts_poorly(double r, double r_previous) const;
  /// assemble_residual / assemble_jacobian, timed into the report.
  double timed_residual(StepReport& report, bool outlet_law = true);
  void timed_jacobian(StepReport& report);
  /// x -= dx after one linear_solve.
  void apply_update(StepReport& report, bool new_matrix);
  /// Semi-implicit: updates on the true residual (chord on a kept matrix,
  /// or the pressure inlet's resistance loop) to step_tolerance(); its
  /// last |F|.
  double iterate_on_residual(StepReport& report, bool chord);
  /// Semi-implicit, velocity inlet: the pressure shifted to the outlet
  /// law's P(Q_out) of the solution.
  void shift_to_outlet_law_pressure();
  /// The chord with a velocity inlet and one flow-dependent outlet keeps
  /// the outlet pressure of the shift in its residuals.
  bool residual_keeps_outlet_pressure() const
  {
    return single_flow_dependent_outlet() && !_parameters.pressure_inlet;
  }
  /// Semi-implicit: the solution's mass defect into report.mass_defect
  /// and, above mass_balance_rtol, solves for the residual left until it
  /// is met (at most mass_balance_max_solves). `assembled`: _b holds the
  /// solution's residual, |F| = `residual` (the iterated path); else the
  /// last solve's b - A dx is it. Returns |F| after (the iterated path).
  double meet_mass_balance(StepReport& report, bool assembled, double residual);
  /// int div u of the iterate whose residual is r: the sum of r's owned
  /// pressure rows (collective).
  double mass_defect(Vec r) const;
  bool is_root() const;
  /// One Krylov solve of _A dx = _b (set-up reuse policy above); adds its
  /// iterations and times to `report`.
  void linear_solve(StepReport& report, bool new_matrix);
  /// The KSP's set-up, a new preconditioner if `rebuild` (field split's
  /// blocks included), timed into the report; after the first, the check
  /// that every option given was used.
  void set_up_preconditioner(StepReport& report, bool rebuild);
  /// After a converged solve: a rebuilt preconditioner's iterations are the
  /// mark; a kept one that needs more than reuse_growth times those is
  /// retired for the next matrix.
  void keep_or_retire_preconditioner(bool rebuilt, int iterations);
  /// The outlet law's P for Q_out(solution()) at the level being solved:
  /// P_d + R Q_out (resistance), or P_c(Q_out) + R Q_out (Windkessel) [Pa].
  double outlet_law_pressure() const;
  /// Several outlets: P_k(Q_k(solution())) into _outlet_p.
  void update_outlet_pressures();
  /// The forms' coefficients and constants by their UFL names.
  std::map<std::string, std::shared_ptr<const Function>>
  form_coefficients() const;
  std::map<std::string, std::shared_ptr<const dolfinx::fem::Constant<T>>>
  form_constants() const;
  /// A form on `spaces` integrating its facet measures over `tags`.
  std::shared_ptr<dolfinx::fem::Form<T>> make_form(
      const ufcx_form& form,
      const std::vector<std::shared_ptr<const dolfinx::fem::FunctionSpace>>&
          spaces,
      const dolfinx::mesh::MeshTags<int>& tags) const;
  /// The forms' tags: the domain's, with several outlets every outlet's
  /// facets retagged tags::outlet (the forms' one outlet measure), and
  /// each outlet's own tags (its facets alone, as tags::outlet).
  void create_outlet_tags();
  /// Each outlet's forms (flow, pressure, area, normal load) on its tags.
  void create_outlet_forms(const ufcx_form& Q, const ufcx_form& p,
                           const ufcx_form& area, const ufcx_form& normal);
  /// The one-outlet pressure shift and resistance iteration apply.
  bool single_flow_dependent_outlet() const
  {
    return _outlets.size() == 1 && _parameters.flow_dependent_outlet();
  }
  bool coupled_outlets() const { return _outlets.size() > 1; }
  /// Several outlets: b_k assembled (owned values, Dirichlet rows zeroed
  /// in _outlet_U), and sum_k P_k b_k added to the residual's owned rows.
  void add_outlet_loads(std::span<T> residual);
  /// Several outlets: the low-rank operator's U = [b_1 ... b_n] and
  /// slopes dP_k/dQ_k of the level being solved.
  void update_outlet_coupling();
  void create_outlet_coupling();
  /// |F| of solution() into _b; with outlet_law, P from its Q_out first
  /// (else the P of the last residual is kept).
  double assemble_residual(bool outlet_law = true);
  void assemble_jacobian();
  double functional(const dolfinx::fem::Form<T>& form) const;
  /// Minus the residual `residual` at the Γ_FSI velocity dofs into `force`
  /// (zero elsewhere; owned and ghost values).
  void wall_reaction(const dolfinx::fem::Form<T>& residual,
                     Function& force) const;
  void project_wall_shear_stress(Function& wss) const;
  void boundary_flux_wall_shear_stress(Function& wss) const;
  /// P2: the vertex forces of nodal forces `fine` on velocity_space(), by
  /// the transpose of P1 -> P2 interpolation, into `vertex` (collective).
  void restrict_to_vertices(const Function& fine, Function& vertex) const;

  TaggedMesh _domain;
  FluidParameters _parameters;
  std::shared_ptr<dolfinx::fem::FunctionSpace> _W, _V, _Q, _V1;
  // Parent (mixed-space) indices of the collapsed velocity/pressure dofs.
  std::vector<std::int32_t> _velocity_dofs, _pressure_dofs;

  std::shared_ptr<Function> _up, _up_n, _up_nm1, _w, _u, _p, _u_vertex;
  // The level advance() dropped from the history: with it _F_committed is
  // the residual of the committed step (up_n, up_nm1 -> _up_nm1, _up_nm2).
  std::shared_ptr<Function> _up_nm2;
  // What solution() is: no solved step (initial or restart data), the
  // step just solved, or that step committed by advance().
  enum class Level
  {
    unsolved,
    solved,
    committed
  } _level = Level::unsolved;
  std::shared_ptr<Function> _g_inlet, _g_wall;
  std::shared_ptr<dolfinx::fem::Constant<T>> _rho, _bdf, _extrap, _tau_dt,
      _p_out, _beta;
  // The viscosity law's constants by their names in the forms.
  std::map<std::string, std::shared_ptr<dolfinx::fem::Constant<T>>>
      _law_constants;

  std::shared_ptr<dolfinx::fem::Form<T>> _F, _F_committed, _J, _L_wss, _M_wall,
      _N_wall, _Q_in, _Q_out, _p_in, _area_in, _p_outlet, _area_out, _Q_in_data,
      _K_p, _m_p, _D_p, _m_lumped;
  std::shared_ptr<dolfinx::fem::Constant<T>> _p_inlet, _schur_inv_reaction,
      _schur_weights;
  std::function<double(double)> _inlet_pressure;
  // Γ_FSI velocity dofs: in the mixed space and in velocity_space().
  std::vector<std::int32_t> _wall_dofs_W, _wall_dofs_V;
  // Per vertex_velocity_space() node: on an inlet or outlet facet.
  std::vector<char> _on_section;
  std::vector<std::shared_ptr<const dolfinx::fem::DirichletBC<T>>> _bcs;

  std::function<void(double, Function&)> _inlet_fill;
  std::vector<T> _unit_profile; // inlet velocity for Q = 1 m^3/s

  // The outlets (outlet_1 first): law and Windkessel state, their forms
  // (one outlet: the whole-outlet forms themselves), the P of the last
  // residual, and all outlets' facets.
  struct OutletForms
  {
    std::shared_ptr<dolfinx::fem::Form<T>> Q, p, area, normal;
  };
  std::vector<OutletState> _outlets;
  std::vector<OutletForms> _outlet_forms;
  std::vector<double> _outlet_p;
  std::vector<std::int32_t> _outlet_facets;
  // Tags the forms integrate over, and the per-outlet ones they keep.
  std::shared_ptr<const dolfinx::mesh::MeshTags<int>> _form_tags;
  std::vector<std::shared_ptr<const dolfinx::mesh::MeshTags<int>>> _outlet_tags;
  // Several outlets: the owned Dirichlet rows (zero in U), U, its slopes
  // and the Krylov operator _A + U diag(slopes) U^T.
  std::vector<char> _dirichlet_row;
  Mat _outlet_U = nullptr, _A_coupled = nullptr;
  Vec _outlet_slopes = nullptr;

  // Newton system: residual b (wrapping _b), Jacobian A, update dx, and
  // PETSc views of the solution vector.
  std::unique_ptr<dolfinx::la::Vector<T>> _b;
  Vec _b_petsc = nullptr, _x_petsc = nullptr, _dx_petsc = nullptr;
  Vec _r_petsc = nullptr; // b - A dx of the last solve (mass balance)
  Mat _A = nullptr;
  KSP _ksp = nullptr;
  // Schur-block preconditioner (all but SchurPreconditioner::selfp).
  std::unique_ptr<class PressureSchurPreconditioner> _schur_pc;

  bool _ksp_ready = false;        // sub-solvers configured (first Jacobian)
  bool _options_checked = false;  // all options of the prefix were read
  bool _pc_current = false;       // the set-up preconditioner may be reused
  int _pc_fresh_iterations = 0;   // Krylov iterations of its first solve
  bool _jacobian_of_step = false; // _A belongs to the step being solved
  int _history_levels = 0;        // valid levels in _up_n, _up_nm1
  double _dt_prev = 0;            // spacing of _up_n and _up_nm1
  double _t = 0;                  // time of the level being solved
  double _step_residual = 0;      // |F_0| of the step's cold start
};
} // namespace anxfsi::fluid
