# Scalar quantities of the wall for tests, energy bookkeeping and QoIs:
# areas, mean radial displacement, enclosed lumen volume, energies.
import ufl
from ufl import (Coefficient, Constant, FacetNormal, FunctionSpace, Mesh,
                 SpatialCoordinate, det, dot, grad, inv, sqrt)
from _solid_law import (METADATA, isochoric_energy, lame,
                        volumetric_energy)

FSI = 3  # tags::Facet::fsi

cell = ufl.tetrahedron
domain = Mesh(ufl.VectorElement("Lagrange", cell, 1))
V = FunctionSpace(domain, ufl.VectorElement("Lagrange", cell, 1))
Q0 = FunctionSpace(domain, ufl.FiniteElement("DG", cell, 0))

u = Coefficient(V)
velocity = Coefficient(V)
E = Coefficient(Q0)
nu = Constant(domain)
rho_s = Constant(domain)
mu, kappa = lame(E, nu)

dx = ufl.dx(domain=domain, metadata=METADATA)
ds = ufl.ds(domain=domain, metadata=METADATA)
X = SpatialCoordinate(domain)
N = FacetNormal(domain)
F = ufl.variable(ufl.Identity(3) + grad(u))
J = det(F)
x = X + u

# Reference area of Γ_FSI and the integral of u . X/|X| over it (mean radial
# displacement of a lumen centred at the origin = ratio of the two).
fsi_area = 1.0 * ds(FSI)
fsi_radial_displacement = dot(u, X) / sqrt(dot(X, X)) * ds(FSI)

# Volume enclosed by the deformed Γ_FSI and planes through the origin
# (x . n = 0 there): V = 1/3 \int x . n_lumen da, n_lumen = -n_solid.
lumen_volume = -1.0 / 3.0 * dot(x, J * inv(F).T * N) * ds(FSI)

strain_energy = (volumetric_energy(J, kappa) + isochoric_energy(F, mu)) * dx
kinetic_energy = 0.5 * rho_s * dot(velocity, velocity) * dx

forms = [fsi_area, fsi_radial_displacement, lumen_volume, strain_energy,
         kinetic_energy]
