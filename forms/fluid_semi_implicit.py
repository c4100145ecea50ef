# Fluid forms, Newtonian viscosity (constant mu), semi-implicit scheme
# (convection and stabilisation from the extrapolated velocity): see
# _fluid_common.py.
from _fluid_common import Constant, mesh, navier_stokes_forms

mu = Constant(mesh)  # dynamic viscosity [Pa s]

globals().update(navier_stokes_forms(lambda u: mu, semi_implicit=True))
