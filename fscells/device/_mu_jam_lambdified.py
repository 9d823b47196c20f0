"""The expressions of :func:`fscells.device.mu_jam.squeeze_derivation`, lambdified
(generated).

Do not edit: ``fscells.device.mu_jam.write_lambdified()`` regenerates this module from
the sympy derivation, and the test suite checks that it equals the derivation.
"""

__all__ = ["c_A", "det", "jamming", "slide", "coefficients"]

N_POLYNOMIALS = 12


def c_A(a, b, r, g, s, c, u, mu):
    x_0 = b*s
    x_1 = c*mu
    x_2 = b*x_1
    x_3 = -u*x_2 - x_0
    x_4 = g*s
    x_5 = g*x_1
    x_6 = mu**2*u
    x_7 = mu*r + u*x_5 + x_4*x_6 + x_4 - x_5
    x_8 = a*s
    x_9 = a*x_1
    x_10 = 1/(u*x_9 - x_0*x_6 + x_2 + x_3 + x_6*x_8 + x_8 - x_9)
    return [
        x_10*(x_3 + x_7),
        x_10*(a*c*mu*u + a*s - x_7),
        mu/(s*x_6 + s + u*x_1 - x_1),
    ]


def det(a, b, r, g, s, c, u, mu):
    x_0 = a*s
    x_1 = c*mu
    x_2 = mu**2
    return [
        a*c*mu - a*u*x_1 + b*c*mu*u + b*s*u*x_2 + b*s - b*x_1 - u*x_0*x_2 - x_0,
    ]


def jamming(a, b, r, g, s, c, u, mu):
    x_0 = c*mu
    x_1 = u*x_0
    x_2 = mu**2*s*u
    x_3 = 1/(s - x_0 + x_1 + x_2)
    x_4 = 2*r
    x_5 = -mu*x_3*x_4
    return [
        x_5,
        x_5,
        x_3*(x_1*x_4 + x_2*x_4),
    ]


def slide(a, b, r, g, s, c):
    return [
        -c*r/s,
    ]


def coefficients(a, b, r, g, s, c, u):
    x_0 = g*s
    x_1 = u*x_0
    x_2 = b*c
    x_3 = u*x_2
    x_4 = c*g
    x_5 = -r - u*x_4 + x_4
    x_6 = b*s
    x_7 = -x_0
    x_8 = a*s
    x_9 = -u*x_6 + u*x_8
    x_10 = a*c
    x_11 = u*x_10
    x_12 = -x_10 + x_11 + x_2 - x_3
    x_13 = -x_6 + x_8
    x_14 = s*u
    x_15 = c*u
    x_16 = -c + x_15
    x_17 = 2*r
    x_18 = -x_17
    return [
        x_1,
        -x_3 - x_5,
        -x_6 - x_7,
        x_9,
        x_12,
        x_13,
        -x_1,
        x_11 + x_5,
        x_7 + x_8,
        x_9,
        x_12,
        x_13,
        0,
        1,
        0,
        x_14,
        x_16,
        s,
        0,
        x_18,
        0,
        x_14,
        x_16,
        s,
        0,
        x_18,
        0,
        x_14,
        x_16,
        s,
        x_14*x_17,
        x_15*x_17,
        0,
        x_14,
        x_16,
        s,
    ]
