# Shared UFL for the fluid forms: P1-P1 incompressible Navier-Stokes in ALE
# form with residual-based VMS stabilisation, BDF1/BDF2 in time, resistance
# outlet with backflow stabilisation, and the wall-shear-stress and flux
# functionals. fluid.py (Newtonian) and fluid_carreau.py (Carreau-Yasuda)
# only differ in the viscosity they pass to navier_stokes_forms();
# fluid_semi_implicit.py and fluid_carreau_semi_implicit.py are the same
# forms with the nonlinearities extrapolated in time (semi_implicit=True).
import ufl
from ufl import (Coefficient, Constant, FacetNormal, FiniteElement,
                 FunctionSpace, JacobianInverse, Measure, Mesh, MixedElement,
                 SpatialCoordinate, TestFunction, TestFunctions, TrialFunction,
                 VectorElement, as_vector, derivative, div, dot, grad, inner,
                 split, sqrt, sym, tr)

from _tags import FSI, INLET, OUTLET  # noqa: F401 (cpp/anxfsi/core/tags.h)

# P1 fields make D(u) and mu cellwise constant, so degree 2 integrates the
# Galerkin terms exactly; without it UFL estimates absurd degrees for the
# Carreau-Yasuda powers.
QUADRATURE_DEGREE = 2

# Inverse-estimate constant of the viscous part of tau_M for linear
# tetrahedra with G = J^-T J^-1 (Bazilevs et al. 2007 use 36).
C_INVERSE = 36.0

cell = ufl.tetrahedron
P1v = VectorElement("Lagrange", cell, 1)
P1 = FiniteElement("Lagrange", cell, 1)
mesh = Mesh(VectorElement("Lagrange", cell, 1))
W = FunctionSpace(mesh, MixedElement([P1v, P1]))
V = FunctionSpace(mesh, P1v)
Q = FunctionSpace(mesh, P1)

md = {"quadrature_degree": QUADRATURE_DEGREE}
dx = Measure("dx", domain=mesh, metadata=md)
ds = Measure("ds", domain=mesh, metadata=md)


def shear_rate(u, floor):
    """Regularised shear rate sqrt(2 D:D + floor^2) [1/s]: smooth at rest so
    Newton can differentiate the viscosity."""
    D = sym(grad(u))
    return sqrt(2 * inner(D, D) + floor**2)


def carreau_yasuda_law():
    """The Carreau-Yasuda law
        mu = mu_inf + (mu_0 - mu_inf) (1 + (lambda g)^a)^((n - 1)/a),
    g the regularised shear rate, as (viscosity(u), its constants by name)."""
    c = dict(mu_0=Constant(mesh),         # zero-shear viscosity [Pa s]
             mu_inf=Constant(mesh),       # infinite-shear viscosity [Pa s]
             cy_lambda=Constant(mesh),    # relaxation time [s]
             cy_n=Constant(mesh),         # power-law index [-]
             cy_a=Constant(mesh),         # Yasuda transition exponent [-]
             shear_floor=Constant(mesh))  # shear-rate regularisation [1/s]

    def viscosity(u):
        g = shear_rate(u, c["shear_floor"])
        return c["mu_inf"] + (c["mu_0"] - c["mu_inf"]) * (
            1 + (c["cy_lambda"] * g)**c["cy_a"])**((c["cy_n"] - 1) / c["cy_a"])
    return viscosity, c


def navier_stokes_forms(viscosity, semi_implicit=False):
    """All fluid forms for a viscosity law mu = viscosity(u) [Pa s].

    semi_implicit=False: the fully implicit residual F(up) and its Jacobian
    (Newton). semi_implicit=True: the convective velocity, the viscosity,
    the VMS parameters and the backflow switch are taken from the velocity
    extrapolated from the two previous levels,
        u* = extrap[0] u_n + extrap[1] u_nm1,
    (ALE convective velocity u* - w), so F is affine in up and J is the
    matrix of one linear solve per step. The outlet pressure p_out stays a
    constant of the form either way (the solver makes it implicit).

    Returns a dict of names -> UFL objects; the form files put them in their
    namespace so FFCx names the kernels and coefficients after them."""
    up = Coefficient(W)          # (velocity [m/s], pressure [Pa]) at t^{n+1}
    up_n = Coefficient(W)        # at t^n
    up_nm1 = Coefficient(W)      # at t^{n-1} (BDF2 only)
    w = Coefficient(V)           # mesh velocity [m/s] (zero for rigid walls)
    g_in = Coefficient(V)        # inlet Dirichlet data [m/s]
    rho = Constant(mesh)         # density [kg/m^3]
    bdf = Constant(mesh, shape=(3,))  # BDF weights / dt [1/s]
    tau_dt = Constant(mesh)      # transient part of tau_M^-2 [1/s^2]
    p_out = Constant(mesh)       # outlet pressure [Pa]
    p_inlet = Constant(mesh)     # inlet pressure [Pa] (pressure-driven inflow)
    beta = Constant(mesh)        # backflow stabilisation coefficient [-]

    u, p = split(up)
    u_n, u_nm1 = split(up_n)[0], split(up_nm1)[0]
    v, q = TestFunctions(W)
    n = FacetNormal(mesh)

    extra = {}
    if semi_implicit:
        extrap = Constant(mesh, shape=(2,))  # extrapolation weights [-]
        extra["extrap"] = extrap
        u_adv = extrap[0] * u_n + extrap[1] * u_nm1
    else:
        u_adv = u
    mu = viscosity(u_adv)
    a = u_adv - w  # ALE convective velocity
    dudt = bdf[0] * u + bdf[1] * u_n + bdf[2] * u_nm1

    # Strong momentum residual; the viscous term vanishes for P1 (D(u) and
    # mu are cellwise constant).
    r_m = rho * (dudt + grad(u) * a) + grad(p)
    r_c = div(u)

    # Metric-tensor stabilisation parameters (Hachem et al. 2010, Bazilevs
    # et al. 2007): tau_M [s], tau_C [m^2/s].
    K = JacobianInverse(mesh)
    G = K.T * K
    nu = mu / rho
    tau_m = 1 / sqrt(tau_dt + dot(a, G * a) + C_INVERSE * nu**2 * inner(G, G))
    tau_c = 1 / (tau_m * tr(G))

    # Velocity subscale u' = -tau_M r_m / rho, pressure subscale
    # p' = -rho tau_C div u.
    un = dot(u, n)
    un_adv = dot(u_adv, n)
    F = (rho * inner(dudt + grad(u) * a, v) * dx
         + inner(2 * mu * sym(grad(u)), sym(grad(v))) * dx
         - p * div(v) * dx + q * r_c * dx
         + tau_m * inner(grad(v) * a + grad(q) / rho, r_m) * dx
         + rho * tau_c * r_c * div(v) * dx
         # Outlet: (mu grad(u) - p I) n = -P n (the "do-nothing" form, which
         # fully developed flow satisfies; the symmetric traction would
         # force zero tangential traction on the outlet section).
         + p_out * inner(n, v) * ds(OUTLET)
         - mu * inner(grad(u).T * n, v) * ds(OUTLET)
         # Pressure-driven inlet, the same condition with P_in. With a
         # velocity inlet these rows are Dirichlet rows and drop out.
         + p_inlet * inner(n, v) * ds(INLET)
         - mu * inner(grad(u).T * n, v) * ds(INLET)
         # backflow: removes the kinetic energy that inflow brings in
         - 0.5 * beta * rho * 0.5 * (un_adv - abs(un_adv)) * inner(u, v)
         * ds(OUTLET))
    J = derivative(F, up, TrialFunction(W))

    # Wall shear stress, projected onto P1 on the wall with the lumped facet
    # mass (M_wall). Pressure has no tangential part, so only the viscous
    # traction enters.
    # The viscosity of the solution itself, in both schemes.
    vw = TestFunction(V)
    traction = 2 * viscosity(u) * sym(grad(u)) * n
    # Sign: the shear force of the fluid on the wall (points downstream).
    wss = -(traction - dot(traction, n) * n)
    L_wss = inner(wss, vw) * ds(FSI)
    M_wall = inner(as_vector((1.0, 1.0, 1.0)), vw) * ds(FSI)
    # Area-weighted nodal normals of the wall (the boundary-flux WSS removes
    # the force's part along them).
    N_wall = inner(n, vw) * ds(FSI)

    # Functionals: flow rates [m^3/s] (positive into / out of the domain),
    # integrated inlet pressure [Pa m^2] and inlet area [m^2].
    x = SpatialCoordinate(mesh)
    Q_in = -un * ds(INLET)
    Q_out = un * ds(OUTLET)
    p_in = p * ds(INLET)
    area_in = (1.0 + 0 * x[0]) * ds(INLET)
    Q_in_data = -dot(g_in, n) * ds(INLET)  # flow rate the inlet data carries
    p_outlet = p * ds(OUTLET)
    area_out = (1.0 + 0 * x[0]) * ds(OUTLET)

    # Pressure-space approximation of the Schur complement
    # (schur_preconditioner.h):
    #   S^-1 ~ K_w^-1 + M_v^-1 + c_conv M^-1 D_w K_w^-1,
    # K_w the Laplacian weighted by 1/(rho bdf0) + c_pspg tau_M / rho
    # (reaction, and the PSPG block C), M_v the pressure mass weighted by
    # 1/(mu + c_lsic rho tau_C) (viscosity, and the grad-div term), D_w the
    # convection on the pressure space (PCD, Kay, Loghin and Wathen 2002),
    # M the plain pressure mass; masses lumped (row sums).
    inv_reaction = Constant(mesh)          # 1 / (rho bdf0) [m^3 s/kg], 0 if steady
    schur_weights = Constant(mesh, shape=(3,))  # c_pspg, c_lsic, c_conv [-]
    pt, qt = TrialFunction(Q), TestFunction(Q)
    w_r = inv_reaction + schur_weights[0] * tau_m / rho
    K_p = w_r * inner(grad(pt), grad(qt)) * dx
    m_p = qt / (mu + schur_weights[1] * rho * tau_c) * dx
    c_conv = schur_weights[2] * rho * w_r
    D_p = (c_conv * dot(a, grad(pt)) * qt * dx
           - c_conv * dot(a, n) * pt * qt * ds(INLET))
    m_lumped = qt * dx

    forms = [F, J, L_wss, M_wall, N_wall, Q_in, Q_out, p_in, area_in, p_outlet,
             area_out, Q_in_data, K_p, m_p, D_p, m_lumped]
    return dict(forms=forms, **extra, up=up, up_n=up_n, up_nm1=up_nm1, w=w, rho=rho, bdf=bdf,
                tau_dt=tau_dt, p_out=p_out, p_inlet=p_inlet, beta=beta, F=F, J=J,
                L_wss=L_wss, M_wall=M_wall, N_wall=N_wall, Q_in=Q_in, Q_out=Q_out,
                p_in=p_in, area_in=area_in, p_outlet=p_outlet,
                area_out=area_out, g_in=g_in, Q_in_data=Q_in_data, K_p=K_p,
                m_p=m_p, D_p=D_p, m_lumped=m_lumped,
                inv_reaction=inv_reaction, schur_weights=schur_weights)
