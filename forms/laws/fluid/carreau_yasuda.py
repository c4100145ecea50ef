# Carreau-Yasuda blood, the benchmark's (spec section 3): shear thinning
# from mu_0 at rest to mu_inf at high shear.
from _fluid_common import shear_rate
from _laws import LawConstant

TITLE = "Carreau-Yasuda: shear thinning between mu_0 and mu_inf"
FORMULA = ("mu = mu_inf + (mu_0 - mu_inf) (1 + (lambda g)^a)^((n - 1)/a), "
           "g = sqrt(2 D:D + shear_rate_floor^2)")
CONSTANTS = [
    LawConstant("mu_0", "Pa s", "(0, inf)", "zero-shear viscosity",
                default=0.056),
    LawConstant("mu_inf", "Pa s", "(0, mu_0]", "infinite-shear viscosity",
                default=0.00345),
    LawConstant("lambda", "s", "(0, inf)", "relaxation time", default=1.902),
    LawConstant("n", "-", "(0, inf)", "power-law index", default=0.22),
    LawConstant("a", "-", "(0, inf)", "Yasuda transition exponent",
                default=1.25),
    # Far below physiological rates; keeps mu differentiable at rest.
    LawConstant("shear_rate_floor", "1/s", "(0, inf)",
                "shear-rate regularisation at rest", default=1e-3,
                fixed=True),
]


def viscosity(u, c):
    g = shear_rate(u, c["shear_rate_floor"])
    return c["mu_inf"] + (c["mu_0"] - c["mu_inf"]) * (
        1 + (c["lambda"] * g)**c["a"])**((c["n"] - 1) / c["a"])
