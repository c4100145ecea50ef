# Fluid forms, P2-P1 Taylor-Hood, Carreau-Yasuda viscosity, semi-implicit
# scheme: the twin of fluid_carreau_semi_implicit.py with velocity_degree=2 (SUPG and
# grad-div, no PSPG; _fluid_common.discretisation).
from _fluid_common import carreau_yasuda_law, navier_stokes_forms

carreau_yasuda = carreau_yasuda_law()
mu_0, mu_inf = carreau_yasuda.mu_0, carreau_yasuda.mu_inf
cy_lambda, cy_n, cy_a = (carreau_yasuda.cy_lambda, carreau_yasuda.cy_n,
                         carreau_yasuda.cy_a)
shear_floor = carreau_yasuda.shear_floor
fluid = navier_stokes_forms(viscosity=carreau_yasuda, semi_implicit=True,
                            velocity_degree=2)

# Module-level names are the interface to the solver: FFCx names the
# generated kernels (form_<file>_F, ...), coefficients and constants after
# them, and cpp/anxfsi/fluid/navier_stokes.cpp looks them up by these names.
up, up_n, up_nm1 = fluid.up, fluid.up_n, fluid.up_nm1
w, g_in = fluid.w, fluid.g_in
rho, bdf, tau_dt, beta = fluid.rho, fluid.bdf, fluid.tau_dt, fluid.beta
p_out, p_inlet = fluid.p_out, fluid.p_inlet
extrap = fluid.extrap  # extrapolation weights u* = extrap . (u_n, u_nm1)
inv_reaction, schur_weights = fluid.inv_reaction, fluid.schur_weights

F, J = fluid.F, fluid.J
L_wss, M_wall, N_wall = fluid.L_wss, fluid.M_wall, fluid.N_wall
Q_in, Q_out, Q_in_data = fluid.Q_in, fluid.Q_out, fluid.Q_in_data
p_in, area_in = fluid.p_in, fluid.area_in
p_outlet, area_out = fluid.p_outlet, fluid.area_out
outlet_normal = fluid.outlet_normal
K_p, m_p, D_p, m_lumped = fluid.K_p, fluid.m_p, fluid.D_p, fluid.m_lumped
forms = fluid.forms
