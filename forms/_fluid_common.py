# Shared UFL of the fluid: incompressible Navier-Stokes in ALE form, P1-P1
# with residual-based VMS stabilisation or P2-P1 Taylor-Hood with SUPG and
# grad-div (discretisation()), BDF1/BDF2 in time, resistance outlet with
# backflow stabilisation, the wall-shear-stress and flux functionals and
# the Schur-complement approximation of the preconditioner.
# The viscosity laws are files of their own (forms/laws/fluid/); the build
# (forms/laws/generate_laws.py) writes one form file per law and scheme that
# calls navier_stokes_forms() and binds what it returns to module-level
# names: FFCx names the generated kernels, coefficients and constants
# after those names, and the solver (cpp/anxfsi/fluid/navier_stokes.cpp)
# looks them up by them.
from dataclasses import dataclass
from types import SimpleNamespace

import ufl
from ufl import (Coefficient, Constant, FacetNormal, FiniteElement,
                 FunctionSpace, JacobianInverse, Measure, Mesh, MixedElement,
                 TestFunction, TestFunctions, TrialFunction, VectorElement,
                 as_vector, derivative, div, dot, grad, inner, split, sqrt,
                 sym, tr)

from _tags import FSI, INLET, OUTLET  # cpp/anxfsi/core/tags.h

# P1 fields make D(u) and mu cellwise constant, so degree 2 integrates the
# Galerkin terms exactly; without it UFL estimates absurd degrees for the
# Carreau-Yasuda powers. P2: degree 5 integrates the Newtonian Galerkin
# terms exactly (convection P2 . P1 . P2; mass 4, viscous 2).
QUADRATURE_DEGREE = {1: 2, 2: 5}

# Inverse-estimate constant of the viscous part of tau_M for linear
# tetrahedra with G = J^-T J^-1 (Bazilevs et al. 2007 use 36). For degree
# p the metric is that of the node spacing h/p, G_p = p^2 G (discretisation):
# the convective part grows by p^2 = 4 and the viscous one, with the same
# constant, by p^4 = 16 (the p^4 growth of the inverse estimate
# |div grad v| <= C p^2 h^-1 |grad v|, squared).
C_INVERSE = 36.0

cell = ufl.tetrahedron
P1v = VectorElement("Lagrange", cell, 1)
P1 = FiniteElement("Lagrange", cell, 1)
mesh = Mesh(VectorElement("Lagrange", cell, 1))
W = FunctionSpace(mesh, MixedElement([P1v, P1]))
V = FunctionSpace(mesh, P1v)
Q = FunctionSpace(mesh, P1)

md = {"quadrature_degree": QUADRATURE_DEGREE[1]}
dx = Measure("dx", domain=mesh, metadata=md)
ds = Measure("ds", domain=mesh, metadata=md)


# The forms the solver uses, in the order of CompiledForms
# (cpp/anxfsi/fluid/viscosity_laws.h): the registry's initialisers name
# them, so a form added here and not there fails to compile.
SOLVER_FORMS = ("F", "J", "L_wss", "M_wall", "N_wall", "Q_in", "Q_out",
                "p_in", "area_in", "p_outlet", "area_out", "Q_in_data", "K_p",
                "m_p", "D_p", "m_lumped", "outlet_normal")


def discretisation(velocity_degree):
    """Spaces, measures and stabilisation of one velocity degree.

    W the mixed (velocity, pressure) space, V its velocity space, V1 the P1
    vector space of the vertex fields (mesh velocity, wall shear stress;
    the geometry is P1, so its velocity is exactly P1), Q the P1 pressure.
    1: P1-P1 with the full VMS (SUPG, PSPG, LSIC); the strong residual has
    no viscous term (cellwise-constant D(u) and mu).
    2: P2-P1 Taylor-Hood, inf-sup stable, so no PSPG (it would also add a
    pressure block the Taylor-Hood pair does not need): SUPG for convection,
    with the viscous term of the strong residual (P2 has second
    derivatives), and the grad-div (LSIC) term, which improves the mass
    balance of Taylor-Hood and is the weight of the Schur approximation's
    pressure mass (schur_complement_forms)."""
    if velocity_degree == 1:
        return SimpleNamespace(degree=1, W=W, V=V, V1=V, Q=Q, dx=dx, ds=ds,
                               pspg=True, viscous_residual=False)
    P2v = VectorElement("Lagrange", cell, velocity_degree)
    md_p = {"quadrature_degree": QUADRATURE_DEGREE[velocity_degree]}
    return SimpleNamespace(
        degree=velocity_degree, W=FunctionSpace(mesh, MixedElement([P2v, P1])),
        V=FunctionSpace(mesh, P2v), V1=V, Q=Q,
        dx=Measure("dx", domain=mesh, metadata=md_p),
        ds=Measure("ds", domain=mesh, metadata=md_p),
        pspg=False, viscous_residual=True)


def shear_rate(u, floor):
    """Regularised shear rate sqrt(2 D:D + floor^2) [1/s]: smooth at rest so
    Newton can differentiate the viscosity."""
    D = sym(grad(u))
    return sqrt(2 * inner(D, D) + floor**2)


@dataclass
class FluidData:
    """The unknowns and the data of the fluid forms, set by the solver."""
    up: Coefficient      # (velocity [m/s], pressure [Pa]) at t^{n+1}
    up_n: Coefficient    # at t^n
    up_nm1: Coefficient  # at t^{n-1} (BDF2 only)
    w: Coefficient       # mesh velocity [m/s] (zero for rigid walls)
    g_in: Coefficient    # inlet Dirichlet data [m/s]
    rho: Constant        # density [kg/m^3]
    bdf: Constant        # BDF weights / dt, shape (3,) [1/s]
    tau_dt: Constant     # transient part of tau_M^-2 [1/s^2]
    p_out: Constant      # outlet pressure [Pa]
    p_inlet: Constant    # inlet pressure [Pa] (pressure-driven inflow)
    beta: Constant       # backflow stabilisation coefficient [-]
    extrap: Constant     # semi-implicit: extrapolation weights, shape (2,)


def fluid_data(h, semi_implicit):
    # Created in the order of the fields (after the viscosity law's
    # constants): FFCx numbers a form's coefficients and constants in
    # creation order, so this order keeps the generated code as it was.
    # The mesh velocity is a vertex field (h.V1), the inlet data a field of
    # the velocity space (its Dirichlet values).
    W = h.W
    return FluidData(
        up=Coefficient(W), up_n=Coefficient(W), up_nm1=Coefficient(W),
        w=Coefficient(h.V1), g_in=Coefficient(h.V), rho=Constant(mesh),
        bdf=Constant(mesh, shape=(3,)), tau_dt=Constant(mesh),
        p_out=Constant(mesh), p_inlet=Constant(mesh), beta=Constant(mesh),
        extrap=Constant(mesh, shape=(2,)) if semi_implicit else None)


def flow(h, d, viscosity):
    """The fields of the weak form. u_adv is the velocity the
    nonlinearities (convection, viscosity, VMS parameters, backflow switch)
    are evaluated at: u itself (Newton), or semi-implicitly the
    extrapolation u* = extrap[0] u_n + extrap[1] u_nm1, which makes the
    residual affine in up."""
    u, p = split(d.up)
    u_n, u_nm1 = split(d.up_n)[0], split(d.up_nm1)[0]
    v, q = TestFunctions(h.W)
    if d.extrap is None:
        u_adv = u
    else:
        u_adv = d.extrap[0] * u_n + d.extrap[1] * u_nm1
    return SimpleNamespace(
        u=u, p=p, v=v, q=q, n=FacetNormal(mesh), u_adv=u_adv,
        mu=viscosity(u_adv),
        a=u_adv - d.w,  # ALE convective velocity
        dudt=d.bdf[0] * u + d.bdf[1] * u_n + d.bdf[2] * u_nm1)


def vms_parameters(h, d, f):
    """Metric-tensor stabilisation parameters (Hachem et al. 2010, Bazilevs
    et al. 2007): tau_M [s], tau_C [m^2/s]; G the metric of the node
    spacing (C_INVERSE)."""
    K = JacobianInverse(mesh)
    G = K.T * K if h.degree == 1 else h.degree**2 * (K.T * K)
    nu = f.mu / d.rho
    tau_m = 1 / sqrt(d.tau_dt + dot(f.a, G * f.a)
                     + C_INVERSE * nu**2 * inner(G, G))
    tau_c = 1 / (tau_m * tr(G))
    return tau_m, tau_c


def navier_stokes_residual(h, d, f, tau_m, tau_c):
    """The weak form F(up; v, q) = 0 of momentum and mass."""
    u, p, v, q, n, a, mu, rho = f.u, f.p, f.v, f.q, f.n, f.a, f.mu, d.rho
    dx, ds = h.dx, h.ds
    # Galerkin terms; the convection is relative to the moving mesh.
    inertia = rho * inner(f.dudt + grad(u) * a, v) * dx
    viscous = inner(2 * mu * sym(grad(u)), sym(grad(v))) * dx
    pressure = p * div(v) * dx
    continuity = q * div(u) * dx
    # VMS: the velocity subscale u' = -tau_M r_m / rho and the pressure
    # subscale p' = -rho tau_C r_c, from the strong residuals (the viscous
    # term of r_m vanishes for P1: D(u) and mu are cellwise constant).
    # Taylor-Hood (discretisation): no PSPG, and r_m with its viscous term.
    r_m = rho * (f.dudt + grad(u) * a) + grad(p)
    if h.viscous_residual:
        r_m -= div(2 * mu * sym(grad(u)))
    r_c = div(u)
    test = grad(v) * a + grad(q) / rho if h.pspg else grad(v) * a
    vms = (tau_m * inner(test, r_m) * dx
           + rho * tau_c * r_c * div(v) * dx)
    # Outlet: (mu grad(u) - p I) n = -P n (the "do-nothing" form, which
    # fully developed flow satisfies; the symmetric traction would force
    # zero tangential traction on the outlet section).
    outlet = (d.p_out * inner(n, v) * ds(OUTLET)
              - mu * inner(grad(u).T * n, v) * ds(OUTLET))
    # Pressure-driven inlet, the same condition with P_in. With a velocity
    # inlet these rows are Dirichlet rows and drop out.
    inlet = (d.p_inlet * inner(n, v) * ds(INLET)
             - mu * inner(grad(u).T * n, v) * ds(INLET))
    # Backflow: -beta rho / 2 (u.n)_- u . v removes the kinetic energy that
    # inflow through the outlet brings in. The second 0.5 is that of
    # (u.n)_- = (u.n - |u.n|) / 2 = min(u.n, 0); factoring it out would
    # regroup the product and change the generated kernel.
    un_adv = dot(f.u_adv, n)
    backflow = -(0.5 * d.beta * rho * 0.5 * (un_adv - abs(un_adv))
                 * inner(u, v) * ds(OUTLET))
    return (inertia + viscous - pressure + continuity + vms + outlet + inlet
            + backflow)


def wall_shear_stress_forms(h, f, viscosity):
    """The wall shear stress, projected onto P1 on the wall with the lumped
    facet mass M_wall, at the viscosity of the solution itself in both
    schemes. Pressure has no tangential part, so only the viscous traction
    enters. N_wall: area-weighted nodal normals (the boundary-flux WSS
    removes the force's part along them). All three on the vertex space
    h.V1: for P2 the lumped P1 projection of the P2 traction (a lumped P2
    facet mass has zero and negative vertex entries on triangles)."""
    u, n, ds = f.u, f.n, h.ds
    vw = TestFunction(h.V1)
    traction = 2 * viscosity(u) * sym(grad(u)) * n
    # Sign: the shear force of the fluid on the wall (points downstream).
    wss = -(traction - dot(traction, n) * n)
    return SimpleNamespace(
        L_wss=inner(wss, vw) * ds(FSI),
        # (1, 1, 1) . vw: every component's row of vertex i gets the same
        # lumped area int phi_i dA.
        M_wall=inner(as_vector((1.0, 1.0, 1.0)), vw) * ds(FSI),
        N_wall=inner(n, vw) * ds(FSI))


def section_functionals(h, d, f):
    """Flow rates [m^3/s] (positive into / out of the domain), integrated
    pressures [Pa m^2] and areas [m^2] of the inlet and outlet sections,
    and the outlet's normal load vector outlet_normal [m^2]."""
    un, ds = dot(f.u, f.n), h.ds
    return SimpleNamespace(
        # int n . v: the momentum load of a unit outlet pressure, and the
        # gradient of Q_out (the solver's per-outlet coupling terms)
        outlet_normal=inner(f.n, f.v) * ds(OUTLET),
        Q_in=-un * ds(INLET), Q_out=un * ds(OUTLET),
        p_in=f.p * ds(INLET), area_in=1.0 * ds(INLET),
        p_outlet=f.p * ds(OUTLET), area_out=1.0 * ds(OUTLET),
        # the flow rate the inlet data carries
        Q_in_data=-dot(d.g_in, f.n) * ds(INLET))


def schur_complement_forms(h, d, f, tau_m, tau_c):
    """Pressure-space approximation of the Schur complement
    (schur_preconditioner.h):
        S^-1 ~ K_w^-1 + M_v^-1 + c_conv M^-1 D_w K_w^-1,
    K_w the Laplacian weighted by 1/(rho bdf0) + c_pspg tau_M / rho
    (reaction, and the PSPG block C), M_v the pressure mass weighted by
    1/(mu + c_lsic rho tau_C) (viscosity, and the grad-div term), D_w the
    convection on the pressure space (PCD, Kay, Loghin and Wathen 2002), M
    the plain pressure mass; masses lumped (row sums)."""
    rho, a, dx, ds = d.rho, f.a, h.dx, h.ds
    inv_reaction = Constant(mesh)  # 1 / (rho bdf0) [m^3 s/kg], 0 if steady
    schur_weights = Constant(mesh, shape=(3,))  # c_pspg, c_lsic, c_conv [-]
    pt, qt = TrialFunction(h.Q), TestFunction(h.Q)
    w_r = inv_reaction + schur_weights[0] * tau_m / rho
    c_conv = schur_weights[2] * rho * w_r
    return SimpleNamespace(
        inv_reaction=inv_reaction, schur_weights=schur_weights,
        K_p=w_r * inner(grad(pt), grad(qt)) * dx,
        m_p=qt / (f.mu + schur_weights[1] * rho * tau_c) * dx,
        D_p=(c_conv * dot(a, grad(pt)) * qt * dx
             - c_conv * dot(a, f.n) * pt * qt * ds(INLET)),
        m_lumped=qt * dx)


def navier_stokes_forms(viscosity, semi_implicit=False, velocity_degree=1):
    """All fluid forms for a viscosity law mu = viscosity(u) [Pa s].

    semi_implicit=False: the fully implicit residual F(up) and its Jacobian
    J (Newton). semi_implicit=True: the nonlinearities are evaluated at the
    extrapolated velocity (flow()), so F is affine in up and J is the
    matrix of one linear solve per step. The outlet pressure p_out stays a
    constant of the form either way (the solver makes it implicit).
    velocity_degree: 1 (P1-P1 VMS) or 2 (P2-P1 Taylor-Hood), see
    discretisation().

    Returns a namespace with the fields of FluidData, the residual F and
    Jacobian J, the fields of wall_shear_stress_forms(),
    section_functionals() and schur_complement_forms(), and `forms`, the
    list FFCx compiles (SOLVER_FORMS)."""
    h = discretisation(velocity_degree)
    d = fluid_data(h, semi_implicit)
    f = flow(h, d, viscosity)
    tau_m, tau_c = vms_parameters(h, d, f)
    F = navier_stokes_residual(h, d, f, tau_m, tau_c)
    J = derivative(F, d.up, TrialFunction(h.W))
    wss = wall_shear_stress_forms(h, f, viscosity)
    section = section_functionals(h, d, f)
    schur = schur_complement_forms(h, d, f, tau_m, tau_c)
    names = SimpleNamespace(**vars(d), F=F, J=J, **vars(wss),
                            **vars(section), **vars(schur))
    names.forms = [getattr(names, form) for form in SOLVER_FORMS]
    return names
