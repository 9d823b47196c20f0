r"""The jamming example of the FS-cell paper (Fig. 4, eq. (41)-(44)), built from the model.

A block of width :math:`\beta` and height :math:`\alpha` rests on a fixed palm (the line
:math:`y = 0`); a stick finger with its revolute joint at the origin (at the palm's height) touches
the block's upper-left corner :math:`(x, \alpha)` with its side and turns clockwise under position
control, pushing the block to the right::

        y
        ^     finger (angle theta = atan2(alpha, x), turning clockwise)
        |    /
        |   /  gamma = sqrt(x^2 + alpha^2)
        |  *-----------+    <- contact 3 ("finger"): the corner (x, alpha) on the finger's side
        | /|           |
        |/ |   block   |  alpha
   -----o--*-----------*--------> x     palm: y = 0 (fixed)
        0  x         x + beta
           ^ contact 1 ("palm-left")  ^ contact 2 ("palm-right")

All three contacts slide with the same :math:`\mu`; gravity :math:`mg` acts along -y at the
block's centre :math:`(x + \beta/2, \alpha/2)`; :math:`g_{man} = 0`. The finger's planned
velocity is :math:`\dot\theta = -1` (clockwise), and the sliding directions are computed from it
through eq. (4) (:func:`fscells.kinematics.sliding_directions`), not typed in. The finger length
(:math:`\gamma + \beta`) does not enter the mechanics.

>>> s = block_finger_system()
>>> s.contact_names
('palm-left', 'palm-right', 'finger')
>>> s.W_n[:, 2].round(6).tolist()        # (sin th, -cos th, -gamma) at x = 0.5
[0.894427, -0.447214, -1.118034]
"""

from __future__ import annotations

import math

from quasistatic.errors import InputError
from quasistatic.part import Part

from .planar import LinkEdgeContact, RevoluteChain, SurfaceContact, planar_system
from .system import ContactSystem, Joint

__all__ = ["block_finger_system", "BLOCK_FINGER_DEFAULTS", "FINGER_SPEED"]

#: The example's parameters and their defaults (the paper's values, mg = 1).
BLOCK_FINGER_DEFAULTS = {"x": 0.5, "mu": 0.5, "alpha": 1.0, "beta": 2.0, "mg": 1.0}

#: Planned finger velocity (rad per unit time; negative = clockwise). Only its sign matters.
FINGER_SPEED = -1.0


def _number(name: str, value: float, positive: bool = True) -> float:
    if isinstance(value, bool):
        raise InputError(name, value, "a number")
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(name, value, "a number") from None
    if not math.isfinite(v) or (v <= 0 if positive else v < 0):
        raise InputError(name, value, "a finite number > 0" if positive else "a number >= 0")
    return v


def block_finger_system(
    x: float = 0.5,
    mu: float = 0.5,
    alpha: float = 1.0,
    beta: float = 2.0,
    mg: float = 1.0,
) -> ContactSystem:
    r"""The block-finger system of Fig. 4 at the block position ``x`` (its left edge).

    Arguments: ``x > 0`` (the block's left edge right of the finger joint; at :math:`x \le 0` the
    block would overlap the joint), ``mu >= 0`` at all three contacts, block height ``alpha > 0``
    (the finger touches the corner at that height), width ``beta > 0``, weight ``mg > 0``.
    Contacts in order: palm under the left corner, palm under the right corner, finger.
    """
    x = _number("x", x)
    mu = _number("mu", mu, positive=False)
    alpha = _number("alpha", alpha)
    beta = _number("beta", beta)
    mg = _number("mg", mg)
    block = Part.create(
        [(x, 0.0), (x + beta, 0.0), (x + beta, alpha), (x, alpha)],
        cg=(x + beta / 2.0, alpha / 2.0),
        name="block",
    )
    gamma = math.hypot(x, alpha)
    finger = RevoluteChain(("finger",), (0.0, 0.0), (math.atan2(alpha, x),), (gamma + beta,))
    palm = ((0.0, 0.0), (0.0, 1.0))
    contacts = [
        SurfaceContact("palm-left", 0, palm[0], palm[1], mu),
        SurfaceContact("palm-right", 1, palm[0], palm[1], mu),
        LinkEdgeContact("finger", 0, 0, 3, mu),
    ]
    joints = [Joint("finger", "position", velocity=FINGER_SPEED)]
    return planar_system(block, mg, [finger], contacts, joints)
