# Mooney-Rivlin wall: the neo-Hookean term plus one in the second
# invariant, on the Simo-Taylor volumetric part every wall law shares
# (forms/_solid_law.py); c2 = 0 is neo-Hookean with mu = 2 c1. Constants per
# wall region: [solid.mooney_rivlin] c1 = {artery = ..., aneurysm = ...}.
import ufl
from _laws import LawConstant
from _solid_law import bulk_modulus

TITLE = "Mooney-Rivlin: W = c1 (I1bar - 3) + c2 (I2bar - 3)"
FORMULA = ("W = c1 (I1bar - 3) + c2 (I2bar - 3), I1bar = J^(-2/3) tr C, "
           "I2bar = J^(-4/3) ((tr C)^2 - tr(C^2))/2; mu = 2 (c1 + c2), "
           "kappa = 2 mu (1 + nu) / (3 (1 - 2 nu))")
CONSTANTS = [
    LawConstant("c1", "Pa", "(0, inf)", "first-invariant coefficient"),
    LawConstant("c2", "Pa", "[0, inf)", "second-invariant coefficient"),
]


def moduli(c, nu):
    """Small-strain shear and bulk moduli (mu, kappa) [Pa]."""
    mu = 2 * (c["c1"] + c["c2"])
    return mu, bulk_modulus(mu, nu)


def isochoric_energy(F, c, nu):
    """W(Cbar) [Pa = J per m^3 of reference volume]."""
    J = ufl.det(F)
    C = F.T * F
    I1bar = J ** (-2.0 / 3.0) * ufl.tr(C)
    I2bar = J ** (-4.0 / 3.0) * (ufl.tr(C) ** 2 - ufl.tr(C * C)) / 2
    return c["c1"] * (I1bar - 3) + c["c2"] * (I2bar - 3)
