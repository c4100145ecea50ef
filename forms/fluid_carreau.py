# Fluid forms, Carreau-Yasuda viscosity (carreau_yasuda_law), Newton: see
# _fluid_common.py.
from _fluid_common import carreau_yasuda_law, navier_stokes_forms

carreau_yasuda, _constants = carreau_yasuda_law()
globals().update(_constants)
globals().update(navier_stokes_forms(carreau_yasuda))
