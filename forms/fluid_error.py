# Error functionals of the fluid verification tests: L2 velocity error
# against a P2 interpolant of the exact field, and the wall-shear-stress
# error on the wall against a constant exact vector.
from ufl import (Coefficient, Constant, FunctionSpace, Measure, Mesh,
                 VectorElement, inner, tetrahedron)

from _tags import FSI  # cpp/anxfsi/core/tags.h

mesh = Mesh(VectorElement("Lagrange", tetrahedron, 1))
V = FunctionSpace(mesh, VectorElement("Lagrange", tetrahedron, 1))
V2 = FunctionSpace(mesh, VectorElement("Lagrange", tetrahedron, 2))
md = {"quadrature_degree": 4}
dx = Measure("dx", domain=mesh, metadata=md)
ds = Measure("ds", domain=mesh, metadata=md)

u_h = Coefficient(V)        # discrete velocity
u_exact = Coefficient(V2)   # exact velocity, interpolated in P2
wss_h = Coefficient(V)      # recovered WSS
wss_exact = Constant(mesh, shape=(3,))

velocity_error = inner(u_h - u_exact, u_h - u_exact) * dx
velocity_norm = inner(u_exact, u_exact) * dx
wss_error = inner(wss_h - wss_exact, wss_h - wss_exact) * ds(FSI)
wss_norm = inner(wss_exact, wss_exact) * ds(FSI)

forms = [velocity_error, velocity_norm, wss_error, wss_norm]
