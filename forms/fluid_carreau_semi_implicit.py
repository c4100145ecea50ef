# Fluid forms, Carreau-Yasuda viscosity, semi-implicit scheme (viscosity,
# convection and stabilisation from the extrapolated velocity): see
# _fluid_common.py.
from _fluid_common import carreau_yasuda_law, navier_stokes_forms

carreau_yasuda, _constants = carreau_yasuda_law()
globals().update(_constants)
globals().update(navier_stokes_forms(carreau_yasuda, semi_implicit=True))
