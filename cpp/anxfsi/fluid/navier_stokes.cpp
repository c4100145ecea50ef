// NavierStokes: forms, boundary conditions and the Newton loop.
#include "anxfsi/fluid/navier_stokes.h"
#include "anxfsi/checkpoint/checkpoint.h"
#include "anxfsi/core/errors.h"
#include "anxfsi/core/petsc_check.h"
#include "anxfsi/core/solve_failure.h"
#include "anxfsi/core/tags.h"
#include "anxfsi/fluid/parabolic_inlet.h"
#include "anxfsi/fluid/schur_preconditioner.h"
#include "anxfsi/fluid/section_poisson_inlet.h"
#include <algorithm>
#include <array>
#include <cmath>
#include <dolfinx/common/Timer.h>
#include <dolfinx/common/log.h>
#include <dolfinx/fem/assembler.h>
#include <dolfinx/fem/petsc.h>
#include <dolfinx/fem/utils.h>
#include <dolfinx/la/petsc.h>
#include <dolfinx/mesh/Mesh.h>
#include <functional>
#include <iostream>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace anxfsi::fluid
{
namespace
{
using T = PetscScalar;

/// The chosen law's compiled forms for the scheme and velocity degree (P2
/// only semi-implicit, FluidParameters::validate).
const CompiledForms& compiled_forms(const FluidParameters& parameters)
{
  const ViscosityLaw& law = parameters.viscosity_law();
  if (parameters.velocity_degree == 2)
    return law.p2_semi_implicit;
  return parameters.scheme == FluidScheme::semi_implicit ? law.semi_implicit
                                                         : law.newton;
}

/// The checkpoint keys of outlet i + 1's Windkessel: outlet 1 keeps the
/// single outlet's names, so older checkpoints restart.
std::string outlet_key(std::size_t i)
{
  return i == 0 ? "windkessel_"
                : "outlet_" + std::to_string(i + 1) + "_windkessel_";
}

/// Tell PETSc that a wrapped array was written directly (PETSc caches norms
/// per object state; get/restore bumps the state).
void mark_modified(Vec v)
{
  PetscScalar* a = nullptr;
  ANXFSI_PETSC_CHECK(VecGetArray(v, &a));
  ANXFSI_PETSC_CHECK(VecRestoreArray(v, &a));
}

/// Calls `f(i, sub)` for the i-th block solver of `ksp`'s field split, if
/// its preconditioner is one (the blocks exist after its first set-up).
template <typename F>
void for_each_split_solver(KSP ksp, F f)
{
  PC pc;
  ANXFSI_PETSC_CHECK(KSPGetPC(ksp, &pc));
  PCType type;
  ANXFSI_PETSC_CHECK(PCGetType(pc, &type));
  if (std::string(type) != PCFIELDSPLIT)
    return;
  PetscInt n = 0;
  KSP* sub = nullptr;
  ANXFSI_PETSC_CHECK(PCFieldSplitGetSubKSP(pc, &n, &sub));
  for (PetscInt i = 0; i < n; ++i)
    f(i, sub[i]);
  ANXFSI_PETSC_CHECK(PetscFree(sub));
}

/// Krylov tolerances for a scope, e.g. a coupling sub-iteration's solves
/// stopping at the step's absolute accuracy (the Krylov solver's true
/// residual is |F| of the update, F being affine, and rtol of its own,
/// already small, first residual would over-solve). The solver's own
/// tolerances come back with the guard.
class ScopedKrylovTolerances
{
public:
  /// rtol and atol of `ksp` (none: nullptr) for this scope: the given
  /// function of the solver's own (rtol, atol).
  ScopedKrylovTolerances(
      KSP ksp,
      const std::function<std::pair<double, double>(double, double)>& set)
      : _ksp(ksp)
  {
    if (!_ksp)
      return;
    ANXFSI_PETSC_CHECK(
        KSPGetTolerances(_ksp, &_rtol, &_atol, &_dtol, &_max_it));
    const auto [rtol, atol] = set(_rtol, _atol);
    ANXFSI_PETSC_CHECK(KSPSetTolerances(_ksp, rtol, atol, _dtol, _max_it));
  }
  /// Back to the solver's own tolerances (checked).
  void restore()
  {
    if (_ksp)
      ANXFSI_PETSC_CHECK(KSPSetTolerances(_ksp, _rtol, _atol, _dtol, _max_it));
    _ksp = nullptr;
  }
  /// On an exception: restored too; a destructor must not throw, so a
  /// PETSc error here is only reported.
  ~ScopedKrylovTolerances()
  {
    if (_ksp && KSPSetTolerances(_ksp, _rtol, _atol, _dtol, _max_it) != 0)
      std::cerr << "NavierStokes: the Krylov tolerances of the step were not "
                   "restored"
                << std::endl;
  }
  ScopedKrylovTolerances(const ScopedKrylovTolerances&) = delete;
  ScopedKrylovTolerances& operator=(const ScopedKrylovTolerances&) = delete;

private:
  KSP _ksp;
  PetscReal _rtol = 0, _atol = 0, _dtol = 0;
  PetscInt _max_it = 0;
};
} // namespace

NavierStokes::NavierStokes(const TaggedMesh& domain,
                           const FluidParameters& parameters)
    : _domain(domain), _parameters(parameters)
{
  if (!domain.mesh || !domain.facet_tags)
    throw std::runtime_error("NavierStokes: mesh and facet tags required");
  parameters.validate();
  auto mesh = domain.mesh;
  mesh->topology_mutable().create_entities(mesh->topology().dim() - 1);
  mesh->topology_mutable().create_connectivity(mesh->topology().dim() - 1,
                                               mesh->topology().dim());

  const CompiledForms& compiled = compiled_forms(parameters);
  _W = std::make_shared<dolfinx::fem::FunctionSpace>(
      dolfinx::fem::create_functionspace(compiled.space, "up", mesh));
  {
    auto [V, velocity_dofs] = _W->sub({0})->collapse();
    _V = std::make_shared<dolfinx::fem::FunctionSpace>(std::move(V));
    _velocity_dofs = std::move(velocity_dofs);
    auto [Q, pressure_dofs] = _W->sub({1})->collapse();
    _Q = std::make_shared<dolfinx::fem::FunctionSpace>(std::move(Q));
    _pressure_dofs = std::move(pressure_dofs);
  }
  // The vertex fields' space: the velocity space itself for P1 (so the P1
  // solver is what it was), else the forms' P1 space of the mesh velocity.
  _V1 =
      parameters.velocity_degree == 1
          ? _V
          : std::make_shared<dolfinx::fem::FunctionSpace>(
                dolfinx::fem::create_functionspace(compiled.space, "w", mesh));

  _up = std::make_shared<Function>(_W);
  _up_n = std::make_shared<Function>(_W);
  _up_nm1 = std::make_shared<Function>(_W);
  _up_nm2 = std::make_shared<Function>(_W);
  _w = std::make_shared<Function>(_V1);
  _u = std::make_shared<Function>(_V);
  _u_vertex = _V1 == _V ? _u : std::make_shared<Function>(_V1);
  _p = std::make_shared<Function>(_Q);
  _g_inlet = std::make_shared<Function>(_V);
  _g_wall = std::make_shared<Function>(_V);
  _up->name = "velocity_pressure";
  _u->name = "velocity";
  _u_vertex->name = "velocity";
  _p->name = "pressure";
  _w->name = "mesh_velocity";
  _history_levels = 1; // the initial condition (rest unless set)
  for (const OutletLaw& law : parameters.outlet_laws())
    _outlets.emplace_back(law);
  _outlet_p.assign(_outlets.size(), parameters.outlet.p0);

  create_forms();
  create_boundary_conditions();
  create_linear_solver();
}

NavierStokes::~NavierStokes()
{
  if (_ksp)
    ANXFSI_PETSC_WARN(KSPDestroy(&_ksp));
  for (Mat* m : {&_A, &_A_coupled, &_outlet_U})
    if (*m)
      ANXFSI_PETSC_WARN(MatDestroy(m));
  if (_outlet_slopes)
    ANXFSI_PETSC_WARN(VecDestroy(&_outlet_slopes));
  for (Vec* v : {&_b_petsc, &_x_petsc, &_dx_petsc, &_r_petsc})
    if (*v)
      ANXFSI_PETSC_WARN(VecDestroy(v));
}

void NavierStokes::create_constants()
{
  using dolfinx::fem::Constant;
  const FluidParameters& par = _parameters;
  _rho = std::make_shared<Constant<T>>(par.rho);
  _bdf = std::make_shared<Constant<T>>(std::vector<T>{0.0, 0.0, 0.0});
  _extrap = std::make_shared<Constant<T>>(std::vector<T>{1.0, 0.0});
  _tau_dt = std::make_shared<Constant<T>>(0.0);
  // Several outlets load the residual themselves (add_outlet_loads).
  _p_out = std::make_shared<Constant<T>>(
      par.further_outlets.empty() ? par.outlet.p0 : 0.0);
  _beta = std::make_shared<Constant<T>>(par.outlet.backflow_beta);
  _p_inlet = std::make_shared<Constant<T>>(0.0);
  _schur_inv_reaction = std::make_shared<Constant<T>>(0.0);
  _schur_weights = std::make_shared<Constant<T>>(std::vector<T>{0.0, 0.0, 0.0});
  for (const LawConstant& c : par.viscosity_law().constants)
    _law_constants[c.symbol] =
        std::make_shared<Constant<T>>(par.viscosity_constant(c.key));
}

std::map<std::string, std::shared_ptr<const NavierStokes::Function>>
NavierStokes::form_coefficients() const
{
  return {{"up", _up},
          {"up_n", _up_n},
          {"up_nm1", _up_nm1},
          {"w", _w},
          {"g_in", _g_inlet}};
}

std::map<std::string, std::shared_ptr<const dolfinx::fem::Constant<T>>>
NavierStokes::form_constants() const
{
  std::map<std::string, std::shared_ptr<const dolfinx::fem::Constant<T>>>
      constants{{"rho", _rho},
                {"bdf", _bdf},
                {"extrap", _extrap},
                {"tau_dt", _tau_dt},
                {"p_out", _p_out},
                {"p_inlet", _p_inlet},
                {"beta", _beta},
                {"inv_reaction", _schur_inv_reaction},
                {"schur_weights", _schur_weights}};
  constants.insert(_law_constants.begin(), _law_constants.end());
  return constants;
}

std::shared_ptr<dolfinx::fem::Form<T>> NavierStokes::make_form(
    const ufcx_form& form,
    const std::vector<std::shared_ptr<const dolfinx::fem::FunctionSpace>>&
        spaces,
    const dolfinx::mesh::MeshTags<int>& tags) const
{
  return std::make_shared<dolfinx::fem::Form<T>>(dolfinx::fem::create_form<T>(
      form, spaces, form_coefficients(), form_constants(),
      {{dolfinx::fem::IntegralType::exterior_facet, &tags}}, _domain.mesh));
}

void NavierStokes::create_forms()
{
  create_constants();
  create_outlet_tags();
  const CompiledForms& compiled = compiled_forms(_parameters);
  auto make =
      [&](ufcx_form* form,
          const std::vector<std::shared_ptr<const dolfinx::fem::FunctionSpace>>&
              spaces) { return make_form(*form, spaces, *_form_tags); };
  _F = make(compiled.F, {_W});
  {
    std::map<std::string, std::shared_ptr<const Function>> committed =
        form_coefficients();
    committed["up_n"] = _up_nm1;
    committed["up_nm1"] = _up_nm2;
    _F_committed =
        std::make_shared<dolfinx::fem::Form<T>>(dolfinx::fem::create_form<T>(
            *compiled.F, {_W}, committed, form_constants(),
            {{dolfinx::fem::IntegralType::exterior_facet, _form_tags.get()}},
            _domain.mesh));
  }
  _J = make(compiled.J, {_W, _W});
  _L_wss = make(compiled.L_wss, {_V1});
  _M_wall = make(compiled.M_wall, {_V1});
  _N_wall = make(compiled.N_wall, {_V1});
  _Q_in = make(compiled.Q_in, {});
  _Q_out = make(compiled.Q_out, {});
  _p_in = make(compiled.p_in, {});
  _area_in = make(compiled.area_in, {});
  _p_outlet = make(compiled.p_outlet, {});
  _area_out = make(compiled.area_out, {});
  _Q_in_data = make(compiled.Q_in_data, {});
  _K_p = make(compiled.K_p, {_Q, _Q});
  _m_p = make(compiled.m_p, {_Q});
  _D_p = make(compiled.D_p, {_Q, _Q});
  _m_lumped = make(compiled.m_lumped, {_Q});
  create_outlet_forms(*compiled.Q_out, *compiled.p_outlet, *compiled.area_out,
                      *compiled.outlet_normal);
}

void NavierStokes::create_outlet_tags()
{
  const dolfinx::mesh::MeshTags<int>& tags = *_domain.facet_tags;
  std::span<const std::int32_t> facets = tags.indices();
  std::span<const int> values = tags.values();
  for (std::size_t i = 0; i < facets.size(); ++i)
    if (tags::is_outlet(values[i]))
      _outlet_facets.push_back(facets[i]);
  if (!coupled_outlets())
  {
    _form_tags = _domain.facet_tags;
    return;
  }
  std::vector<int> form_values(values.begin(), values.end());
  for (int& v : form_values)
    if (tags::is_outlet(v))
      v = tags::outlet;
  const int fdim = _domain.mesh->topology().dim() - 1;
  _form_tags = std::make_shared<dolfinx::mesh::MeshTags<int>>(
      _domain.mesh, fdim,
      std::vector<std::int32_t>(facets.begin(), facets.end()),
      std::move(form_values));
  for (std::size_t k = 1; k <= _outlets.size(); ++k)
  {
    std::vector<std::int32_t> own = tags.find(tags::outlet_tag(k));
    std::vector<int> marks(own.size(), tags::outlet);
    _outlet_tags.push_back(std::make_shared<dolfinx::mesh::MeshTags<int>>(
        _domain.mesh, fdim, std::move(own), std::move(marks)));
  }
}

void NavierStokes::create_outlet_forms(const ufcx_form& Q, const ufcx_form& p,
                                       const ufcx_form& area,
                                       const ufcx_form& normal)
{
  if (!coupled_outlets())
  {
    _outlet_forms.push_back({_Q_out, _p_outlet, _area_out, nullptr});
    return;
  }
  for (const auto& tags : _outlet_tags)
    _outlet_forms.push_back({make_form(Q, {}, *tags), make_form(p, {}, *tags),
                             make_form(area, {}, *tags),
                             make_form(normal, {_W}, *tags)});
}

void NavierStokes::create_boundary_conditions()
{
  const int fdim = _domain.mesh->topology().dim() - 1;
  auto W0 = _W->sub({0});
  auto make_bc = [&](std::int32_t tag, const std::shared_ptr<const Function>& g)
  {
    const std::vector<std::int32_t> facets = _domain.facet_tags->find(tag);
    auto dofs = dolfinx::fem::locate_dofs_topological({*W0, *_V}, fdim, facets);
    _bcs.push_back(std::make_shared<const dolfinx::fem::DirichletBC<T>>(
        g, std::move(dofs), W0));
  };
  // Wall first, inlet last: on the inlet rim the inlet data wins (both are
  // zero there for a rigid wall).
  make_bc(tags::fsi, _g_wall);
  {
    const std::vector<std::int32_t> facets =
        _domain.facet_tags->find(tags::fsi);
    auto dofs = dolfinx::fem::locate_dofs_topological({*W0, *_V}, fdim, facets);
    _wall_dofs_W = std::move(dofs[0]);
    _wall_dofs_V = std::move(dofs[1]);
  }
  _on_section.assign(_V1->dofmap()->index_map->size_local() +
                         _V1->dofmap()->index_map->num_ghosts(),
                     0);
  for (const std::vector<std::int32_t>& facets :
       {_domain.facet_tags->find(tags::inlet), _outlet_facets})
  {
    // Vertex (dof block) indices of vertex_velocity_space().
    for (std::int32_t node :
         dolfinx::fem::locate_dofs_topological(*_V1, fdim, facets))
      _on_section[node] = 1;
  }
  if (!_parameters.pressure_inlet)
    make_bc(tags::inlet, _g_inlet);
  // The owned rows the Dirichlet conditions replace.
  const std::int32_t owned =
      _W->dofmap()->index_map->size_local() * _W->dofmap()->index_map_bs();
  _dirichlet_row.assign(owned, 0);
  for (const auto& bc : _bcs)
  {
    auto [dofs, num_owned] = bc->dof_indices();
    for (std::int32_t i = 0; i < num_owned; ++i)
      _dirichlet_row[dofs[i]] = 1;
  }
}

void NavierStokes::create_linear_solver()
{
  create_newton_system();
  configure_krylov_solver();
  PC pc;
  ANXFSI_PETSC_CHECK(KSPGetPC(_ksp, &pc));
  PCType pc_type;
  ANXFSI_PETSC_CHECK(PCGetType(pc, &pc_type));
  if (std::string(pc_type) != PCFIELDSPLIT)
    return; // direct, or the user's own choice of preconditioner
  set_field_split_blocks(pc);
  if (_parameters.schur_preconditioner != SchurPreconditioner::selfp)
    create_schur_preconditioner();
}

void NavierStokes::create_newton_system()
{
  auto map = _W->dofmap()->index_map;
  const int bs = _W->dofmap()->index_map_bs();
  _b = std::make_unique<dolfinx::la::Vector<T>>(map, bs);
  _b_petsc = dolfinx::la::petsc::create_vector_wrap(*_b);
  _x_petsc = dolfinx::la::petsc::create_vector_wrap(*_up->x());
  _dx_petsc = dolfinx::la::petsc::create_vector(*map, bs);
  _r_petsc = dolfinx::la::petsc::create_vector(*map, bs);
  _A = dolfinx::fem::petsc::create_matrix(*_J, "aij");
  if (coupled_outlets())
    create_outlet_coupling();
}

void NavierStokes::create_outlet_coupling()
{
  const MPI_Comm comm = _domain.mesh->comm();
  const auto n = static_cast<PetscInt>(_outlets.size());
  const auto owned = static_cast<PetscInt>(_dirichlet_row.size());
  ANXFSI_PETSC_CHECK(MatCreateDense(comm, owned, PETSC_DECIDE, PETSC_DETERMINE,
                                    n, nullptr, &_outlet_U));
  ANXFSI_PETSC_CHECK(MatZeroEntries(_outlet_U));
  // Sequential: every rank holds all slopes (the same values).
  ANXFSI_PETSC_CHECK(VecCreateSeq(PETSC_COMM_SELF, n, &_outlet_slopes));
  ANXFSI_PETSC_CHECK(VecZeroEntries(_outlet_slopes));
  ANXFSI_PETSC_CHECK(
      MatCreateLRC(_A, _outlet_U, _outlet_slopes, nullptr, &_A_coupled));
}

void NavierStokes::configure_krylov_solver()
{
  ANXFSI_PETSC_CHECK(KSPCreate(_domain.mesh->comm(), &_ksp));
  ANXFSI_PETSC_CHECK(
      KSPSetOptionsPrefix(_ksp, _parameters.options_prefix.c_str()));
  // Several outlets: the Krylov solver applies the whole operator (the
  // outlets' low-rank terms included), the preconditioner is J's.
  ANXFSI_PETSC_CHECK(KSPSetOperators(_ksp, _A_coupled ? _A_coupled : _A, _A));

  // Defaults are set on the objects, then the options database (user
  // options under the prefix) overrides them; the database itself is left
  // alone, as several instances may share a prefix.
  // The semi-implicit step is one linear solve: it meets Newton's residual
  // tolerance |F| <= newton_rtol |F_0| when the Krylov solver does (the
  // true residual, with right preconditioning).
  const double rtol =
      _parameters.scheme == FluidScheme::semi_implicit
          ? std::min(_parameters.krylov_rtol, _parameters.newton_rtol)
          : _parameters.krylov_rtol;
  ANXFSI_PETSC_CHECK(
      KSPSetTolerances(_ksp, rtol, PETSC_DEFAULT, PETSC_DEFAULT, 2000));
  PC pc;
  ANXFSI_PETSC_CHECK(KSPGetPC(_ksp, &pc));
  if (_parameters.linear_solver == LinearSolver::direct)
  {
    // The factorisation is J's: with several outlets GMRES adds their
    // rank-one terms (at most one iteration each).
    ANXFSI_PETSC_CHECK(KSPSetType(_ksp, _A_coupled ? KSPGMRES : KSPPREONLY));
    ANXFSI_PETSC_CHECK(PCSetType(pc, PCLU));
    ANXFSI_PETSC_CHECK(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS));
  }
  else
  {
    ANXFSI_PETSC_CHECK(KSPSetType(_ksp, KSPGMRES));
    ANXFSI_PETSC_CHECK(KSPGMRESSetRestart(_ksp, 200));
    // Right preconditioning: the test is on the true residual, which the
    // badly scaled (velocity, pressure) preconditioned norm is not.
    ANXFSI_PETSC_CHECK(KSPSetPCSide(_ksp, PC_RIGHT));
    ANXFSI_PETSC_CHECK(PCSetType(pc, PCFIELDSPLIT));
    ANXFSI_PETSC_CHECK(PCFieldSplitSetType(pc, PC_COMPOSITE_SCHUR));
    // Lower, although upper takes 12 % fewer Krylov iterations on R2
    // coarse at systole (26 % on the tiny tube): with upper the P1 tube's
    // 1- and 2-rank solves end 7e-8 apart at the same tolerance
    // (test_fluid_parallel_np2 allows 1e-8; docs/results/fluid_speed,
    // 2026-12-24 evening). Experiments: pc_fieldsplit_schur_fact_type.
    ANXFSI_PETSC_CHECK(
        PCFieldSplitSetSchurFactType(pc, PC_FIELDSPLIT_SCHUR_FACT_LOWER));
    // The pressure-space approximations build their own operators: A11
    // (unused) saves the B diag(A)^-1 B^T product.
    ANXFSI_PETSC_CHECK(PCFieldSplitSetSchurPre(
        pc,
        _parameters.schur_preconditioner == SchurPreconditioner::selfp
            ? PC_FIELDSPLIT_SCHUR_PRE_SELFP
            : PC_FIELDSPLIT_SCHUR_PRE_A11,
        nullptr));
  }
  ANXFSI_PETSC_CHECK_OPTIONS(KSPSetFromOptions(_ksp), _ksp);
  ANXFSI_PETSC_CHECK_OPTIONS(
      PetscOptionsGetReal(nullptr, _parameters.options_prefix.c_str(),
                          "-reuse_growth",
                          &_parameters.preconditioner_reuse_growth, nullptr),
      _ksp);
}

void NavierStokes::set_field_split_blocks(PC pc)
{
  const MPI_Comm comm = _domain.mesh->comm();
  auto map = _W->dofmap()->index_map;
  const int bs = _W->dofmap()->index_map_bs();
  // Owned dofs of each field, in global numbering of the mixed space.
  const std::int64_t offset = map->local_range()[0];
  const std::int32_t size_local = map->size_local() * bs;
  auto make_is = [&](const std::vector<std::int32_t>& dofs)
  {
    std::vector<PetscInt> global;
    for (std::int32_t d : dofs)
      if (d < size_local)
        global.push_back(offset + d);
    std::sort(global.begin(), global.end());
    IS is;
    ANXFSI_PETSC_CHECK(ISCreateGeneral(comm, global.size(), global.data(),
                                       PETSC_COPY_VALUES, &is));
    return is;
  };
  IS is_u = make_is(_velocity_dofs), is_p = make_is(_pressure_dofs);
  ANXFSI_PETSC_CHECK(PCFieldSplitSetIS(pc, "u", is_u));
  ANXFSI_PETSC_CHECK(PCFieldSplitSetIS(pc, "p", is_p));
  ANXFSI_PETSC_CHECK(ISDestroy(&is_u));
  ANXFSI_PETSC_CHECK(ISDestroy(&is_p));
}

void NavierStokes::create_schur_preconditioner()
{
  // The Schur vector holds the owned pressure dofs in increasing mixed
  // index: map each entry to its dof of the collapsed pressure space.
  const std::int32_t owned_q = _Q->dofmap()->index_map->size_local();
  std::vector<std::int32_t> schur_to_q(owned_q);
  std::iota(schur_to_q.begin(), schur_to_q.end(), 0);
  std::sort(schur_to_q.begin(), schur_to_q.end(),
            [&](std::int32_t a, std::int32_t b)
            { return _pressure_dofs[a] < _pressure_dofs[b]; });
  // The traction sets the pressure on the outlet (and on a pressure
  // inlet): Dirichlet boundary of the pressure Laplacian.
  const int fdim = _domain.mesh->topology().dim() - 1;
  auto zero = std::make_shared<Function>(_Q);
  std::vector<std::shared_ptr<const dolfinx::fem::DirichletBC<T>>> bcs;
  std::vector<std::vector<std::int32_t>> sections{_outlet_facets};
  if (_parameters.pressure_inlet)
    sections.push_back(_domain.facet_tags->find(tags::inlet));
  for (const std::vector<std::int32_t>& facets : sections)
  {
    auto dofs = dolfinx::fem::locate_dofs_topological(*_Q, fdim, facets);
    bcs.push_back(std::make_shared<const dolfinx::fem::DirichletBC<T>>(
        zero, std::move(dofs)));
  }
  // The grad-div term (weight 1 in M_v) is what keeps the iterations
  // nearly flat under refinement; the PSPG weight changes little
  // (bench/bench_fluid_solvers.sh).
  PressureSchurPreconditioner::Weights weights{0.0, 1.0, 0.0};
  if (_parameters.schur_preconditioner == SchurPreconditioner::pcd)
    weights.convection = 1;
  // Experiments: -<prefix>schur_weights c_pspg,c_lsic,c_conv.
  PetscReal w[3] = {weights.pspg, weights.lsic, weights.convection};
  PetscInt nw = 3;
  PetscBool set = PETSC_FALSE;
  ANXFSI_PETSC_CHECK_OPTIONS(
      PetscOptionsGetRealArray(nullptr, _parameters.options_prefix.c_str(),
                               "-schur_weights", w, &nw, &set),
      _ksp);
  if (set)
    weights = {w[0], w[1], w[2]};
  _schur_pc = std::make_unique<PressureSchurPreconditioner>(
      _Q, _K_p, _m_p, _D_p, _m_lumped, _schur_inv_reaction, _schur_weights,
      std::move(bcs), std::move(schur_to_q), weights);
  PetscBool reuse = _parameters.reuse_laplacian ? PETSC_TRUE : PETSC_FALSE;
  ANXFSI_PETSC_CHECK_OPTIONS(
      PetscOptionsGetBool(nullptr, _parameters.options_prefix.c_str(),
                          "-reuse_laplacian", &reuse, nullptr),
      _ksp);
  _schur_pc->set_reuse_laplacian(reuse == PETSC_TRUE);
}

void NavierStokes::set_up_linear_solver(bool steady)
{
  // Field-split sub-solvers exist only after the first set-up: give them
  // their defaults, then let user options override. Velocity block of a
  // time step: block-Jacobi ILU(0). The mass term rho bdf0 M and the
  // convection dominate it at dt = 5 ms, where ILU is as good a solve as
  // BoomerAMG inside the Schur iteration at a fraction of the cost
  // (docs/reproducing.md, "Fluid linear solver"). Steady problems have no
  // mass term: BoomerAMG. Schur block: see SchurPreconditioner.
  ANXFSI_PETSC_CHECK_OPTIONS(KSPSetUp(_ksp), _ksp);
  for_each_split_solver(
      _ksp,
      [&](PetscInt i, KSP sub)
      {
        ANXFSI_PETSC_CHECK(KSPSetType(sub, KSPPREONLY));
        PC sub_pc;
        ANXFSI_PETSC_CHECK(KSPGetPC(sub, &sub_pc));
        if (i == 0)
          ANXFSI_PETSC_CHECK(PCSetType(sub_pc, steady ? PCHYPRE : PCBJACOBI));
        else if (_schur_pc)
          _schur_pc->attach(sub_pc);
        else
          ANXFSI_PETSC_CHECK(PCSetType(sub_pc, PCHYPRE));
        ANXFSI_PETSC_CHECK_OPTIONS(KSPSetFromOptions(sub), sub);
      });
  _ksp_ready = true;
}

void NavierStokes::set_inflow_rate(std::function<double(double)> flow_rate)
{
  std::function<void(double, Function&)> profile;
  if (_parameters.inlet_profile == InletProfile::poisson)
  {
    auto inlet = std::make_shared<const SectionPoissonInlet>(
        *_V, *_domain.facet_tags, tags::inlet, _parameters.velocity_degree);
    profile = [inlet](double q, Function& g) { inlet->fill(q, g); };
  }
  else
  {
    auto inlet = std::make_shared<const ParabolicInlet>(
        *_V, *_domain.facet_tags, tags::inlet);
    profile = [inlet](double q, Function& g) { inlet->fill(q, g); };
  }
  // Scale the interpolated profile so that the discrete inlet flux is
  // exactly Q (P1 interpolation on the polygonal disc carries O(h^2) less).
  profile(1.0, *_g_inlet);
  no_slip_on_inlet_rim(*_g_inlet);
  _g_inlet->x()->scatter_fwd();
  const double scale = 1.0 / functional(*_Q_in_data);
  _inlet_fill = [profile = std::move(profile), flow_rate = std::move(flow_rate),
                 scale](double t, Function& g)
  { profile(scale * flow_rate(t), g); };
}

void NavierStokes::no_slip_on_inlet_rim(Function& g) const
{
  // P2: the rim's edge midpoints lie inside the section's circle, where
  // inlet data (a parabola, an exact profile) are not zero; with the inlet
  // condition winning there the faceted wall beside the rim would carry
  // flow (0.55 % of Q through the wall on the tiny R2). P1 keeps the
  // inlet's value on the rim, as it always had.
  if (_V1 == _V)
    return;
  std::span<T> values = g.x()->mutable_array();
  for (std::int32_t i : _wall_dofs_V)
    values[i] = 0.0;
}

void NavierStokes::set_inlet_velocity(
    std::function<void(double, Function&)> fill)
{
  _inlet_fill = std::move(fill);
}

void NavierStokes::assume_history(double dt_prev)
{
  _history_levels = 2;
  _dt_prev = dt_prev;
}

void NavierStokes::set_time_discretisation(double dt, bool steady)
{
  const double stab_dt =
      _parameters.stabilisation_dt > 0 ? _parameters.stabilisation_dt : dt;
  if (steady)
  {
    _bdf->value = {0.0, 0.0, 0.0};
    _tau_dt->value[0] =
        _parameters.stabilisation_dt > 0 ? std::pow(2.0 / stab_dt, 2) : 0.0;
    return;
  }
  if (!(dt > 0))
    throw std::runtime_error("NavierStokes::step: dt must be positive");
  if (_parameters.bdf_order == 2 && _history_levels >= 2)
  {
    // Variable-step BDF2 with ratio w = dt / dt_prev; the semi-implicit
    // terms from the linear extrapolation of the two levels to t.
    const double w = dt / _dt_prev;
    _bdf->value = {(1 + 2 * w) / (1 + w) / dt, -(1 + w) / dt,
                   w * w / (1 + w) / dt};
    _extrap->value = {1 + w, -w};
  }
  else
  {
    _bdf->value = {1.0 / dt, -1.0 / dt, 0.0};
    _extrap->value = {1.0, 0.0};
  }
  _tau_dt->value[0] = std::pow(2.0 / stab_dt, 2);
}

void NavierStokes::set_inlet_pressure(std::function<double(double)> pressure)
{
  if (!_parameters.pressure_inlet)
    throw std::runtime_error("NavierStokes: set_inlet_pressure needs "
                             "FluidParameters::pressure_inlet");
  _inlet_pressure = std::move(pressure);
}

void NavierStokes::apply_inlet(double t)
{
  if (_inlet_pressure)
    _p_inlet->value[0] = _inlet_pressure(t);
  if (_inlet_fill)
  {
    _inlet_fill(t, *_g_inlet);
    no_slip_on_inlet_rim(*_g_inlet);
    _g_inlet->x()->scatter_fwd();
  }
}

StepReport NavierStokes::step(double t, double dt)
{
  StepReport report = solve_step(t, dt);
  advance(dt);
  return report;
}

StepReport NavierStokes::solve_step(double t, double dt, bool warm_start)
{
  set_time_discretisation(dt, false);
  // The previous level (or the last sub-iterate) is the first iterate.
  if (!warm_start)
  {
    _jacobian_of_step = false;
    // Each step starts with a fresh preconditioner, so that a restart
    // (which starts a step) continues bit for bit.
    _pc_current = false;
    std::copy(_up_n->x()->array().begin(), _up_n->x()->array().end(),
              _up->x()->mutable_array().begin());
  }
  // A re-solve of the same step (coupling sub-iteration) converges to the
  // step's tolerance: its own first residual is already small, and a
  // tolerance relative to it would over-solve every sub-iteration.
  const bool keep_reference = warm_start && _step_residual > 0;
  if (_parameters.scheme == FluidScheme::semi_implicit)
    return solve_semi_implicit(t, keep_reference);
  return solve_newton(t, keep_reference);
}

void NavierStokes::advance(double dt)
{
  // The Windkessels' capacitor pressure of the committed level, with this
  // step's BDF coefficients (still set).
  for (std::size_t i = 0; i < _outlets.size(); ++i)
    if (_outlets[i].law().windkessel())
      _outlets[i].advance(outlet_flow_rate(static_cast<int>(i)), _t,
                          _bdf->value);
  // Shift the BDF history (the dropped level kept for _F_committed).
  std::copy(_up_nm1->x()->array().begin(), _up_nm1->x()->array().end(),
            _up_nm2->x()->mutable_array().begin());
  std::copy(_up_n->x()->array().begin(), _up_n->x()->array().end(),
            _up_nm1->x()->mutable_array().begin());
  std::copy(_up->x()->array().begin(), _up->x()->array().end(),
            _up_n->x()->mutable_array().begin());
  _history_levels = std::min(_history_levels + 1, 2);
  _dt_prev = dt;
  _level = _level == Level::solved ? Level::committed : Level::unsolved;
}

void NavierStokes::write_checkpoint(checkpoint::Writer& out,
                                    const std::string& prefix) const
{
  out.add(prefix + "solution_n", *_up_n);
  out.add(prefix + "solution_nm1", *_up_nm1);
  out.add_integer(prefix + "history_levels", _history_levels);
  out.add_scalar(prefix + "dt_prev", _dt_prev);
  for (std::size_t i = 0; i < _outlets.size(); ++i)
    _outlets[i].write_checkpoint(out, prefix + outlet_key(i));
}

void NavierStokes::read_checkpoint(const checkpoint::Reader& in,
                                   const std::string& prefix)
{
  in.restore(prefix + "solution_n", *_up_n);
  in.restore(prefix + "solution_nm1", *_up_nm1);
  _history_levels = static_cast<int>(in.integer(prefix + "history_levels"));
  _dt_prev = in.scalar(prefix + "dt_prev");
  for (std::size_t i = 0; i < _outlets.size(); ++i)
    _outlets[i].read_checkpoint(in, prefix + outlet_key(i));
  std::copy(_up_n->x()->array().begin(), _up_n->x()->array().end(),
            _up->x()->mutable_array().begin());
  _level = Level::unsolved;
  update_fields();
}

void NavierStokes::wall_force(Function& force) const
{
  wall_reaction(*_F, force);
}

void NavierStokes::set_wall_velocity(const Function& vertex_velocity)
{
  if (_V1 == _V)
  {
    std::span<const T> from = vertex_velocity.x()->array();
    std::copy(from.begin(), from.end(), _g_wall->x()->mutable_array().begin());
  }
  else
    _g_wall->interpolate(vertex_velocity); // every cell, ghosts included
  _g_wall->x()->scatter_fwd();
}

void NavierStokes::vertex_wall_force(Function& force) const
{
  if (_V1 == _V)
  {
    wall_reaction(*_F, force);
    return;
  }
  Function fine(_V);
  wall_reaction(*_F, fine);
  restrict_to_vertices(fine, force);
}

void NavierStokes::wall_reaction(const dolfinx::fem::Form<T>& residual,
                                 Function& force) const
{
  // The residual with no Dirichlet rows: at the wall dofs it is the
  // integral of sigma n against the nodal basis function, i.e. the force
  // of the wall on the fluid; the fluid pushes the wall with its opposite.
  dolfinx::la::Vector<T> r(_b->map(), _b->bs());
  dolfinx::fem::assemble_vector(r.mutable_array(), residual);
  r.scatter_rev(std::plus<T>());
  std::span<T> f = force.x()->mutable_array();
  std::fill(f.begin(), f.end(), 0.0);
  std::span<const T> values = r.array();
  const std::int32_t num_owned = r.map()->size_local() * r.bs();
  for (std::size_t i = 0; i < _wall_dofs_W.size(); ++i)
    if (_wall_dofs_W[i] < num_owned)
      f[_wall_dofs_V[i]] = -values[_wall_dofs_W[i]];
  force.x()->scatter_fwd();
}

StepReport NavierStokes::solve_steady(double t)
{
  if (_parameters.scheme != FluidScheme::newton)
    throw std::runtime_error(
        "NavierStokes::solve_steady: steady solves need FluidScheme::newton");
  set_time_discretisation(0.0, true);
  _pc_current = false;
  StepReport report = solve_newton(t, false);
  std::copy(_up->x()->array().begin(), _up->x()->array().end(),
            _up_n->x()->mutable_array().begin());
  _history_levels = 1;
  _level = Level::solved; // steady: no time derivative, any history fits
  for (std::size_t i = 0; i < _outlets.size(); ++i) // charged: P_d + R_d Q
    _outlets[i].charge(outlet_flow_rate(static_cast<int>(i)), _t);
  return report;
}

double NavierStokes::functional(const dolfinx::fem::Form<T>& form) const
{
  double local = dolfinx::fem::assemble_scalar(form);
  double global = 0;
  MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_SUM, _domain.mesh->comm());
  return global;
}

double NavierStokes::outlet_law_pressure() const
{
  return _outlets[0].pressure(functional(*_Q_out), _t, _bdf->value);
}

void NavierStokes::update_outlet_pressures()
{
  for (std::size_t i = 0; i < _outlets.size(); ++i)
    _outlet_p[i] = _outlets[i].pressure(outlet_flow_rate(static_cast<int>(i)),
                                        _t, _bdf->value);
}

void NavierStokes::add_outlet_loads(std::span<T> residual)
{
  // b_k: the owned rows of int_k n . v (ghost contributions summed in).
  const std::int32_t owned = static_cast<std::int32_t>(_dirichlet_row.size());
  PetscScalar* u = nullptr;
  ANXFSI_PETSC_CHECK(MatDenseGetArrayWrite(_outlet_U, &u));
  for (std::size_t k = 0; k < _outlets.size(); ++k)
  {
    dolfinx::la::Vector<T> load(_b->map(), _b->bs());
    dolfinx::fem::assemble_vector(load.mutable_array(),
                                  *_outlet_forms[k].normal);
    load.scatter_rev(std::plus<T>());
    std::span<const T> b = load.array();
    for (std::int32_t i = 0; i < owned; ++i)
    {
      residual[i] += _outlet_p[k] * b[i];
      // Dirichlet rows and columns: the update there is zero.
      u[k * owned + i] = _dirichlet_row[i] ? 0.0 : b[i];
    }
  }
  ANXFSI_PETSC_CHECK(MatDenseRestoreArrayWrite(_outlet_U, &u));
}

void NavierStokes::update_outlet_coupling()
{
  PetscScalar* c = nullptr;
  ANXFSI_PETSC_CHECK(VecGetArrayWrite(_outlet_slopes, &c));
  for (std::size_t k = 0; k < _outlets.size(); ++k)
    c[k] = _outlets[k].slope(_bdf->value);
  ANXFSI_PETSC_CHECK(VecRestoreArrayWrite(_outlet_slopes, &c));
}

double NavierStokes::assemble_residual(bool outlet_law)
{
  // Resistance law from the current iterate, so that at convergence P and
  // Q_out belong to the same solution. Several outlets: the form's p_out
  // stays 0 and each outlet's P_k b_k is added to the residual.
  if (outlet_law && coupled_outlets())
    update_outlet_pressures();
  else if (outlet_law)
    _outlet_p[0] = _p_out->value[0] = outlet_law_pressure();
  std::span<T> b = _b->mutable_array();
  std::fill(b.begin(), b.end(), 0.0);
  dolfinx::fem::assemble_vector(b, *_F);
  _b->scatter_rev(std::plus<T>());
  if (coupled_outlets())
    add_outlet_loads(b);
  // Dirichlet rows: x - g. The iterate satisfies the Dirichlet values from
  // the first iteration on (see solve_newton), so no lifting is needed.
  dolfinx::fem::set_bc(b, _bcs, std::span<const T>(_up->x()->array()), -1.0);
  // The array was written behind PETSc's back: drop its cached norms.
  mark_modified(_b_petsc);
  PetscReal norm = 0;
  ANXFSI_PETSC_CHECK(VecNorm(_b_petsc, NORM_2, &norm));
  return norm;
}

void NavierStokes::assemble_jacobian()
{
  ANXFSI_PETSC_CHECK(MatZeroEntries(_A));
  dolfinx::fem::assemble_matrix(
      dolfinx::la::petsc::Matrix::set_block_fn(_A, ADD_VALUES), *_J, _bcs);
  ANXFSI_PETSC_CHECK(MatAssemblyBegin(_A, MAT_FLUSH_ASSEMBLY));
  ANXFSI_PETSC_CHECK(MatAssemblyEnd(_A, MAT_FLUSH_ASSEMBLY));
  dolfinx::fem::set_diagonal(
      dolfinx::la::petsc::Matrix::set_fn(_A, INSERT_VALUES), *_W, _bcs);
  ANXFSI_PETSC_CHECK(MatAssemblyBegin(_A, MAT_FINAL_ASSEMBLY));
  ANXFSI_PETSC_CHECK(MatAssemblyEnd(_A, MAT_FINAL_ASSEMBLY));
  if (coupled_outlets())
    update_outlet_coupling();
}

double NavierStokes::begin_step(double t, bool keep_reference,
                                StepReport& report)
{
  _t = t;
  report.t = t;
  _level = Level::unsolved; // until the solve succeeds
  apply_inlet(t);
  // Impose the Dirichlet values on the first iterate.
  dolfinx::fem::set_bc(_up->x()->mutable_array(), _bcs);
  _up->x()->scatter_fwd();
  const double r = timed_residual(report);
  report.residual_initial = r;
  if (!std::isfinite(r))
    throw NotFinite("NavierStokes: residual of the first iterate is not "
                    "finite at t = " +
                    std::to_string(t) +
                    " (non-finite previous level, wall or inlet data)");
  if (!keep_reference)
    _step_residual = r;
  return r;
}

void NavierStokes::finish_step(StepReport& report)
{
  _level = Level::solved;
  update_fields();
  // The laws at the solution's own flows (the semi-implicit step's one
  // solve meets them without a residual after it).
  if (coupled_outlets())
    update_outlet_pressures();
  report.q_in = inlet_flow_rate();
  report.q_out = outlet_flow_rate();
  report.p_out = outlet_pressure();
  for (int i = 0; i < num_outlets(); ++i)
  {
    report.q_outlets.push_back(outlet_flow_rate(i));
    report.p_outlets.push_back(outlet_pressure(i));
  }
}

double NavierStokes::step_tolerance() const
{
  return std::max(_parameters.newton_atol,
                  _parameters.newton_rtol * _step_residual);
}

bool NavierStokes::contracts_poorly(double r, double r_previous) const
{
  return r > _parameters.reuse_contraction * r_previous;
}

double NavierStokes::timed_residual(StepReport& report, bool outlet_law)
{
  dolfinx::common::Timer timer("fluid: assemble residual");
  const double r = assemble_residual(outlet_law);
  report.time_assemble += timer.stop();
  return r;
}

void NavierStokes::timed_jacobian(StepReport& report)
{
  dolfinx::common::Timer timer("fluid: assemble Jacobian");
  assemble_jacobian();
  report.time_assemble += timer.stop();
  ++report.jacobian_assemblies;
  _jacobian_of_step = true;
}

void NavierStokes::apply_update(StepReport& report, bool new_matrix)
{
  linear_solve(report, new_matrix);
  ++report.newton_iterations;
  // x was written outside PETSc since the last norm (set_bc, copies).
  mark_modified(_x_petsc);
  ANXFSI_PETSC_CHECK(VecAXPY(_x_petsc, -1.0, _dx_petsc));
  _up->x()->scatter_fwd();
}

bool NavierStokes::is_root() const
{
  int rank = 0;
  MPI_Comm_rank(_domain.mesh->comm(), &rank);
  return rank == 0;
}

StepReport NavierStokes::solve_newton(double t, bool keep_reference)
{
  dolfinx::common::Timer total_timer("fluid: step");
  StepReport report;
  double r = begin_step(t, keep_reference, report);
  const double r_tol = step_tolerance();

  // A coupling sub-iteration moves the wall by a small increment: the
  // Jacobian of the previous solve of this step is still a good one.
  const bool reuse = keep_reference && _parameters.reuse_jacobian;
  bool fresh_jacobian = !(reuse && _jacobian_of_step);
  bool converged = r <= r_tol;
  while (!converged &&
         report.newton_iterations < _parameters.newton_max_iterations)
  {
    if (fresh_jacobian)
      timed_jacobian(report);
    const int its_before = report.krylov_iterations;
    apply_update(report, fresh_jacobian);
    const int its = report.krylov_iterations - its_before;
    PetscReal dx_norm = 0, x_norm = 0;
    ANXFSI_PETSC_CHECK(VecNorm(_dx_petsc, NORM_2, &dx_norm));
    ANXFSI_PETSC_CHECK(VecNorm(_x_petsc, NORM_2, &x_norm));
    const double r_previous = r;
    r = timed_residual(report);
    if (!std::isfinite(r))
      throw NotFinite("NavierStokes: residual is not finite at t = " +
                      std::to_string(t));
    // A chord iteration that contracts poorly: the stored Jacobian is
    // too old; a Newton iteration always gets a fresh one.
    fresh_jacobian = !reuse || contracts_poorly(r, r_previous);
    if (_parameters.verbose && is_root())
      std::cout << "  fluid Newton " << report.newton_iterations
                << ": |F| = " << r << ", |dx| = " << dx_norm
                << ", krylov = " << its << std::endl;
    converged = r <= r_tol || dx_norm <= _parameters.newton_stol * x_norm;
  }
  report.residual_final = r;
  report.converged = converged;
  if (!converged)
    throw std::runtime_error(
        "NavierStokes: Newton did not converge at t = " + std::to_string(t) +
        " (|F| = " + std::to_string(r) +
        ", |F_0| = " + std::to_string(report.residual_initial) + ")");
  finish_step(report);
  report.time_total = total_timer.stop();
  return report;
}

void NavierStokes::set_up_preconditioner(StepReport& report, bool rebuild)
{
  dolfinx::common::Timer setup("fluid: preconditioner set-up");
  // The first set-up is where the inner solvers read their options: a
  // PETSc error there is the options' fault.
  const bool first = !_options_checked;
  auto set_up = [first](KSP ksp)
  {
    if (first)
      ANXFSI_PETSC_CHECK_OPTIONS(KSPSetUp(ksp), ksp);
    else
      ANXFSI_PETSC_CHECK(KSPSetUp(ksp));
  };
  if (_schur_pc && rebuild &&
      _schur_pc->update(_parameters.rho * _bdf->value[0]))
    ++report.laplacian_setups;
  ANXFSI_PETSC_CHECK(
      KSPSetReusePreconditioner(_ksp, rebuild ? PETSC_FALSE : PETSC_TRUE));
  set_up(_ksp);
  // Field split sets its blocks' solvers up lazily, in the first
  // application: do it here, so that set-up time is counted as such and
  // every inner solver has read its options before the check.
  if (rebuild || first)
    for_each_split_solver(_ksp, [&](PetscInt, KSP sub) { set_up(sub); });
  report.time_setup += setup.stop();
  if (!_options_checked)
  {
    petsc::check_options_used(_domain.mesh->comm(), _parameters.options_prefix);
    _options_checked = true;
  }
}

void NavierStokes::linear_solve(StepReport& report, bool new_matrix)
{
  dolfinx::common::Timer timer("fluid: linear solve");
  dolfinx::common::Timer total;
  if (!_ksp_ready)
    set_up_linear_solver(_bdf->value[0] == 0);
  // A new matrix gets a new preconditioner unless the current one (built
  // earlier in this step) still works: its iterations did not grow past
  // reuse_growth times those of its first solve.
  const bool rebuild =
      new_matrix &&
      !(_pc_current && _parameters.preconditioner_reuse_growth > 0);
  set_up_preconditioner(report, rebuild);
  if (rebuild)
    ++report.preconditioner_setups;
  ANXFSI_PETSC_CHECK(KSPSolve(_ksp, _b_petsc, _dx_petsc));
  PetscInt its = 0;
  ANXFSI_PETSC_CHECK(KSPGetIterationNumber(_ksp, &its));
  KSPConvergedReason reason;
  ANXFSI_PETSC_CHECK(KSPGetConvergedReason(_ksp, &reason));
  report.krylov_iterations += its;
  if (reason == KSP_DIVERGED_NANORINF)
    throw NotFinite("NavierStokes: the linear solve is not finite at t = " +
                    std::to_string(_t) +
                    " (non-finite matrix, right-hand side or preconditioner)");
  if (reason < 0 && !rebuild && new_matrix)
  {
    // The kept preconditioner failed on this matrix: build a new one.
    _pc_current = false;
    report.time_solve += total.stop();
    linear_solve(report, true);
    return;
  }
  if (reason < 0)
    throw std::runtime_error(
        "NavierStokes: linear solve failed at t = " + std::to_string(_t) +
        ": " + petsc::solve_failure(_ksp));
  keep_or_retire_preconditioner(rebuild, static_cast<int>(its));
  report.time_solve += total.stop();
}

void NavierStokes::keep_or_retire_preconditioner(bool rebuilt, int iterations)
{
  if (rebuilt)
  {
    _pc_current = true;
    _pc_fresh_iterations = iterations;
  }
  else if (iterations > _parameters.preconditioner_reuse_growth *
                            std::max(_pc_fresh_iterations, 1))
    _pc_current = false; // too slow now: rebuild for the next matrix
}

StepReport NavierStokes::solve_semi_implicit(double t, bool keep_reference)
{
  dolfinx::common::Timer total_timer("fluid: step");
  StepReport report;
  // F is affine in the unknown: one Newton step from any first iterate
  // solves it, to the Krylov tolerance.
  double r = begin_step(t, keep_reference, report);
  // A coupling sub-iteration moves the wall by a small increment: the
  // matrix of the step's previous solve is then kept, and chord iterations
  // on the true residual (current geometry) meet the step's tolerance.
  // That pays where assembly outweighs a solve (the tube: ~5 solves' worth;
  // R2: less than one, no gain; docs/case-files.md, [fluid]).
  const bool chord =
      keep_reference && _parameters.reuse_jacobian && _jacobian_of_step;
  if (!chord)
    timed_jacobian(report);
  // A sub-iteration's solve stops at rtol times the step's first |F| too.
  ScopedKrylovTolerances tolerance(
      keep_reference && _ksp_ready ? _ksp : nullptr,
      [&](double rtol, double atol)
      { return std::pair(rtol, std::max(atol, rtol * _step_residual)); });
  apply_update(report, !chord);
  // Iterate on the true residual when the matrix is not the operator of
  // this geometry (chord) or misses the outlet law's dP/dQ (pressure
  // inlet: Q_out depends on P).
  const bool iterated =
      chord || (single_flow_dependent_outlet() && _parameters.pressure_inlet);
  if (iterated)
    r = iterate_on_residual(report, chord);
  r = meet_mass_balance(report, iterated, r);
  tolerance.restore();
  if (single_flow_dependent_outlet() && !_parameters.pressure_inlet)
    shift_to_outlet_law_pressure();
  // |F| of the solution: the fixed point's last residual, else the Krylov
  // (true, right-preconditioned) residual of the one solve.
  PetscReal krylov_residual = 0;
  ANXFSI_PETSC_CHECK(KSPGetResidualNorm(_ksp, &krylov_residual));
  report.residual_final = iterated ? r : krylov_residual;
  report.converged = true;
  finish_step(report);
  if (!std::isfinite(report.residual_final))
    throw NotFinite("NavierStokes: semi-implicit step not finite at t = " +
                    std::to_string(t));
  report.time_total = total_timer.stop();
  return report;
}

double NavierStokes::meet_mass_balance(StepReport& report, bool assembled,
                                       double residual)
{
  // The residual's pressure rows sum to int div u (the pressure basis sums
  // to 1, its gradient to 0: PSPG drops out), the discrete mass defect
  // Q_out + Q_wall - Q_in, linear in u. A Krylov tolerance relative to |b|
  // leaves a defect that grows with the mesh (the basilar tip at medium:
  // 4.8e-7 of Q_in, median, at rtol 1e-8; docs/results/surface). Above
  // mass_balance_rtol the residual left is solved for again with the
  // same operator and preconditioner, to the reduction the defect needs.
  const double rtol = _parameters.mass_balance_rtol;
  if (!(rtol > 0))
    return residual;
  const double flow =
      std::max(std::abs(inlet_flow_rate()), std::abs(outlet_flow_rate()));
  Vec r = assembled ? _b_petsc : _r_petsc;
  for (int k = 0;; ++k)
  {
    if (!assembled) // the step is affine: F(x - dx) = b - A dx
    {
      Mat op = nullptr;
      ANXFSI_PETSC_CHECK(KSPGetOperators(_ksp, &op, nullptr));
      ANXFSI_PETSC_CHECK(MatMult(op, _dx_petsc, _r_petsc));
      ANXFSI_PETSC_CHECK(VecAYPX(_r_petsc, -1.0, _b_petsc));
    }
    const double defect = std::abs(mass_defect(r));
    report.mass_defect = flow > 0 ? defect / flow : 0;
    if (!(defect > rtol * flow) || k == _parameters.mass_balance_max_solves)
      break;
    // The Krylov tolerance is relative to the residual left; the defect
    // falls with it, about as fast (a margin of 10, clamped).
    const double reduction = std::clamp(0.1 * rtol * flow / defect, 1e-3, 0.1);
    ScopedKrylovTolerances tolerance(_ksp, [&](double, double)
                                     { return std::pair(reduction, 0.0); });
    if (!assembled)
      ANXFSI_PETSC_CHECK(VecCopy(_r_petsc, _b_petsc));
    apply_update(report, false);
    ++report.mass_balance_solves;
    if (assembled)
      residual = timed_residual(report, !residual_keeps_outlet_pressure());
  }
  return residual;
}

double NavierStokes::mass_defect(Vec r) const
{
  PetscInt owned = 0;
  ANXFSI_PETSC_CHECK(VecGetLocalSize(r, &owned));
  const PetscScalar* values = nullptr;
  ANXFSI_PETSC_CHECK(VecGetArrayRead(r, &values));
  double local = 0;
  for (std::int32_t d : _pressure_dofs)
    if (d < owned)
      local += values[d];
  ANXFSI_PETSC_CHECK(VecRestoreArrayRead(r, &values));
  double defect = 0;
  MPI_Allreduce(&local, &defect, 1, MPI_DOUBLE, MPI_SUM, _domain.mesh->comm());
  return defect;
}

double NavierStokes::iterate_on_residual(StepReport& report, bool chord)
{
  // Same matrix and preconditioner, a fresh matrix once an iteration
  // contracts |F| by less than reuse_contraction. With a velocity inlet
  // the chord keeps P (shift_to_outlet_law_pressure sets it): re-evaluating
  // it would feed the round-off of each update's Q_out, times R, back into
  // the outlet traction, and that loop does not contract for a resistance
  // of the benchmark's size.
  const bool outlet_law = !residual_keeps_outlet_pressure();
  const double r_tol = step_tolerance();
  bool matrix_of_geometry = !chord;
  double r_previous = report.residual_initial;
  double r = timed_residual(report, outlet_law);
  while (std::isfinite(r) && r > r_tol &&
         report.newton_iterations < _parameters.newton_max_iterations)
  {
    const bool refresh = !matrix_of_geometry && contracts_poorly(r, r_previous);
    if (refresh)
    {
      timed_jacobian(report);
      matrix_of_geometry = true;
    }
    apply_update(report, refresh);
    r_previous = r;
    r = timed_residual(report, outlet_law);
    if (_parameters.verbose && is_root())
      std::cout << "  fluid " << (chord ? "chord " : "resistance ")
                << report.newton_iterations << ": |F| = " << r
                << (refresh ? " (new matrix)" : "") << ", tolerance " << r_tol
                << std::endl;
  }
  if (!std::isfinite(r))
    throw NotFinite("NavierStokes: residual is not finite at t = " +
                    std::to_string(_t));
  if (r > r_tol)
  {
    std::ostringstream what;
    what << "NavierStokes: the semi-implicit step's "
         << (chord ? "chord" : "resistance")
         << " iteration did not converge at t = " << _t << " s (|F| = " << r
         << ", tolerance " << r_tol << ", " << report.newton_iterations
         << " solves)";
    throw std::runtime_error(what.str());
  }
  return r;
}

void NavierStokes::shift_to_outlet_law_pressure()
{
  // Implicit resistance outlet. With the inlet velocity given, a change
  // dP of the outlet traction is met exactly by p + dP with the same
  // velocity (-int dP div v = -dP int_outlet v.n; the residual sees only
  // grad p), so the step's Q_out does not depend on P: shift the pressure
  // to P(Q_out) of this solution.
  const double used = _p_out->value[0];
  const double implicit = outlet_law_pressure();
  std::span<T> up = _up->x()->mutable_array();
  for (std::int32_t d : _pressure_dofs)
    up[d] += implicit - used;
  _outlet_p[0] = _p_out->value[0] = implicit;
}

void NavierStokes::update_fields()
{
  std::span<const T> up = _up->x()->array();
  std::span<T> u = _u->x()->mutable_array(), p = _p->x()->mutable_array();
  for (std::size_t i = 0; i < _velocity_dofs.size(); ++i)
    u[i] = up[_velocity_dofs[i]];
  for (std::size_t i = 0; i < _pressure_dofs.size(); ++i)
    p[i] = up[_pressure_dofs[i]];
  if (_u_vertex != _u)
    _u_vertex->interpolate(*_u);
}

void NavierStokes::set_velocity(const Function& u)
{
  std::span<const T> values = u.x()->array();
  for (auto& f : {_up, _up_n})
  {
    std::span<T> up = f->x()->mutable_array();
    for (std::size_t i = 0; i < _velocity_dofs.size(); ++i)
      up[_velocity_dofs[i]] = values[i];
  }
  _level = Level::unsolved;
  update_fields();
}

double NavierStokes::inlet_flow_rate() const { return functional(*_Q_in); }
double NavierStokes::outlet_flow_rate() const { return functional(*_Q_out); }
double NavierStokes::mean_inlet_pressure() const
{
  return functional(*_p_in) / functional(*_area_in);
}
double NavierStokes::mean_outlet_pressure() const
{
  return functional(*_p_outlet) / functional(*_area_out);
}
double NavierStokes::outlet_flow_rate(int i) const
{
  return functional(*_outlet_forms.at(i).Q);
}
double NavierStokes::mean_outlet_pressure(int i) const
{
  return functional(*_outlet_forms.at(i).p) /
         functional(*_outlet_forms.at(i).area);
}

void NavierStokes::compute_wall_shear_stress(Function& wss) const
{
  compute_wall_shear_stress(wss, _parameters.wss_recovery);
}

void NavierStokes::compute_wall_shear_stress(Function& wss,
                                             WssRecovery recovery) const
{
  dolfinx::common::Timer timer("fluid: wall shear stress");
  if (recovery == WssRecovery::boundary_flux)
    boundary_flux_wall_shear_stress(wss);
  else
    project_wall_shear_stress(wss);
}

void NavierStokes::project_wall_shear_stress(Function& wss) const
{
  // Lumped facet mass: recomputed because the wall may move (ALE).
  dolfinx::la::Vector<T> mass(_V1->dofmap()->index_map,
                              _V1->dofmap()->index_map_bs());
  dolfinx::fem::assemble_vector(mass.mutable_array(), *_M_wall);
  mass.scatter_rev(std::plus<T>());
  std::span<T> w = wss.x()->mutable_array();
  std::fill(w.begin(), w.end(), 0.0);
  dolfinx::fem::assemble_vector(w, *_L_wss);
  wss.x()->scatter_rev(std::plus<T>());
  std::span<const T> m = mass.array();
  const std::size_t owned =
      _V1->dofmap()->index_map->size_local() * _V1->dofmap()->index_map_bs();
  for (std::size_t i = 0; i < owned; ++i)
    w[i] = m[i] > 0 ? w[i] / m[i] : 0.0;
  wss.x()->scatter_fwd();
}

void NavierStokes::boundary_flux_wall_shear_stress(Function& wss) const
{
  if (_level == Level::unsolved)
    throw std::runtime_error(
        "NavierStokes: the boundary-flux wall shear stress is the residual "
        "of a solved step, and none was solved since the initial data, "
        "set_velocity or the restart (use wss_recovery = \"projection\")");
  // After advance() the history has moved on by one level: the committed
  // step's residual is _F_committed (same constants, the previous history).
  const dolfinx::fem::Form<T>& residual =
      _level == Level::committed ? *_F_committed : *_F;
  if (_V1 == _V)
    wall_reaction(residual, wss);
  else
  {
    // P2: the nodal forces against the P1 basis functions of the vertices
    // (each is the sum of the P2 ones with the P1 -> P2 interpolation
    // weights), over the lumped P1 area.
    Function force(_V);
    wall_reaction(residual, force);
    restrict_to_vertices(force, wss);
  }
  // The rims get the projected value; it costs a facet assembly only.
  Function projected(_V1);
  project_wall_shear_stress(projected);
  // Lumped areas and area-weighted normals of the current geometry.
  auto map = _V1->dofmap()->index_map;
  const int bs = _V1->dofmap()->index_map_bs();
  dolfinx::la::Vector<T> area(map, bs), normal(map, bs);
  dolfinx::fem::assemble_vector(area.mutable_array(), *_M_wall);
  dolfinx::fem::assemble_vector(normal.mutable_array(), *_N_wall);
  area.scatter_rev(std::plus<T>());
  normal.scatter_rev(std::plus<T>());
  std::span<T> w = wss.x()->mutable_array();
  std::span<const T> a = area.array(), nv = normal.array(),
                     pr = projected.x()->array();
  for (std::int32_t node = 0; node < map->size_local(); ++node)
  {
    T* f = &w[bs * node];
    const T* n = &nv[bs * node];
    const double area_i = a[bs * node];
    if (!(area_i > 0))
      continue; // off the wall (the reaction is zero there)
    if (_on_section[node])
    {
      std::copy_n(&pr[bs * node], bs, f);
      continue;
    }
    const double n_norm = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    double fn = 0;
    for (int k = 0; k < 3; ++k)
      fn += f[k] * n[k] / n_norm;
    for (int k = 0; k < 3; ++k)
      f[k] = (f[k] - fn * n[k] / n_norm) / area_i;
  }
  wss.x()->scatter_fwd();
}

void NavierStokes::restrict_to_vertices(const Function& fine,
                                        Function& vertex) const
{
  // The transpose of P1 -> P2 interpolation: a vertex dof takes its own
  // value, an edge dof half to each end vertex. Each owned P2 dof counts
  // once; the vertices' shares on other ranks are added by scatter_rev.
  const auto& dofmap2 = *_V->dofmap();
  const auto& dofmap1 = *_V1->dofmap();
  const std::int32_t owned2 = dofmap2.index_map->size_local();
  std::vector<char> done(owned2 + dofmap2.index_map->num_ghosts(), 0);
  std::span<const T> f2 = fine.x()->array();
  std::span<T> f1 = vertex.x()->mutable_array();
  std::fill(f1.begin(), f1.end(), 0.0);
  // Basix's edges of the reference tetrahedron (its P2 edge dofs 4-9).
  constexpr std::array<std::array<int, 2>, 6> edges{
      {{2, 3}, {1, 3}, {1, 2}, {0, 3}, {0, 2}, {0, 1}}};
  const std::int32_t num_cells =
      _domain.mesh->topology().index_map(3)->size_local() +
      _domain.mesh->topology().index_map(3)->num_ghosts();
  for (std::int32_t c = 0; c < num_cells; ++c)
  {
    auto d2 = dofmap2.cell_dofs(c);
    auto d1 = dofmap1.cell_dofs(c);
    for (int k = 0; k < 10; ++k)
    {
      const std::int32_t b = d2[k];
      if (b >= owned2 || done[b])
        continue;
      done[b] = 1;
      auto add = [&](int v, double weight)
      {
        for (int i = 0; i < 3; ++i)
          f1[3 * d1[v] + i] += weight * f2[3 * b + i];
      };
      if (k < 4)
        add(k, 1.0);
      else
        for (int v : edges[k - 4])
          add(v, 0.5);
    }
  }
  vertex.x()->scatter_rev(std::plus<T>());
  vertex.x()->scatter_fwd();
}

std::int64_t NavierStokes::num_dofs() const
{
  return _W->dofmap()->index_map->size_global() * _W->dofmap()->index_map_bs();
}
} // namespace anxfsi::fluid
