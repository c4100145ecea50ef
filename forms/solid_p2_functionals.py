# Scalar quantities of the P2 wall (forms/_wall_functionals.py).
from _wall_functionals import wall_functionals

wall = wall_functionals(degree=2)

# FFCx names the kernels (form_<file>_<name>), coefficients and constants
# after these module-level names; the solver looks them up by them.
u, velocity, rho_s = wall.u, wall.velocity, wall.rho_s
fsi_area = wall.fsi_area
fsi_radial_displacement = wall.fsi_radial_displacement
lumen_volume = wall.lumen_volume
kinetic_energy = wall.kinetic_energy

forms = [fsi_area, fsi_radial_displacement, lumen_volume, kinetic_energy]
