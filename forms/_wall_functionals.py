# Scalar quantities of the wall for tests, energy bookkeeping and QoIs:
# areas, mean radial displacement, enclosed lumen volume, kinetic energy
# (the strain energy is the law's: _wall_model.py, wall_forms); written
# once for every displacement degree (solid_functionals.py,
# solid_p2_functionals.py bind what wall_functionals() returns to the
# module-level names FFCx names the kernels after).
from types import SimpleNamespace

import ufl
from ufl import (Coefficient, Constant, FacetNormal, FunctionSpace, Mesh,
                 SpatialCoordinate, det, dot, inv, sqrt)
from _solid_law import deformation_gradient
from _tags import FSI
from _wall_model import quadrature_degree


def wall_functionals(degree):
    cell = ufl.tetrahedron
    domain = Mesh(ufl.VectorElement("Lagrange", cell, 1))
    V = FunctionSpace(domain, ufl.VectorElement("Lagrange", cell, degree))

    u = Coefficient(V)         # displacement [m]
    velocity = Coefficient(V)  # [m/s]
    rho_s = Constant(domain)   # density [kg/m^3]

    metadata = {"quadrature_degree": quadrature_degree(degree)}
    dx = ufl.dx(domain=domain, metadata=metadata)
    ds = ufl.ds(domain=domain, metadata=metadata)
    X = SpatialCoordinate(domain)
    N = FacetNormal(domain)
    F = deformation_gradient(u)
    J = det(F)
    x = X + u

    return SimpleNamespace(
        u=u, velocity=velocity, rho_s=rho_s,
        # Reference area of Γ_FSI and the integral of u . X/|X| over it
        # (mean radial displacement of a lumen centred at the origin = their
        # ratio).
        fsi_area=1.0 * ds(FSI),
        fsi_radial_displacement=dot(u, X) / sqrt(dot(X, X)) * ds(FSI),
        # Volume enclosed by the deformed Γ_FSI and planes through the
        # origin (x . n = 0 there): V = 1/3 \int x . n_lumen da,
        # n_lumen = -n_solid.
        lumen_volume=-1.0 / 3.0 * dot(x, J * inv(F).T * N) * ds(FSI),
        kinetic_energy=0.5 * rho_s * dot(velocity, velocity) * dx)
