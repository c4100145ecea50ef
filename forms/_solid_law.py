# Shared UFL pieces of the arterial-wall model: kinematics and the
# Simo-Taylor volumetric part every wall law shares. The isochoric strain
# energy is the law file's (forms/laws/solid/<law>.py: moduli(c, nu) and
# isochoric_energy(F, c, nu)), written once so the residual and the strain
# energy cannot disagree about the physics.
import ufl


def lame(E, nu):
    """Shear and bulk moduli from Young's modulus and Poisson's ratio."""
    mu = E / (2 * (1 + nu))
    kappa = E / (3 * (1 - 2 * nu))
    return mu, kappa


def bulk_modulus(mu, nu):
    """kappa = 2 mu (1 + nu) / (3 (1 - 2 nu)) of an isotropic solid."""
    return 2 * mu * (1 + nu) / (3 * (1 - 2 * nu))


def deformation_gradient(u):
    """F = I + Grad u, a UFL variable so that the energies can be
    differentiated with respect to it (first_piola)."""
    return ufl.variable(ufl.Identity(len(u)) + ufl.grad(u))


def volumetric_energy(J, kappa):
    """Simo-Taylor U(J) = kappa/4 (J^2 - 1) - kappa/2 ln J, U'(1) = 0."""
    return kappa / 4 * (J**2 - 1) - kappa / 2 * ufl.ln(J)


def volumetric_stress(J, kappa):
    """p = U'(J) = kappa/2 (J - 1/J), the mean Cauchy stress."""
    return kappa / 2 * (J - 1 / J)


def first_piola(F, p, law, c, nu):
    """P = dW/dF + p J F^-T: isochoric part from the law's W, volumetric
    from the independent pressure field p of the mixed formulation."""
    J = ufl.det(F)
    return (ufl.diff(law.isochoric_energy(F, c, nu), F)
            + p * J * ufl.inv(F).T)
