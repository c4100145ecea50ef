# The arterial wall, P2 displacement / P1 pressure (Taylor-Hood, inf-sup
# stable, no stabilisation) on the same P1-geometry tetrahedra, and the
# transfer of the P1 fluid's nodal forces to its P2 load. The weak form and
# its terms: _wall_model.py; the material law: _solid_law.py.
from _wall_model import interface_load_forms, wall_forms

wall = wall_forms(degree=2)
load = interface_load_forms()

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
residual, jacobian = wall.residual, wall.jacobian
detF = wall.detF  # inversion check
vertex_traction = load.vertex_traction
interface_load, lumped_area = load.interface_load, load.lumped_area

forms = [residual, jacobian, interface_load, lumped_area]
expressions = [(detF, wall.detF_points)]
