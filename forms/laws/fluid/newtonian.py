# Newtonian blood: a constant dynamic viscosity. Its one constant is the
# [fluid] key `viscosity` itself (TABLE), as before laws were files.
from _laws import LawConstant

TITLE = "Newtonian: constant viscosity"
FORMULA = "mu = viscosity"
TABLE = "fluid"
CONSTANTS = [
    LawConstant("viscosity", "Pa s", "(0, inf)", "dynamic viscosity",
                default=0.00345),
]


def viscosity(u, c):
    return c["viscosity"]
