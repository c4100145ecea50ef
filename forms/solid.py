# The arterial wall, P1 displacement / P1 pressure with residual-based
# pressure stabilisation: the paper's method. The weak form and its terms:
# _wall_model.py; the material law: _solid_law.py.
from _wall_model import wall_forms

wall = wall_forms(degree=1)

# Module-level names are the interface to the solver: FFCx names the
# generated kernels (form_<file>_residual, ...), coefficients and constants
# after them, and cpp/anxfsi/solid/hyperelasticity.cpp looks them up by
# these names.
w, dw, pressure_scale = wall.w, wall.dw, wall.pressure_scale
E, nu, rho_s = wall.E, wall.nu, wall.rho_s
u_n, u_nm1, v_n, v_nm1 = wall.u_n, wall.u_nm1, wall.v_n, wall.v_nm1
b0, b1, b2, dt, inertia = wall.b0, wall.b1, wall.b2, wall.dt, wall.inertia
pressure, traction = wall.pressure, wall.traction
load_factor = wall.load_factor
alpha = wall.alpha  # pressure stabilisation
residual, jacobian = wall.residual, wall.jacobian
detF = wall.detF  # inversion check

forms = [residual, jacobian]
expressions = [(detF, wall.detF_points)]
