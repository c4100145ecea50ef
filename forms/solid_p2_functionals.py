# Scalar quantities of the P2 wall (forms/_wall_functionals.py).
from _wall_functionals import wall_functionals

globals().update(wall_functionals(degree=2))
