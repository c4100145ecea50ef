# The arterial wall, P1 displacement / P1 pressure with residual-based
# pressure stabilisation: the paper's method (forms/_wall_model.py).
from _wall_model import wall_forms

globals().update(wall_forms(degree=1))
