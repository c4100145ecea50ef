# The arterial wall's weak form, written once for every displacement degree:
# finite-strain, nearly incompressible hyperelasticity in the total
# Lagrangian form (all integrals over the reference configuration), mixed
# displacement / P1 pressure, BDF1/BDF2 inertia, follower pressure and
# interface traction on Γ_FSI. solid.py (P1-P1, pressure-stabilised: the
# paper's method) and solid_p2.py (P2-P1 Taylor-Hood, inf-sup stable, no
# stabilisation) instantiate it.
import numpy as np
import ufl
from ufl import (CellDiameter, Coefficient, Constant, FacetNormal,
                 FunctionSpace, Mesh, TestFunction, TestFunctions,
                 TrialFunction, derivative, det, dot, grad, inner, inv, sqrt)
from _solid_law import first_piola, lame, volumetric_stress
from _tags import FSI


def quadrature_degree(degree):
    """Of the mass term and the surface terms. P1: F is cellwise constant,
    every integrand at most quadratic. P2: the mass term P2 x P2 is quartic;
    4 integrates it exactly."""
    return 2 if degree == 1 else 4


def stress_quadrature_degree(degree):
    """Of the stress and mass-conservation terms: 2k - 2 = 2 for P2 (grad u
    and grad v linear) integrates the linearised stiffness exactly and keeps
    the optimal order of the element (Ciarlet's quadrature condition); the
    11 points of degree 4 cost 2.75x the 4 of degree 2 in the kernel's most
    expensive part (the Piola stress)."""
    return 2


def wall_forms(degree):
    """The forms, spaces and coefficients of the wall, keyed by the names
    the C++ solver uses (FFCx names generated code after them)."""
    cell = ufl.tetrahedron
    domain = Mesh(ufl.VectorElement("Lagrange", cell, 1))
    Pu = ufl.VectorElement("Lagrange", cell, degree)
    P1v = ufl.VectorElement("Lagrange", cell, 1)
    P1 = ufl.FiniteElement("Lagrange", cell, 1)
    DG0 = ufl.FiniteElement("DG", cell, 0)
    W = FunctionSpace(domain, ufl.MixedElement([Pu, P1]))
    V = FunctionSpace(domain, Pu)
    # Vertex fields (the interface traction) are P1 at every degree: the
    # fluid they come from is P1.
    V1 = FunctionSpace(domain, P1v)
    Q0 = FunctionSpace(domain, DG0)
    metadata = {"quadrature_degree": quadrature_degree(degree)}
    dx = ufl.dx(domain=domain, metadata=metadata)
    ds = ufl.ds(domain=domain, metadata=metadata)
    dx_stress = ufl.dx(domain=domain,
                       metadata={"quadrature_degree": stress_quadrature_degree(degree)})

    w = Coefficient(W)  # current iterate (u, p / pressure_scale)
    u, p_scaled = ufl.split(w)
    # The pressure unknown is stored divided by `pressure_scale` (~ mu / h,
    # set by the solver) and the mass equation is multiplied by it: all
    # unknowns are then lengths and all residual rows forces, of comparable
    # size. In SI the unscaled pressure rows are ~1e-16 and defeat pivot
    # tolerances and residual norms.
    pressure_scale = Constant(domain)
    p = pressure_scale * p_scaled
    v, q = TestFunctions(W)
    dw = TrialFunction(W)

    # Material: E per cell (DG0, so artery/aneurysm need no tagged dx).
    E = Coefficient(Q0)
    nu = Constant(domain)
    rho_s = Constant(domain)
    mu, kappa = lame(E, nu)

    # Time discretisation. With v^{n+1} = (b0 u + b1 u_n + b2 u_nm1)/dt and
    # a^{n+1} = (b0 v^{n+1} + b1 v_n + b2 v_nm1)/dt, BDF1 is (1, -1, 0) and
    # BDF2 (3/2, -2, 1/2). `inertia` is 0 for quasi-static solves.
    u_n = Coefficient(V)
    u_nm1 = Coefficient(V)
    v_n = Coefficient(V)
    v_nm1 = Coefficient(V)
    b0, b1, b2 = Constant(domain), Constant(domain), Constant(domain)
    dt = Constant(domain)
    inertia = Constant(domain)
    velocity = (b0 * u + b1 * u_n + b2 * u_nm1) / dt
    acceleration = inertia * (b0 * velocity + b1 * v_n + b2 * v_nm1) / dt

    # Loads on Γ_FSI, scaled by `load_factor` (quasi-static ramps):
    # follower pressure (Pa, pushes the wall away from the lumen) and an
    # interface traction (N/m^2 per *current* area, as the fluid computes
    # sigma_f n on the deformed interface).
    pressure = Constant(domain)
    traction = Coefficient(V1)
    load_factor = Constant(domain)

    F = ufl.variable(ufl.Identity(3) + grad(u))
    J = det(F)
    Finv = inv(F)
    N = FacetNormal(domain)
    cof_N = J * Finv.T * N  # Nanson: n da = J F^-T N dA
    P = first_piola(F, p, mu)

    R_momentum = inner(P, grad(v)) * dx_stress + rho_s * dot(acceleration, v) * dx \
        + load_factor * pressure * dot(cof_N, v) * ds(FSI) \
        - load_factor * dot(traction, v) * sqrt(dot(cof_N, cof_N)) * ds(FSI)
    # Mass: p = U'(J), divided by kappa so the nu -> 1/2 limit reads J = 1.
    mass = (volumetric_stress(J, kappa) - p) / kappa * q
    names = {}
    if degree == 1:
        # Residual-based (VMS-type) pressure stabilisation: the subscale
        # u' = tau R_momentum enters the mass equation as
        # -tau grad_x q . R_momentum, tau = alpha h^2 / (2 mu) (h =
        # reference cell diameter), the PSPG / Brezzi-Pitkaranta scaling
        # for equal-order P1-P1. In a P1 cell div(dev sigma) = 0, so only
        # grad_x p and inertia are left of the residual (grad_x = F^-T
        # Grad, rho = rho_s / J).
        alpha = Constant(domain)
        h = CellDiameter(domain)
        tau = alpha * h**2 / (2 * mu)
        momentum_residual = Finv.T * grad(p) - rho_s / J * acceleration
        mass = mass - tau * J * dot(Finv.T * grad(q), momentum_residual)
        names["alpha"] = alpha
    R_mass = pressure_scale * mass * dx_stress

    residual = R_momentum + R_mass
    jacobian = derivative(residual, w, dw)

    # det F at points of the reference cell to detect inversion: the
    # midpoint (constant for P1); for P2 (det F cubic) also the vertices
    # and edge midpoints.
    points = [[0.25, 0.25, 0.25]]
    if degree > 1:
        points += [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1],
                   [0.5, 0, 0], [0, 0.5, 0], [0, 0, 0.5],
                   [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]]
    detF = ufl.det(ufl.Identity(3) + grad(u))

    names.update(dict(
        domain=domain, W=W, V=V, V1=V1, Q0=Q0, w=w, dw=dw, E=E, nu=nu,
        rho_s=rho_s, u_n=u_n, u_nm1=u_nm1, v_n=v_n, v_nm1=v_nm1, b0=b0, b1=b1,
        b2=b2, dt=dt, inertia=inertia, pressure=pressure, traction=traction,
        load_factor=load_factor, pressure_scale=pressure_scale,
        residual=residual, jacobian=jacobian, detF=detF,
        forms=[residual, jacobian],
        expressions=[(detF, np.array(points, dtype=np.float64))]))
    return names


def interface_load_forms():
    """Transfer of nodal forces at the vertices of Γ_FSI (the P1 fluid's
    consistent forces) to a P2 wall: the lumped P1 area m_i = int phi_i dA
    turns a nodal force f_i into a traction t_i = f_i / m_i per reference
    area, and the P2 load is b_j = int t_h . psi_j dA. Since the psi_j sum
    to one, sum_j b_j = int t_h dA = sum_i t_i m_i = sum_i f_i: the total
    force is conserved exactly."""
    cell = ufl.tetrahedron
    domain = Mesh(ufl.VectorElement("Lagrange", cell, 1))
    V = FunctionSpace(domain, ufl.VectorElement("Lagrange", cell, 2))
    V1 = FunctionSpace(domain, ufl.VectorElement("Lagrange", cell, 1))
    ds = ufl.ds(domain=domain, metadata={"quadrature_degree": 3})
    vertex_traction = Coefficient(V1)
    v = TestFunction(V)
    v1 = TestFunction(V1)
    interface_load = dot(vertex_traction, v) * ds(FSI)
    lumped_area = (v1[0] + v1[1] + v1[2]) * ds(FSI)
    return dict(vertex_traction=vertex_traction, interface_load=interface_load,
                lumped_area=lumped_area)
