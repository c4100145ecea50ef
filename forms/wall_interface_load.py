# The transfer of the P1 fluid's nodal forces to the load of a P2 wall
# (_wall_model.py, interface_load_forms); the wall's own forms are
# generated per law and element (forms/laws/generate_laws.py).
from _wall_model import interface_load_forms

load = interface_load_forms()

# FFCx names the kernels (form_wall_interface_load_<name>) and coefficients
# after these module-level names; cpp/anxfsi/solid/interface_load.cpp
# looks them up by them.
vertex_traction = load.vertex_traction
interface_load, lumped_area = load.interface_load, load.lumped_area

forms = [interface_load, lumped_area]
