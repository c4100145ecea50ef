# Shared UFL pieces of the arterial-wall model: kinematics and the
# Simo-Taylor / neo-Hookean strain energy, written once so the residual and
# the post-processing functionals cannot disagree about the physics.
import ufl


def lame(E, nu):
    """Shear and bulk moduli from Young's modulus and Poisson's ratio."""
    mu = E / (2 * (1 + nu))
    kappa = E / (3 * (1 - 2 * nu))
    return mu, kappa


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


def isochoric_energy(F, mu):
    """Neo-Hookean W(Cbar) = mu/2 (tr Cbar - 3), Cbar = J^(-2/3) C."""
    J = ufl.det(F)
    C = F.T * F
    return mu / 2 * (J ** (-2.0 / 3.0) * ufl.tr(C) - 3)


def first_piola(F, p, mu):
    """P = dW/dF + p J F^-T: isochoric part from W, volumetric from the
    independent pressure field p of the mixed formulation."""
    J = ufl.det(F)
    return ufl.diff(isochoric_energy(F, mu), F) + p * J * ufl.inv(F).T
