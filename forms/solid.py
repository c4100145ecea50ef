# The arterial wall: finite-strain, nearly incompressible hyperelasticity in
# the total Lagrangian form (all integrals over the reference configuration),
# mixed P1 displacement / P1 pressure with residual-based pressure
# stabilisation, BDF1/BDF2 inertia, follower pressure and interface traction
# on Γ_FSI.
import numpy as np
import ufl
from ufl import (Coefficient, Constant, FacetNormal, FunctionSpace, Mesh,
                 CellDiameter, TestFunctions, TrialFunction, derivative, det,
                 dot, grad, inner, inv, sqrt)
from _solid_law import METADATA, first_piola, lame, volumetric_stress

FSI = 3  # tags::Facet::fsi

cell = ufl.tetrahedron
domain = Mesh(ufl.VectorElement("Lagrange", cell, 1))
P1v = ufl.VectorElement("Lagrange", cell, 1)
P1 = ufl.FiniteElement("Lagrange", cell, 1)
DG0 = ufl.FiniteElement("DG", cell, 0)
W = FunctionSpace(domain, ufl.MixedElement([P1v, P1]))
V = FunctionSpace(domain, P1v)
Q0 = FunctionSpace(domain, DG0)

w = Coefficient(W)  # current iterate (u, p / pressure_scale)
u, p_scaled = ufl.split(w)
# The pressure unknown is stored divided by `pressure_scale` (~ mu / h, set
# by the solver) and the mass equation is multiplied by it: all unknowns
# are then lengths and all residual rows forces, of comparable size. In SI
# the unscaled pressure rows are ~1e-16 and defeat pivot tolerances and
# residual norms.
pressure_scale = Constant(domain)
p = pressure_scale * p_scaled
v, q = TestFunctions(W)
dw = TrialFunction(W)

# Material: E per cell (DG0, so artery/aneurysm need no tagged dx), nu, rho.
E = Coefficient(Q0)
nu = Constant(domain)
rho_s = Constant(domain)
mu, kappa = lame(E, nu)

# Time discretisation. With v^{n+1} = (b0 u + b1 u_n + b2 u_nm1)/dt and
# a^{n+1} = (b0 v^{n+1} + b1 v_n + b2 v_nm1)/dt, BDF1 is (1, -1, 0) and BDF2
# (3/2, -2, 1/2). `inertia` is 0 for quasi-static solves, 1 otherwise.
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
traction = Coefficient(V)
load_factor = Constant(domain)

# Residual-based (VMS-type) pressure stabilisation: the subscale
# u' = tau R_momentum enters the mass equation as -tau grad_x q . R_momentum,
# tau = alpha h^2 / (2 mu) (h = reference cell diameter), the PSPG /
# Brezzi-Pitkaranta scaling for equal-order P1-P1. It vanishes for the
# exact solution up to div(dev sigma), which is zero in a P1 cell.
alpha = Constant(domain)

dx = ufl.dx(domain=domain, metadata=METADATA)
ds = ufl.ds(domain=domain, metadata=METADATA)

F = ufl.variable(ufl.Identity(3) + grad(u))
J = det(F)
Finv = inv(F)
N = FacetNormal(domain)
cof_N = J * Finv.T * N  # Nanson: n da = J F^-T N dA
P = first_piola(F, p, mu)

h = CellDiameter(domain)
tau = alpha * h**2 / (2 * mu)
# Cellwise momentum residual in the current configuration for P1: the
# isochoric stress is constant in a cell, so only grad_x p and inertia are
# left (grad_x = F^-T Grad).  rho = rho_s / J.
grad_x_p = Finv.T * grad(p)
grad_x_q = Finv.T * grad(q)
momentum_residual = grad_x_p - rho_s / J * acceleration

R_momentum = (inner(P, grad(v)) + rho_s * dot(acceleration, v)) * dx \
    + load_factor * pressure * dot(cof_N, v) * ds(FSI) \
    - load_factor * dot(traction, v) * sqrt(dot(cof_N, cof_N)) * ds(FSI)
# Mass: p = U'(J), divided by kappa so the nu -> 1/2 limit reads J = 1.
R_mass = pressure_scale * (
    (volumetric_stress(J, kappa) - p) / kappa * q
    - tau * J * dot(grad_x_q, momentum_residual)) * dx

residual = R_momentum + R_mass
jacobian = derivative(residual, w, dw)

# det F at the cell midpoint (constant for P1) to detect inversion.
detF = ufl.det(ufl.Identity(3) + grad(u))

forms = [residual, jacobian]
expressions = [(detF, np.array([[0.25, 0.25, 0.25]]))]
