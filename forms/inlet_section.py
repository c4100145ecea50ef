# The shape of a fully developed (Poiseuille) inflow on an inlet section of
# any form: -Δ_Γ φ = 1 on the inlet facets, φ = 0 on their rim (the Dirichlet
# rows are set by the C++ side, cpp/anxfsi/fluid/section_poisson.cpp). The
# section is a facet group of the fluid mesh, so the surface Laplacian is
# the tangential part of the volume gradient: the trace of a tetrahedron's
# Lagrange function on a facet is the facet's own Lagrange function, whose
# surface gradient this is. One pair of forms per velocity degree (1, 2),
# so the shape lives in the velocity's own nodes.
import ufl
from ufl import (FacetNormal, FiniteElement, FunctionSpace, Measure, Mesh,
                 TestFunction, TrialFunction, VectorElement, dot, grad, inner)

from _tags import INLET  # cpp/anxfsi/core/tags.h

cell = ufl.tetrahedron
mesh = Mesh(VectorElement("Lagrange", cell, 1))
n = FacetNormal(mesh)


def surface_grad(w):
    return grad(w) - dot(grad(w), n) * n


def section_forms(degree):
    """Stiffness and load of the section Poisson problem in P`degree`."""
    S = FunctionSpace(mesh, FiniteElement("Lagrange", cell, degree))
    phi, v = TrialFunction(S), TestFunction(S)
    # Exact on flat facets: (p-1)-degree gradients squared, p-degree load.
    ds_a = Measure("ds", domain=mesh,
                   metadata={"quadrature_degree": 2 * (degree - 1)})
    ds_L = Measure("ds", domain=mesh, metadata={"quadrature_degree": degree})
    a = inner(surface_grad(phi), surface_grad(v)) * ds_a(INLET)
    L = v * ds_L(INLET)
    return a, L


a1, L1 = section_forms(1)
a2, L2 = section_forms(2)
forms = [a1, L1, a2, L2]
