# Ostwald-de Waele power-law blood: shear thinning for n < 1 without
# plateaus (blood: K ~ 0.017 Pa s^n, n ~ 0.708, Johnston et al. 2004).
from _fluid_common import shear_rate
from _laws import LawConstant

TITLE = "power law: mu = K g^(n - 1)"
FORMULA = "mu = K g^(n - 1), g = sqrt(2 D:D + shear_rate_floor^2)"
CONSTANTS = [
    LawConstant("K", "Pa s^n", "(0, inf)", "consistency"),
    LawConstant("n", "-", "(0, 2]", "flow behaviour index (1: Newtonian)"),
    LawConstant("shear_rate_floor", "1/s", "(0, inf)",
                "shear-rate regularisation at rest", default=1e-3,
                fixed=True),
]


def viscosity(u, c):
    g = shear_rate(u, c["shear_rate_floor"])
    return c["K"] * g**(c["n"] - 1)
