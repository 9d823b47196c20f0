"""mu_crit expressions lambdified from :func:`quasistatic.mu_crit.derive` (generated).

Do not edit: ``quasistatic.mu_crit.write_lambdified()`` regenerates this module from the
sympy derivation, and the test suite checks that it equals the derivation.
"""

__all__ = ["mu_crit", "roll_max_tan"]


def mu_crit(w, h):
    return w/h


def roll_max_tan(w, h, rho, mu):
    return (h**2*mu - h*w + mu*rho**2)/(-h*mu*w + rho**2 + w**2)
