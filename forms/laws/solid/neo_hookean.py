# Neo-Hookean wall, the benchmark's (spec section 3), on the Simo-Taylor
# volumetric part every wall law shares (forms/_solid_law.py). Its one
# constant is [solid.youngs_modulus] itself (TABLE = "solid"), as before
# laws were files; poisson_ratio is the shared [solid] key.
import ufl
from _laws import LawConstant
from _solid_law import lame

TITLE = "neo-Hookean: W = mu/2 (I1bar - 3), mu and kappa from E and nu"
FORMULA = ("W = mu/2 (I1bar - 3), I1bar = J^(-2/3) tr C, "
           "mu = E / (2 (1 + nu)), kappa = E / (3 (1 - 2 nu))")
TABLE = "solid"
CONSTANTS = [
    LawConstant("youngs_modulus", "Pa", "(0, inf)",
                "Young's modulus (small strain)",
                default={"artery": 6.9e6, "aneurysm": 0.69e6}),
]


def moduli(c, nu):
    """Small-strain shear and bulk moduli (mu, kappa) [Pa]."""
    return lame(c["youngs_modulus"], nu)


def isochoric_energy(F, c, nu):
    """W(Cbar) [Pa = J per m^3 of reference volume]."""
    mu, _ = moduli(c, nu)
    return mu / 2 * (ufl.det(F) ** (-2.0 / 3.0) * ufl.tr(F.T * F) - 3)
