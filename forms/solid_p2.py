# The arterial wall, P2 displacement / P1 pressure (Taylor-Hood, inf-sup
# stable, no stabilisation) on the same P1-geometry tetrahedra
# (forms/_wall_model.py), and the transfer of the P1 fluid's nodal forces
# to its P2 load.
from _wall_model import interface_load_forms, wall_forms

_wall = wall_forms(degree=2)
globals().update(_wall)
_load = interface_load_forms()
globals().update(_load)
forms = _wall["forms"] + [_load["interface_load"], _load["lumped_area"]]
