# Test only (compiled in builds with tests): forms/laws/fluid/newtonian.py
# copied under another name, with its constant in its own table
# [fluid.newtonian_copy]. tests/test_fluid_law_plumbing.cpp selects it and
# expects Newtonian's numbers: adding a law needs no C++.
from _laws import LawConstant

TITLE = "test only: a copy of newtonian"
FORMULA = "mu = viscosity"
CONSTANTS = [
    LawConstant("viscosity", "Pa s", "(0, inf)", "dynamic viscosity",
                default=0.00345),
]


def viscosity(u, c):
    return c["viscosity"]
