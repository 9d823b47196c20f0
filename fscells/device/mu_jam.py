r"""mu_jam of a closing squeeze, derived in sympy and lambdified (``notes/squeeze-jamming.md``).

Canonical frame: the resting palm ``P`` along +x (a left-palm squeeze is mirrored, x -> -x), the
other palm ``Q`` the ray at angle :math:`\phi` turning clockwise (closing). The configuration has
four lengths :math:`(a, b, r, g)`: the x of the contacts of edge I (``a`` nearer the hinge), the
distance of the touching vertex :math:`q = r(\cos\phi, \sin\phi)` from the hinge and the CG's x
(its height does not enter). With :math:`s = \sin\phi`, :math:`c = \cos\phi` (symbols, reduced
with :math:`s^2 + c^2 = 1`) the contact system is built with
:func:`fscells.symbolic_planar.planar_symbolic_system`: normals ``(0, 1)`` at ``(a, 0)``,
``(b, 0)`` and :math:`(s, -c)` at ``q``, joints ``P`` (at rest) and ``Q`` (planned -1) at the
hinge, weight 1 at ``(g, 0)``. The sliding direction of the ``Q`` contact comes from eq. (4)
(:func:`fscells.symbolic.sliding_velocities`: :math:`v_t = -r c / s`, so it slides outward along
``Q`` for :math:`\phi < \pi/2` and toward the hinge beyond); the sign :math:`u = \pm 1` is a
symbol of the derivation. Then

* :math:`c_A` (eq. (29)) and :math:`\det W_{A\mu}` by
  :func:`fscells.symbolic.applicable_intensities`,
* the jamming matrix (39) by :func:`fscells.symbolic.symbolic_jamming_matrix` (one row: ``Q``),

all rational in :math:`\mu` of degree <= 2. The squeeze is first-order stable without jamming at
:math:`\mu` iff :math:`\det \ne 0`, :math:`c_A > 0` and the row is <= 0 (Cor. 2, exact for one
row). Between consecutive positive roots of the numerators and denominators nothing changes
sign, so

.. math:: \mu_{jam} = \min\{\rho : \rho \text{ a root},\ \text{FS on } (\rho^-, \rho)
          ,\ \text{not FS on } (\rho, \rho^+)\}

is found from the roots (closed-form quadratics, vectorized) and one classification per root
interval: 0 when not FS as :math:`\mu \to 0^+`, None when FS up to ``MU_JAM_MAX``.

The derivation (:func:`squeeze_derivation`, sympy, cached) is the source of truth. The numeric
functions below (:func:`slide_sign`, :func:`classify`, :func:`mu_jam_batch`) evaluate its
expressions from the generated module :mod:`fscells.device._mu_jam_lambdified` (plain Python,
no sympy import, no derivation at run time); :func:`lambdified_source` generates that module's
text from the derivation, :func:`write_lambdified` rewrites it, and the test suite checks that
the stored module equals the derivation.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..fscell import FORCE_TOL
from ..kinematics import SLIDE_TOL
from .squeeze import MU_JAM_MAX, SqueezeConfiguration

__all__ = [
    "JAM_SIGN_TOL",
    "ROOT_TOL",
    "SqueezeDerivation",
    "squeeze_derivation",
    "lambdified_source",
    "write_lambdified",
    "lambdified",
    "LambdifiedSqueeze",
    "canonical_arrays",
    "slide_sign",
    "classify",
    "mu_jam_batch",
    "mu_jam",
]

#: A jamming-matrix entry counts as positive above this fraction of the row's largest |entry|
#: (the numeric route's LP cannot tell smaller slacks from zero either: fscells.jamming.JAM_TOL).
JAM_SIGN_TOL = 1e-7

#: Roots with an imaginary part (relative discriminant) below this are real: coefficients are
#: O(1) trigonometric expressions evaluated to ~1e-16.
ROOT_TOL = 1e-12


@dataclass(frozen=True)
class SqueezeDerivation:
    """The sympy expressions of the canonical squeeze and their lambdified forms.

    ``args`` = ``(a, b, r, g, s, c, u, mu)``. ``c_A`` (3 entries), ``det`` (det W_Amu),
    ``jamming`` (the row of Q, 3 entries), ``slide`` (v_t of the Q contact per unit closing
    speed), and
    ``f_coefficients``: for the numerator and the denominator of every entry of c_A and of the
    row (``n_polynomials`` of them), its 3 coefficients in mu (highest first) as one function of
    ``(a, b, r, g, s, c, u)``, shape ``(..., 3 * n_polynomials)`` (the expressions:
    ``coefficients``).
    """

    symbols: tuple[Any, ...]
    c_A: Any
    det: Any
    jamming: Any
    slide: Any
    f_c_A: Callable[..., np.ndarray]
    f_det: Callable[..., np.ndarray]
    f_jam: Callable[..., np.ndarray]
    f_slide: Callable[..., np.ndarray]
    f_coefficients: Callable[..., np.ndarray]
    n_polynomials: int
    coefficients: Any = None


def _vectorized(exprs: list[Any], args: tuple[Any, ...]) -> Callable[..., np.ndarray]:
    import sympy as sp

    return _broadcast(sp.lambdify(args, exprs, modules="numpy", cse=True))


def _broadcast(f: Callable[..., Any]) -> Callable[..., np.ndarray]:
    """``f`` (returning a list of expressions' values) on broadcast float arrays, the values
    stacked on a last axis."""

    def call(*values: Any) -> np.ndarray:
        arrays = [np.asarray(x, dtype=float) for x in values]
        shape = np.broadcast_shapes(*(x.shape for x in arrays))
        with np.errstate(divide="ignore", invalid="ignore"):
            out = f(*arrays)
        return np.stack([np.broadcast_to(np.asarray(o, dtype=float), shape) for o in out], -1)

    return call


@functools.lru_cache(maxsize=1)
def squeeze_derivation() -> SqueezeDerivation:
    """Derive the canonical squeeze in sympy (once per process) and lambdify it."""
    import dataclasses

    import sympy as sp

    from ..symbolic import applicable_intensities, sliding_velocities, symbolic_jamming_matrix
    from ..symbolic_planar import PlanarContact, PlanarJoint, planar_symbolic_system

    a, b, g = sp.symbols("a b g", real=True)
    r, s = sp.symbols("r s", positive=True)
    c, u, mu = sp.symbols("c u mu", real=True)
    args = (a, b, r, g, s, c, u, mu)
    circle = sp.Poly(s**2 + c**2 - 1, s)

    def poly(e: Any) -> Any:
        """The polynomial ``e`` with s^2 replaced by 1 - c^2 (remainder modulo the circle)."""
        return sp.Poly(sp.Poly(sp.expand(e), s).rem(circle).as_expr(), *args)

    def ratio(num: Any, den: Any) -> Any:
        """``num / den`` reduced on the circle and cancelled, as an expression."""
        k, p_, q_ = poly(num).cancel(poly(den))
        return k * p_.as_expr() / q_.as_expr()

    def split(e: Any) -> Any:
        n, d = sp.fraction(e)
        return ratio(n, d)

    def build(slide_q: Any) -> Any:
        sl = None if slide_q is None else (1, 0)
        contacts = [
            PlanarContact("near", (a, 0), (0, 1), link=0, mu=mu, slide=sl),
            PlanarContact("far", (b, 0), (0, 1), link=0, mu=mu, slide=sl),
            PlanarContact("touch", (r * c, r * s), (s, -c), link=1, mu=mu,
                          slide=None if slide_q is None else (slide_q, 0)),
        ]
        S = planar_symbolic_system(contacts, [PlanarJoint("P", (0, 0)), PlanarJoint("Q", (0, 0))],
                                   weight=1, cg=(g, 0), parameters=args, planned=(0, -1))
        # two independent joints at the hinge (not a serial chain): Q's contact moves with Q only
        Jn, Jt = sp.Matrix(S.J_n), sp.Matrix(S.J_t)
        Jn[2, 0] = 0
        Jt[2, 0] = 0
        return dataclasses.replace(S, J_n=Jn, J_t=Jt)

    vel = sliding_velocities(build(None), (0, -1), simplify="none")
    slide = split(sp.together(vel["touch"][0]))
    for name in ("near", "far"):  # the palm contacts slide along +t (away from the hinge)
        assert split(sp.together(vel[name][0] - r / s)) == 0, vel[name]
    S = build(u)
    inten = applicable_intensities(S, simplify="none")
    det = poly(inten.det).as_expr()
    c_A = [ratio(n, inten.det) for n in inten.numerator]
    M, rows, _ = symbolic_jamming_matrix(S, simplify="none")
    assert rows == ("Q",)
    jam = [split(x) for x in M]
    coeffs = []
    for e in c_A + jam:
        num, den = sp.fraction(e)
        for part in (num, den):
            cs = sp.Poly(part, mu).all_coeffs()
            if len(cs) > 3:
                raise AssertionError(f"degree {len(cs) - 1} in mu: {part}")
            coeffs += [sp.Integer(0)] * (3 - len(cs)) + cs
    f_coeffs = _vectorized(coeffs, args[:-1])
    return SqueezeDerivation(
        symbols=args, c_A=sp.ImmutableMatrix(c_A), det=det, jamming=sp.ImmutableMatrix([jam]),
        slide=slide, f_c_A=_vectorized(c_A, args), f_det=_vectorized([det], args),
        f_jam=_vectorized(jam, args), f_slide=_vectorized([slide], args[:-2]),
        f_coefficients=f_coeffs, n_polynomials=len(coeffs) // 3,
        coefficients=sp.ImmutableMatrix([coeffs]))


#: The generated functions: name, arguments (a prefix of the derivation's symbols) and the
#: expressions of :class:`SqueezeDerivation` they return (a list each).
_LAMBDIFIED = (
    ("c_A", 8, "c_A"),
    ("det", 8, "det"),
    ("jamming", 8, "jamming"),
    ("slide", 6, "slide"),
    ("coefficients", 7, "coefficients"),
)

_CACHE_MODULE = "_mu_jam_lambdified.py"


def lambdified_source() -> str:
    """The text of :mod:`fscells.device._mu_jam_lambdified`, generated from
    :func:`squeeze_derivation` (common subexpressions eliminated, plain Python arithmetic that
    numpy arrays broadcast through)."""
    import sympy as sp

    d = squeeze_derivation()
    lines = [
        '"""The expressions of :func:`fscells.device.mu_jam.squeeze_derivation`, lambdified',
        "(generated).",
        "",
        "Do not edit: ``fscells.device.mu_jam.write_lambdified()`` regenerates this module from",
        "the sympy derivation, and the test suite checks that it equals the derivation.",
        '"""',
        "",
        "__all__ = [" + ", ".join(f'"{n}"' for n, _, _ in _LAMBDIFIED) + "]",
        "",
        f"N_POLYNOMIALS = {d.n_polynomials}",
    ]
    for name, nargs, attr in _LAMBDIFIED:
        e = getattr(d, attr)
        exprs = list(e) if isinstance(e, sp.MatrixBase) else [e]
        reps, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("x_"))
        args = ", ".join(str(x) for x in d.symbols[:nargs])
        lines += ["", "", f"def {name}({args}):"]
        lines += [f"    {x} = {sp.pycode(y)}" for x, y in reps]
        lines += ["    return ["] + [f"        {sp.pycode(y)}," for y in reduced] + ["    ]"]
    return "\n".join(lines) + "\n"


def write_lambdified() -> str:
    """Regenerate :mod:`fscells.device._mu_jam_lambdified` from :func:`squeeze_derivation`;
    return its path."""
    import os

    from quasistatic.files import write_text_file

    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), _CACHE_MODULE)
    write_text_file(path, lambdified_source())
    return path


@dataclass(frozen=True)
class LambdifiedSqueeze:
    """The generated functions with the interface of :class:`SqueezeDerivation`'s ``f_*``."""

    f_c_A: Callable[..., np.ndarray]
    f_det: Callable[..., np.ndarray]
    f_jam: Callable[..., np.ndarray]
    f_slide: Callable[..., np.ndarray]
    f_coefficients: Callable[..., np.ndarray]
    n_polynomials: int


@functools.lru_cache(maxsize=1)
def lambdified() -> LambdifiedSqueeze:
    """The derivation's functions from the generated module (no sympy import)."""
    from . import _mu_jam_lambdified as m

    return LambdifiedSqueeze(_broadcast(m.c_A), _broadcast(m.det), _broadcast(m.jamming),
                             _broadcast(m.slide), _broadcast(m.coefficients), m.N_POLYNOMIALS)


def canonical_arrays(configs: Any) -> tuple[np.ndarray, ...]:
    """``(a, b, r, g, s, c)`` arrays of non-degenerate configurations."""
    rows = []
    for cf in configs:
        if cf.canonical is None:
            raise ValueError(f"degenerate squeeze configuration: {cf.degenerate}")
        rows.append(cf.canonical + (math.sin(cf.opening), math.cos(cf.opening)))
    arr = np.array(rows, dtype=float).reshape(-1, 6)
    return tuple(arr[:, k] for k in range(6))


def slide_sign(a: Any, b: Any, r: Any, g: Any, s: Any, c: Any) -> np.ndarray:
    """u: the sign of the Q contact's sliding velocity from eq. (4) (0 where it does not slide:
    Q perpendicular to P)."""
    d = lambdified()
    v = d.f_slide(a, b, r, g, s, c)[..., 0]
    scale = np.abs(np.asarray(r, dtype=float)) / np.maximum(np.abs(s), np.finfo(float).tiny)
    return np.where(np.abs(v) <= SLIDE_TOL * scale, 0.0, np.sign(v))


def classify(a: Any, b: Any, r: Any, g: Any, s: Any, c: Any, u: Any, mu: Any
             ) -> tuple[np.ndarray, np.ndarray]:
    """``(first_order_stable, jamming_possible)`` of closing squeezes, broadcast over the inputs.

    Stable: :math:`\\det W_{A\\mu} \\ne 0`, every :math:`c_A > 0` (relative to
    :math:`|g_I|`, as :func:`fscells.analyze` with ``FORCE_TOL``), the jamming row <= 0 and the
    Q contact sliding (u != 0). Jamming possible: some entry of the row > 0 (Cor. 2 is exact
    for one row); False for mu = 0 (no friction, nothing converts to rolling).
    """
    d = lambdified()
    ca = d.f_c_A(a, b, r, g, s, c, u, mu)
    M = d.f_jam(a, b, r, g, s, c, u, mu)
    det = d.f_det(a, b, r, g, s, c, u, mu)[..., 0]
    g_norm = np.sqrt(1.0 + np.asarray(g, dtype=float) ** 2)
    with np.errstate(invalid="ignore"):
        defined = np.isfinite(det) & (det != 0) & np.all(np.isfinite(ca), -1) & np.all(
            np.isfinite(M), -1)
        big = np.max(np.abs(M), -1)
        jam = defined & np.any(M > JAM_SIGN_TOL * big[..., None], -1)
        forces = np.all(ca > FORCE_TOL * g_norm[..., None], -1)
    mu_arr = np.asarray(mu, dtype=float)
    jam = jam & (mu_arr > 0)
    stable = defined & forces & ~jam & (np.asarray(u) != 0) & (mu_arr > 0)
    return stable, jam


def _quadratic_roots(A: np.ndarray, B: np.ndarray, C: np.ndarray) -> np.ndarray:
    """Real roots of A mu^2 + B mu + C (NaN where none), shape (..., 2); degree drops handled."""
    scale = np.maximum.reduce([np.abs(A), np.abs(B), np.abs(C)])
    scale = np.where(scale == 0, 1.0, scale)
    A, B, C = A / scale, B / scale, C / scale
    out = np.full(A.shape + (2,), np.nan)
    lin = np.abs(A) <= ROOT_TOL
    with np.errstate(divide="ignore", invalid="ignore"):
        out[..., 0] = np.where(lin & (np.abs(B) > ROOT_TOL), -C / B, np.nan)
        disc = B * B - 4 * A * C
        quad = ~lin & (disc >= -ROOT_TOL)
        sq = np.sqrt(np.maximum(disc, 0.0))
        q = -0.5 * (B + np.where(B >= 0, sq, -sq))  # stable form
        r1 = np.where(q != 0, C / q, 0.0)
        r2 = q / A
        out[..., 0] = np.where(quad, r1, out[..., 0])
        out[..., 1] = np.where(quad, r2, np.nan)
    return out


def mu_jam_batch(a: Any, b: Any, r: Any, g: Any, s: Any, c: Any, u: Any | None = None,
                 mu_max: float = MU_JAM_MAX) -> np.ndarray:
    """mu_jam of many canonical closing squeezes at once (NaN = None: stable up to ``mu_max``).

    Arguments are broadcast arrays of the canonical lengths and :math:`\\sin\\phi`,
    :math:`\\cos\\phi`; ``u`` (the Q contact's sliding sign) defaults to eq. (4)'s.
    """
    d = lambdified()
    geo = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (a, b, r, g, s, c)))
    if u is None:
        u = slide_sign(*geo)
    uu = np.broadcast_to(np.asarray(u, dtype=float), geo[0].shape)
    args = (*geo, uu)
    K = d.f_coefficients(*args).reshape(geo[0].shape + (d.n_polynomials, 3))
    R = _quadratic_roots(K[..., 0], K[..., 1], K[..., 2]).reshape(geo[0].shape + (-1,))
    R = np.where((R > 0) & (R < mu_max), R, np.inf)
    R = np.sort(R, axis=-1)
    lo = np.concatenate([np.zeros(R.shape[:-1] + (1,)), R], -1)
    hi = np.concatenate([R, np.full(R.shape[:-1] + (1,), mu_max)], -1)
    hi = np.where(np.isinf(hi), mu_max, hi)
    lo = np.where(np.isinf(lo), mu_max, lo)
    width = hi - lo
    valid = width > ROOT_TOL * mu_max
    mid = np.where(valid, 0.5 * (lo + hi), 0.5 * mu_max)
    a_, b_, r_, g_, s_, c_, u_ = (x[..., None] for x in args)
    stable, _ = classify(a_, b_, r_, g_, s_, c_, u_, mid)
    bad = valid & ~stable  # intervals where the squeeze is not FS
    first = np.argmax(bad, axis=-1)
    any_bad = np.any(bad, axis=-1)
    out = np.take_along_axis(lo, first[..., None], -1)[..., 0]
    return np.where(any_bad, out, np.nan)


def mu_jam(config: SqueezeConfiguration) -> float | None:
    """mu_jam of one non-degenerate closing squeeze (None: stable for every mu up to
    MU_JAM_MAX; 0: not stable even as mu -> 0+)."""
    a, b, r, g, s, c = canonical_arrays([config])
    v = float(mu_jam_batch(a, b, r, g, s, c)[0])
    return None if math.isnan(v) else v
