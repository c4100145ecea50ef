# Fluid forms, Carreau-Yasuda viscosity
#   mu = mu_inf + (mu_0 - mu_inf) (1 + (lambda g)^a)^((n - 1)/a),
# g the regularised shear rate: see _fluid_common.py.
from _fluid_common import Constant, mesh, navier_stokes_forms, shear_rate

mu_0 = Constant(mesh)         # zero-shear viscosity [Pa s]
mu_inf = Constant(mesh)       # infinite-shear viscosity [Pa s]
cy_lambda = Constant(mesh)    # relaxation time [s]
cy_n = Constant(mesh)         # power-law index [-]
cy_a = Constant(mesh)         # Yasuda transition exponent [-]
shear_floor = Constant(mesh)  # shear-rate regularisation [1/s]


def carreau_yasuda(u):
    g = shear_rate(u, shear_floor)
    return mu_inf + (mu_0 - mu_inf) * (1 + (cy_lambda * g)**cy_a)**(
        (cy_n - 1) / cy_a)


globals().update(navier_stokes_forms(carreau_yasuda))
