r"""Critical friction coefficient mu_crit of an edge resting on a tilting palm (Ch. 4).

Pages 51-52 of the thesis (the derivation) are missing; this is a re-derivation from the
friction-cone / center-of-rotation conditions of Sec. 4.1-4.2, done symbolically with sympy in
:func:`derive` (see ``notes/mu-crit.md``).

Set-up (palm frame, CG at the origin, unit weight)
--------------------------------------------------
The edge rests on the palm; the palm is tilted by :math:`\tau = |\beta| > 0` towards the
*downhill* (critical) vertex :math:`D = (-w, -h)`, the other vertex is :math:`U = (w_u, -h)`;
:math:`h > 0` is the CG's height over the edge, :math:`w, w_u > 0` the tangential distances of the
CG's foot to the vertices (a stable edge). Palm normal :math:`n = (0, 1)`, tangent
:math:`t = (1, 0)`; gravity :math:`g = (-\sin\tau, -\cos\tau)`::

                 CG (0, 0)
                  |\
                h |  \            downhill <--      (palm tilted by tau)
                  |    \
      D (-w, -h) =+======+========+ U (w_u, -h) ===== palm
                   <- w ->

Rolling about D (motion ``fb`` / ``bf``, the part tips towards downhill): twist
:math:`\omega(-h, w, \rho)` about D, contact force :math:`f` at D in its friction cone:

.. math::

    \omega\,(\rho^2 + h^2 + w^2) = h \sin\tau - w\cos\tau,\qquad
    f = (\sin\tau - \omega h,\; \cos\tau + \omega w),\qquad |f_x| \le \mu f_y .

It starts (:math:`\omega = 0^+`) at :math:`\tan\tau_{roll} = w / h` and needs
:math:`\mu \ge w/h` there. Sliding downhill (``ll`` / ``rr``): both contacts on the uphill friction
edges :math:`n + \mu t`; the translation speed is :math:`\sin\tau - \mu\cos\tau` and the load on
the uphill vertex :math:`c_U \propto w - \mu h`; it starts at :math:`\tan\tau_{slide} = \mu` and
is possible only for :math:`\mu \le w / h`. The onsets coincide (:math:`\tau_{slide} =
\tau_{roll}`) at

.. math::

    \mu_{crit} = \frac{w}{h},

and the two other conditions (the uphill load vanishing, the roll's friction need at its onset)
give the same value. Below :math:`\mu_{crit}` the part slides before it can roll; above, it rolls
first (tilting from horizontal). The formula does not depend on rho or on :math:`w_u`.

Palms: on the ``"left"`` palm the next motion is a clockwise tilt and the downhill vertex is the
edge's second vertex (:math:`w = \ell - s`, with :math:`s` the CG's foot measured from the first
vertex and :math:`\ell` the edge length); on the ``"right"`` palm (ccw tilt) it is the first vertex
(:math:`w = s`).

"Critical" behavior: :math:`|\mu - \mu_{crit}| \le` :data:`MU_CRIT_TOL` :math:`\cdot\max(1,
\mu_{crit})`. Exactly at :math:`\mu_{crit}` the roll window :math:`(\tau_{roll}, \tau_{max}]` is
empty (no roll is feasible) but sliding loads only the downhill vertex: both outcomes are one
round-off away.

>>> from quasistatic.part import builtin_part
>>> t = mu_crit_table(builtin_part("rectangle-3x2"), mus=("0.2", "0.9"))
>>> [(e.edge, round(e.mu_crit_right, 2), e.behavior["0.9"]["right"]) for e in t.edges][:2]
[(0, 1.5, 'slide'), (1, 0.67, 'roll')]
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, overload

import numpy as np

from .errors import InputError
from .part import Part, require_part

__all__ = [
    "MU_CRIT_TOL",
    "PALMS",
    "MuCritDerivation",
    "EdgeMuCrit",
    "MuCritTable",
    "derive",
    "mu_crit_function",
    "roll_window_function",
    "lambdified_source",
    "write_lambdified",
    "mu_crit",
    "mu_crit_arrays",
    "frictionally_unstable",
    "behavior",
    "mu_crit_table",
    "downhill_vertex",
]

#: Relative band around mu_crit reported as "critical": mu_crit is a ratio of two lengths computed
#: from the vertices with ~1e-15 relative round-off, and the part model treats 1e-9 of its size as
#: geometry-free round-off (GEOMETRY_TOL), so friction coefficients closer than this to mu_crit
#: cannot be told apart from it.
MU_CRIT_TOL = 1e-9

PALMS = ("left", "right")


# ============================================================================ symbolic derivation
@dataclass(frozen=True)
class MuCritDerivation:
    """The sympy objects of the derivation (module docstring); symbols w, h, rho, mu, tau."""

    symbols: dict[str, Any]
    roll_rate: Any  # omega(tau) of the roll about the downhill vertex
    roll_force: Any  # (f_x, f_y) at the downhill vertex while rolling
    roll_onset_tan: Any  # tan(tau) where omega = 0
    roll_onset_friction: Any  # |f_x| / f_y at the roll's onset
    roll_max_tan: Any  # largest tan(tau) where rolling is feasible for a given mu
    slide_speed: Any  # translation speed of the downhill slide
    slide_loads: Any  # (c_D, c_U) normal loads while sliding
    slide_onset_tan: Any  # tan(tau) where the slide speed is zero
    slide_limit_mu: Any  # largest mu with c_U >= 0
    mu_crit: Any  # the mu where the two onsets coincide


def _solve_linear(sp, eqs, unknowns):
    """Solve a linear system exactly (sympy's ``linsolve``) as a {symbol: expression} dict."""
    (solution,) = sp.linsolve(eqs, unknowns)
    return dict(zip(unknowns, (sp.cancel(e) for e in solution), strict=True))


def _linear_root(sp, expr, x):
    """The root of ``numerator(expr) = 0``, which must be of degree 1 in ``x``."""
    poly = sp.Poly(sp.numer(sp.cancel(expr)), x)
    assert poly.degree() == 1, poly
    c1, c0 = poly.all_coeffs()
    return sp.cancel(-c0 / c1)


@functools.lru_cache(maxsize=1)
def derive() -> MuCritDerivation:
    """Derive mu_crit with sympy from the roll and slide conditions (module docstring).

    The trigonometric functions of the tilt enter only the applied force, so the linear systems
    are solved with S = sin(tau), C = cos(tau) as plain symbols (rational-function arithmetic,
    fast), onsets are found with S = T C, T = tan(tau); sin/cos are put back for display.
    """
    import sympy as sp

    w, wu, h, rho, mu, tau = sp.symbols("w w_u h rho mu tau", positive=True)
    omega, fx, fy, v, cd, cu, T = sp.symbols("omega f_x f_y v c_D c_U T", real=True)
    S, C = sp.symbols("S C", positive=True)  # sin(tau), cos(tau) for 0 < tau < pi/2
    g = sp.Matrix([-S, -C, 0])
    trig = {S: sp.sin(tau), C: sp.cos(tau)}

    def wrench(px, py, f1, f2):  # configuration-space wrench about the CG, rho units
        return sp.Matrix([f1, f2, (px * f2 - py * f1) / rho])

    def in_tan(expr):  # sin(tau) = T cos(tau)
        return sp.cancel(expr.subs(S, T * C))

    # --- roll about D = (-w, -h), counterclockwise in this frame (towards downhill)
    twist_roll = omega * sp.Matrix([-h, w, rho])  # omega * z x (CG - D), third = rho * omega
    sol = _solve_linear(sp, list(twist_roll - g - wrench(-w, -h, fx, fy)), [omega, fx, fy])
    onset_tan = _linear_root(sp, in_tan(sol[omega]), T)
    onset_friction = sp.cancel(in_tan(sol[fx] / sol[fy]).subs(T, onset_tan))
    # friction need while rolling: f_x <= mu f_y; its boundary in terms of T = tan(tau)
    roll_max = _linear_root(sp, in_tan(sol[fx] - mu * sol[fy]), T)
    roll_rate = sol[omega].subs(trig)
    roll_force = (sol[fx].subs(trig), sol[fy].subs(trig))

    # --- slide downhill: both contacts on the friction edge n + mu t, twist (-v, 0, 0)
    e_plus = (mu, 1)
    contact = cd * wrench(-w, -h, *e_plus) + cu * wrench(wu, -h, *e_plus)
    sol = _solve_linear(sp, list(sp.Matrix([-v, 0, 0]) - g - contact), [v, cd, cu])
    slide_onset_tan = _linear_root(sp, in_tan(sol[v]), T)
    slide_limit = _linear_root(sp, sol[cu], mu)
    slide_speed = sol[v].subs(trig)
    slide_loads = (sol[cd].subs(trig), sol[cu].subs(trig))

    # --- mu_crit: the friction coefficient at which the two onsets coincide
    crit = _linear_root(sp, slide_onset_tan - onset_tan, mu)
    # the three characterizations agree (checked at derivation time)
    assert sp.cancel(crit - slide_limit) == 0
    assert sp.cancel(crit - onset_friction) == 0
    return MuCritDerivation(
        {"w": w, "w_u": wu, "h": h, "rho": rho, "mu": mu, "tau": tau, "T": T},
        roll_rate, roll_force, onset_tan, onset_friction, roll_max,
        slide_speed, slide_loads, slide_onset_tan, slide_limit, crit,
    )


#: The expressions of :func:`derive` that the numeric API evaluates, and their arguments; the
#: generated module :mod:`quasistatic._mu_crit_lambdified` holds them as plain Python functions.
_LAMBDIFIED = (
    ("mu_crit", ("w", "h"), "mu_crit"),
    ("roll_max_tan", ("w", "h", "rho", "mu"), "roll_max_tan"),
)

_CACHE_MODULE = "_mu_crit_lambdified.py"


def lambdified_source() -> str:
    """The text of :mod:`quasistatic._mu_crit_lambdified`, generated from :func:`derive`.

    The symbolic derivation stays the source of truth: the numeric API evaluates these generated
    functions so that it needs no sympy (and no derivation) at run time, and the test suite checks
    that the stored module equals this text. :func:`write_lambdified` rewrites it.
    """
    import sympy as sp

    d = derive()
    lines = [
        '"""mu_crit expressions lambdified from :func:`quasistatic.mu_crit.derive` (generated).',
        "",
        "Do not edit: ``quasistatic.mu_crit.write_lambdified()`` regenerates this module from the",
        "sympy derivation, and the test suite checks that it equals the derivation.",
        '"""',
        "",
        '__all__ = ["mu_crit", "roll_max_tan"]',
    ]
    for name, args, attr in _LAMBDIFIED:
        expr = getattr(d, attr)
        lines += ["", "", f"def {name}({', '.join(args)}):",
                  f"    return {sp.pycode(expr)}"]
    return "\n".join(lines) + "\n"


def write_lambdified() -> str:
    """Regenerate :mod:`quasistatic._mu_crit_lambdified` from :func:`derive`; return its path."""
    import os

    from .files import write_text_file

    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), _CACHE_MODULE)
    write_text_file(path, lambdified_source())
    return path


def mu_crit_function():
    """``f(w, h)`` = mu_crit, lambdified from :func:`derive` (vectorized over numpy arrays).

    Served from the generated module :mod:`quasistatic._mu_crit_lambdified` (no sympy import).
    """
    from ._mu_crit_lambdified import mu_crit as f

    return f


def roll_window_function():
    """``f(w, h, rho, mu)`` = the largest tan(tilt) at which rolling about D is feasible.

    Valid for mu > mu_crit (rolling feasible for w/h < tan(tilt) <= f); a value <= 0 (the
    denominator rho^2 + w^2 - mu h w <= 0) means no upper bound. Lambdified from :func:`derive`
    and served from the generated module :mod:`quasistatic._mu_crit_lambdified`.
    """
    from ._mu_crit_lambdified import roll_max_tan as f

    return f


# ============================================================================ numeric API
def _check_palm(palm: Any) -> str:
    if palm not in PALMS:
        raise InputError("palm", palm, '"left" or "right"')
    return palm


def _check_mu(mu: Any, field: str = "mu") -> float:
    try:
        ok = not isinstance(mu, bool) and math.isfinite(float(mu)) and float(mu) >= 0
    except (TypeError, ValueError, OverflowError):
        ok = False
    if not ok:
        raise InputError(field, mu, "a friction coefficient >= 0")
    return float(mu)


def downhill_vertex(part: Part, edge: Any, palm: str) -> int:
    """Input index of the critical (downhill) vertex: second vertex on "left", first on "right"."""
    e = part.edge(edge)
    return e.vertices[1] if _check_palm(palm) == "left" else e.vertices[0]


def mu_crit_arrays(foot: Any, length: Any, height: Any, palm: str) -> np.ndarray:
    """Vectorized mu_crit from edges' CG foot (from the first vertex), length and height.

    Unstable entries (foot outside ``(0, length)``) give NaN.
    """
    s = np.asarray(foot, dtype=float)
    ell = np.asarray(length, dtype=float)
    h = np.asarray(height, dtype=float)
    w = ell - s if _check_palm(palm) == "left" else s
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.asarray(mu_crit_function()(w, h), dtype=float)
    return np.where((s > 0) & (s < ell) & (h > 0), out, np.nan)


def mu_crit(part: Part, edge: Any, palm: str) -> float | None:
    """mu_crit of ``edge`` on ``palm`` ("left" | "right"); ``None`` for an unstable edge.

    >>> from quasistatic.part import builtin_part
    >>> round(mu_crit(builtin_part("rectangle-3x2"), 1, "right"), 4)
    0.6667
    """
    require_part(part)
    e = part.edge(edge)
    palm = _check_palm(palm)
    if not e.stable:
        return None
    w = e.length - e.foot if palm == "left" else e.foot
    return float(mu_crit_function()(w, e.height))


@overload
def behavior(mu_c: float, mu: float) -> str: ...


@overload
def behavior(mu_c: None, mu: float) -> None: ...


def behavior(mu_c: float | None, mu: float) -> str | None:
    """``"roll"`` if mu > mu_crit, ``"slide"`` if mu < mu_crit, ``"critical"`` within the
    :data:`MU_CRIT_TOL` band; ``None`` for an unstable edge (``mu_c is None``)."""
    mu = _check_mu(mu)
    if mu_c is None:
        return None
    if abs(mu - mu_c) <= MU_CRIT_TOL * max(1.0, mu_c):
        return "critical"
    return "roll" if mu > mu_c else "slide"


def frictionally_unstable(part: Part, edge: Any, palm: str, mu: float) -> bool | None:
    """Def. 4.1: the stable edge is frictionally unstable on ``palm`` at friction ``mu``.

    Def. 4.1 calls an edge frictionally unstable on palm k when trajectories inside its
    equivalence region fail because "contacts roll which are expected to slide". By the
    derivation (module docstring) rolling about the downhill vertex of the next tilt becomes
    feasible before sliding iff ``mu > mu_crit``; exactly at mu_crit the roll window is empty, so
    the band of :data:`MU_CRIT_TOL` ("critical") counts as not unstable. ``None`` for an edge that
    is not stable (the definition only applies to stable edges).
    """
    mu = _check_mu(mu)
    mc = mu_crit(part, edge, palm)
    if mc is None:
        return None
    return behavior(mc, mu) == "roll"


@dataclass(frozen=True)
class EdgeMuCrit:
    """mu_crit of one edge on both palms and its behavior at the requested friction values."""

    edge: int
    vertices: tuple[int, int]
    stable: bool
    mu_crit_left: float | None
    mu_crit_right: float | None
    behavior: dict[str, dict[str, str]]

    def to_dict(self) -> dict[str, Any]:
        return {
            "edge": self.edge,
            "vertices": list(self.vertices),
            "stable": self.stable,
            "mu_crit": {"left": self.mu_crit_left, "right": self.mu_crit_right},
            "behavior": {k: dict(v) for k, v in self.behavior.items()},
        }


@dataclass(frozen=True)
class MuCritTable:
    """The mu_crit table of a part (``to_dict`` = the ``quasistatic mu-crit --json`` contract)."""

    part: str
    edges: tuple[EdgeMuCrit, ...]
    mus: tuple[str, ...]

    def to_dict(self) -> dict[str, Any]:
        return {"part": self.part, "edges": [e.to_dict() for e in self.edges]}


def _mu_key(mu: Any) -> tuple[str, float]:
    if isinstance(mu, str):
        try:
            val = float(mu)
        except ValueError as err:
            raise InputError("mu", mu, "a friction coefficient >= 0") from err
        if not (math.isfinite(val) and val >= 0):
            raise InputError("mu", mu, "a friction coefficient >= 0")
        return mu, val
    val = _check_mu(mu)
    return str(mu), val


def mu_crit_table(part: Part, mus: Sequence[Any] = ()) -> MuCritTable:
    """mu_crit of every edge on both palms, with the behavior at each friction value.

    ``mus`` may hold strings (kept verbatim as the ``behavior`` keys, as given on a command line)
    or numbers (keyed by ``str(mu)``). Unstable edges get ``None`` and an empty ``behavior``.
    """
    require_part(part)
    if isinstance(mus, (str, int, float)):  # one value given bare
        mus = (mus,)
    if mus is None:
        raise InputError("mus", None, "a sequence of friction coefficients (may be empty)")
    parsed = [_mu_key(m) for m in mus]
    edges = part.edges
    foot = np.array([e.foot for e in edges])
    length = np.array([e.length for e in edges])
    height = np.array([e.height for e in edges])
    stable = np.array([e.stable for e in edges])
    left = mu_crit_arrays(foot, length, height, "left")
    right = mu_crit_arrays(foot, length, height, "right")
    rows = []
    for k, e in enumerate(edges):
        if not stable[k]:
            rows.append(EdgeMuCrit(e.index, e.vertices, False, None, None, {}))
            continue
        ml, mr = float(left[k]), float(right[k])
        beh = {key: {"left": behavior(ml, val), "right": behavior(mr, val)} for key, val in parsed}
        rows.append(EdgeMuCrit(e.index, e.vertices, True, ml, mr, beh))
    return MuCritTable(part.name, tuple(rows), tuple(k for k, _ in parsed))

