# Casson blood with Papanastasiou's regularisation (yield stress without a
# singular viscosity at rest): tau = tau_y + mu_c g beyond the yield stress
# in the sqrt form sqrt(tau) = sqrt(tau_y) + sqrt(mu_c g). Blood values:
# tau_y ~ 0.004-0.005 Pa, mu_c ~ 0.0035 Pa s (e.g. Merrill 1969).
from ufl import exp, sqrt

from _fluid_common import shear_rate
from _laws import LawConstant

TITLE = "Casson: yield stress tau_y, high-shear viscosity mu_c"
FORMULA = ("mu = (sqrt(mu_c) + sqrt(tau_y / g) (1 - exp(-sqrt(m g))))^2, "
           "g = sqrt(2 D:D + shear_rate_floor^2)")
CONSTANTS = [
    LawConstant("tau_y", "Pa", "[0, inf)", "yield stress"),
    LawConstant("mu_c", "Pa s", "(0, inf)", "Casson (high-shear) viscosity"),
    LawConstant("m", "s", "(0, inf)",
                "Papanastasiou regularisation time: mu(0) = (sqrt(mu_c) + "
                "sqrt(tau_y m))^2", default=100.0),
    LawConstant("shear_rate_floor", "1/s", "(0, inf)",
                "shear-rate regularisation at rest", default=1e-3,
                fixed=True),
]


def viscosity(u, c):
    g = shear_rate(u, c["shear_rate_floor"])
    return (sqrt(c["mu_c"])
            + sqrt(c["tau_y"] / g) * (1 - exp(-sqrt(c["m"] * g))))**2
