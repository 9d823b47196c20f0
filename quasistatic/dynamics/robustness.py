r"""Robustness of plans and homing sequences to device errors: Monte Carlo studies on Dask.

Sec. 3.4.1 of the thesis ran one plan under deliberately wrong palm calibrations (Tables 3.1 and
5.2): each palm's motor is linear, so a calibration is a line from encoder signal to palm angle,
and its error against the nominal line is measured by the RMS, in degrees, of the difference
between the two lines over the palm's range (left palm 30-180 deg, right palm 0-150 deg, world
angles). This module draws such errors at random and counts successes.

Error model of one trial
------------------------
* **Calibration** of palm P: the palm reaches :math:`\psi + o_P + g_P(\psi - \bar\psi_P)` when
  commanded to the world angle :math:`\psi` (an offset :math:`o_P` and a gain error
  :math:`g_P`; :math:`\bar\psi_P` the middle of the palm's range of length :math:`L = 150`
  deg). Over the range its RMS error is
  :math:`\sqrt{o_P^2 + g_P^2 L^2 / 12}`; at the level :math:`\sigma` (deg) each palm draws a
  uniform direction :math:`u` and takes :math:`o_P = \sigma\cos u`,
  :math:`g_P L/\sqrt{12} = \sigma \sin u`, so every palm's RMS error is exactly :math:`\sigma`.
* **CG**: the part's true CG is the nominal one displaced by a normal vector of RMS length
  ``cg_error * part.size`` (redrawn if it leaves the hull); the plan was made for the nominal part.
* **Friction** :math:`\mu (1 + \text{mu\_error}\, z)` and **palm speed**
  :math:`\omega (1 + \text{speed\_error}\, z)` with standard normal :math:`z` (clipped at 0).

A homing sequence read with all its start states (``starts``) starts each trial in one of them,
drawn uniformly after the errors. Every trial draws these from its own generator,
``numpy.random.default_rng(SeedSequence(seed, spawn_key=(level key, trial)))`` with the level
key ``round(1000 * sigma)``: a trial's outcome
depends only on ``(seed, sigma, trial)``, never on how trials are split between workers.

Engines
-------
``model`` (default): the library's frictionless executor
(:func:`quasistatic.palms.simulate.execute`) on the perturbed part along the actual palm path.
The executor's palms cannot pass the horizontal;
a palm that the calibration turns past the horizontal holds the part by friction as long as the
overshoot is below the friction angle :math:`\arctan\mu` (it is then taken as horizontal), and
lets it slide off ("lost", a failure) beyond that. ``mujoco``: the same actual palm path in
:func:`quasistatic.dynamics.physics.simulate_sequence` (friction, inertia, palm speed; the
``[sim]`` extra). A trial succeeds when the part ends in the sequence's goal state.

Success rates come with the Wilson score interval at 95 %.

>>> lo, hi = wilson_interval(5, 10)
>>> round(lo, 4), round(hi, 4)
(0.2366, 0.7634)
"""

from __future__ import annotations

import math
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import InputError
from ..extras import require
from ..numbers import is_integer, is_real, whole_number
from ..palms.graph import Node, check_mu
from ..palms.simulate import execute
from ..part import Part, require_part
from .physics import DEFAULT_DAMPING, DEFAULT_SPEED, simulate_sequence
from .sequence import MotionSequence, controls_of

__all__ = [
    "ENGINES",
    "Z95",
    "LEFT_RANGE_DEG",
    "RIGHT_RANGE_DEG",
    "DEFAULT_MU",
    "MAX_TRIALS",
    "MAX_LEVELS",
    "DeviceErrors",
    "RobustnessLevel",
    "RobustnessResult",
    "wilson_interval",
    "draw_errors",
    "actual_path",
    "run_trial",
    "robustness_study",
    "plot_study",
]

ENGINES = ("model", "mujoco")

#: Trials per error level at most: one model-engine trial costs ~10 ms of CPU, so the cap is
#: about 20 min of CPU per level (a larger study is several runs with other seeds), and a typo
#: such as ``--trials 1000000000`` is one line instead of a run that never ends.
MAX_TRIALS = 100_000
#: Error levels per study at most (each level is a full set of trials).
MAX_LEVELS = 100

#: The standard normal quantile of 0.975 (two-sided 95 %).
Z95 = 1.959963984540054

#: Palm ranges (world angles, degrees) over which the RMS calibration error is measured
#: (Sec. 3.4.1 of the thesis).
LEFT_RANGE_DEG = (30.0, 180.0)
RIGHT_RANGE_DEG = (0.0, 150.0)

#: Default friction coefficient of a study: the thesis's estimate for its palms (Sec. 5.2.1,
#: "about 0.2"); friction angle atan(0.2) = 11.3 deg.
DEFAULT_MU = 0.2

#: Smallest opening (rad) a trial may reach; below it the palms are taken to close on the part.
MIN_TRIAL_OPENING = 1e-3

#: Trials per Dask task: large enough that the per-task overhead (~1 ms) is a few percent of a
#: model-engine chunk (~3 ms a trial), small enough for a smooth progress bar.
CHUNK = 25

#: How long to wait for a Dask scheduler given by address before reporting it unreachable.
SCHEDULER_TIMEOUT = "5s"


def wilson_interval(successes: int, trials: int, z: float = Z95) -> tuple[float, float]:
    r"""The Wilson score interval of a binomial proportion.

    .. math::

        \frac{k + z^2/2}{n + z^2} \pm \frac{z}{n + z^2}\sqrt{\frac{k(n-k)}{n} + \frac{z^2}{4}}

    with :math:`k` ``successes`` of :math:`n` ``trials``. ``(0, 0.2775)`` for 0 of 10.
    """
    for name, v in (("successes", successes), ("trials", trials)):
        if not is_integer(v):
            raise InputError(name, v, "a whole number")
    k, n = int(successes), int(trials)
    if n < 1 or not 0 <= k <= n:
        raise InputError("successes", (k, n), "0 <= successes <= trials, trials >= 1")
    z2 = z * z
    center = (k + z2 / 2.0) / (n + z2)
    half = z / (n + z2) * math.sqrt(k * (n - k) / n + z2 / 4.0)
    return max(0.0, center - half), min(1.0, center + half)


@dataclass(frozen=True)
class DeviceErrors:
    """One trial's device: calibration offsets (rad) and gain errors per palm, CG shift (the
    part's length unit), friction and palm speed."""

    left_offset: float
    left_gain: float
    right_offset: float
    right_gain: float
    cg_shift: tuple[float, float]
    mu: float
    speed: float

    def palm(self, which: str, psi: float) -> float:
        """The angle palm ``which`` reaches when commanded to the world angle ``psi`` (rad)."""
        if which == "left":
            mid = math.radians(0.5 * sum(LEFT_RANGE_DEG))
            return psi + self.left_offset + self.left_gain * (psi - mid)
        mid = math.radians(0.5 * sum(RIGHT_RANGE_DEG))
        return psi + self.right_offset + self.right_gain * (psi - mid)


def _calibration(rng: np.random.Generator, rms_deg: float, span_deg: float) -> tuple[float, float]:
    u = rng.uniform(0.0, 2.0 * math.pi)
    offset = math.radians(rms_deg) * math.cos(u)
    gain = rms_deg * math.sin(u) * math.sqrt(12.0) / span_deg  # deg / deg: dimensionless
    return offset, gain


def draw_errors(rng: np.random.Generator, part: Part, rms_deg: float, *, mu: float, speed: float,
                cg_error: float = 0.0, mu_error: float = 0.0, speed_error: float = 0.0
                ) -> tuple[DeviceErrors, Part]:
    """One trial's :class:`DeviceErrors` and the true part (module docstring), drawn in a fixed
    order from ``rng``: left palm, right palm, CG, friction, speed."""
    lo, go = _calibration(rng, rms_deg, LEFT_RANGE_DEG[1] - LEFT_RANGE_DEG[0])
    ro, rg = _calibration(rng, rms_deg, RIGHT_RANGE_DEG[1] - RIGHT_RANGE_DEG[0])
    true_part = part
    shift = (0.0, 0.0)
    for _ in range(100):
        d = rng.normal(size=2) * (cg_error * part.size / math.sqrt(2.0))
        if cg_error == 0.0:
            break
        try:
            true_part = Part.create(part.vertices, cg=part.cg + d,
                                    radius_of_gyration=part.radius_of_gyration, name=part.name)
        except InputError:
            continue
        shift = (float(d[0]), float(d[1]))
        break
    m = max(0.0, mu * (1.0 + mu_error * float(rng.normal())))
    w = max(1e-3, speed * (1.0 + speed_error * float(rng.normal())))
    return DeviceErrors(lo, go, ro, rg, shift, m, w), true_part


def _palms(cone: tuple[float, float]) -> tuple[float, float]:
    phi, beta = cone
    return 0.5 * (math.pi + phi) + beta, 0.5 * (math.pi - phi) + beta


def _cone(psi_l: float, psi_r: float) -> tuple[float, float]:
    return psi_l - psi_r, 0.5 * (psi_l + psi_r) - 0.5 * math.pi


def actual_path(errors: DeviceErrors, controls: Sequence[tuple[float, float]]
                ) -> list[tuple[float, float]] | None:
    r"""The cones ``(phi, beta)`` the device reaches along the commanded polyline ``controls``.

    Palm angles are affine in the commands, so segments stay straight. A palm past the
    horizontal (:math:`\psi_L > \pi`, :math:`\psi_R < 0`) by less than :math:`\arctan\mu`
    holds the part like a horizontal palm (clamped, with the crossing points inserted so the
    clamped path is exact); by more, or a cone closing below ``MIN_TRIAL_OPENING``, the trial
    is lost: None. No controls (an empty plan) reach no cone: ``[]``.
    """
    slack = math.atan(errors.mu)
    pts = [(errors.palm("left", a), errors.palm("right", b))
           for a, b in (_palms(c) for c in controls)]
    out: list[tuple[float, float]] = []
    if not pts:
        return out

    def add(pl: float, pr: float) -> bool:
        if pl - math.pi > slack + 1e-12 or -pr > slack + 1e-12:
            return False
        pl, pr = min(pl, math.pi), max(pr, 0.0)
        if pl - pr < MIN_TRIAL_OPENING:
            return False
        c = _cone(pl, pr)
        if not out or out[-1] != c:
            out.append(c)
        return True

    if not add(*pts[0]):
        return None
    for (al, ar), (bl, br) in zip(pts[:-1], pts[1:], strict=True):
        cuts = []
        for a, b, lim in ((al, bl, math.pi), (ar, br, 0.0)):
            if (a - lim) * (b - lim) < 0.0:
                cuts.append((lim - a) / (b - a))
        for t in sorted(cuts):
            if not add(al + t * (bl - al), ar + t * (br - ar)):
                return None
        if not add(bl, br):
            return None
    return out


def run_trial(part: Part, sequence: MotionSequence, rms_deg: float, seed: int, trial: int, *,
              engine: str = "model", mu: float = DEFAULT_MU, speed: float = DEFAULT_SPEED,
              cg_error: float = 0.0, mu_error: float = 0.0, speed_error: float = 0.0) -> bool:
    """Whether one trial (its errors drawn from ``(seed, rms_deg, trial)``) reaches the goal."""
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(_level_key(rms_deg),
                                                                        trial)))
    errors, true_part = draw_errors(rng, part, rms_deg, mu=mu, speed=speed, cg_error=cg_error,
                                    mu_error=mu_error, speed_error=speed_error)
    if len(sequence.starts) > 1:  # a homing sequence: any start state, drawn last
        sequence = sequence.with_start(sequence.starts[int(rng.integers(len(sequence.starts)))])
    if not sequence.steps:  # an empty plan (start = goal): the device does not move the part
        return sequence.reached(sequence.start)
    if engine == "mujoco":
        return _mujoco_trial(true_part, sequence, errors)
    path = actual_path(errors, controls_of(sequence.steps))
    if path is None:
        return False
    if len(path) == 1:
        path = path * 2
    res = execute(true_part, sequence.start.edge, sequence.start.palm, path)
    return res.final is not None and sequence.reached(Node(*res.final))


def _mujoco_trial(part: Part, sequence: MotionSequence, errors: DeviceErrors) -> bool:
    actual = []
    for s in sequence.steps:
        pair = []
        for cone in (s.start, s.end):
            pl, pr = _palms(cone)
            phi, beta = _cone(errors.palm("left", pl), errors.palm("right", pr))
            if phi < MIN_TRIAL_OPENING:
                return False
            pair.append((phi, beta))
        actual.append((pair[0], pair[1]))
    r = simulate_sequence(part, sequence, speed=errors.speed, mu=errors.mu,
                          damping=DEFAULT_DAMPING, actual=actual)
    return r.success


def _level_key(rms_deg: float) -> int:
    return int(round(1000.0 * rms_deg))


def _chunk(part: Part, sequence: MotionSequence, rms_deg: float, seed: int, lo: int, hi: int,
           options: dict[str, Any]) -> tuple[float, int]:
    """Successes among trials ``lo .. hi - 1`` of one level (a Dask task)."""
    return rms_deg, sum(run_trial(part, sequence, rms_deg, seed, t, **options)
                        for t in range(lo, hi))


@dataclass(frozen=True)
class RobustnessLevel:
    """Successes of ``trials`` trials at one RMS calibration error (degrees)."""

    calibration_rms: float
    trials: int
    successes: int

    @property
    def rate(self) -> float:
        return self.successes / self.trials

    @property
    def ci95(self) -> tuple[float, float]:
        return wilson_interval(self.successes, self.trials)

    def to_dict(self) -> dict[str, Any]:
        return {"calibration_rms": self.calibration_rms, "trials": self.trials,
                "successes": self.successes, "rate": self.rate, "ci95": list(self.ci95)}


@dataclass(frozen=True)
class RobustnessResult:
    """A study: one :class:`RobustnessLevel` per RMS calibration error, the engine, the seed and
    the other error settings (``to_dict`` keeps the command's JSON keys)."""

    levels: tuple[RobustnessLevel, ...]
    engine: str
    seed: int
    mu: float
    speed: float
    cg_error: float
    mu_error: float
    speed_error: float
    start: Node
    goal: Node | None

    def to_dict(self) -> dict[str, Any]:
        return {"levels": [lv.to_dict() for lv in self.levels], "engine": self.engine,
                "seed": self.seed}


def _check_nonneg(name: str, v: Any, limit: float) -> float:
    if not is_real(v):
        raise InputError(name, v, f"a number in [0, {limit:g}]")
    x = float(v)
    if not math.isfinite(x) or not 0.0 <= x <= limit:
        raise InputError(name, v, f"a number in [0, {limit:g}]")
    return x


def robustness_study(part: Part, sequence: MotionSequence, trials: int,
                     calibration_rms: Sequence[float], *, engine: str = "model", seed: int = 0,
                     mu: float = DEFAULT_MU, speed: float = DEFAULT_SPEED, cg_error: float = 0.0,
                     mu_error: float = 0.0, speed_error: float = 0.0, workers: int | None = None,
                     scheduler: str | None = None, progress: bool | None = None
                     ) -> RobustnessResult:
    r"""Success rate of ``sequence`` at each RMS calibration error (module docstring).

    Parameters
    ----------
    part, sequence:
        The nominal part and the palm motions with their start and goal states.
    trials:
        Trials per level, :math:`N \ge 1`.
    calibration_rms:
        RMS calibration errors :math:`\sigma` in degrees (each in [0, 45]).
    engine:
        ``"model"`` (the library's executor) or ``"mujoco"`` (the ``[sim]`` extra).
    seed:
        The study's seed (a whole number >= 0): same seed, same numbers, for any ``workers``.
    mu, speed:
        Nominal friction and palm speed (rad/s); ``cg_error`` (fraction of the part's size),
        ``mu_error`` and ``speed_error`` (relative) their spreads.
    workers:
        Processes of the local Dask cluster (default: the machine's cores); 0 runs the trials
        in this process without Dask. Ignored with ``scheduler``.
    scheduler:
        Address of a running Dask scheduler (``tcp://host:8786``) instead of a local cluster.
    progress:
        Show a progress bar (tqdm) on stderr; default: when stderr is a terminal.
    """
    require_part(part)
    if engine not in ENGINES:
        raise InputError("engine", engine, "one of " + ", ".join(ENGINES))
    if not sequence.goals:
        raise InputError("goal", None, "a sequence with a goal state")
    n = whole_number(trials, "trials", 1)
    if n > MAX_TRIALS:
        raise InputError("trials", trials, f"at most MAX_TRIALS = {MAX_TRIALS} trials per level")
    s = whole_number(seed, "seed", 0)
    try:
        levels = [float(x) for x in calibration_rms]
    except (TypeError, ValueError) as err:
        raise InputError("calibration_rms", calibration_rms, "RMS errors in degrees") from err
    if not levels:
        raise InputError("calibration_rms", calibration_rms, "at least one RMS error (deg)")
    if len(levels) > MAX_LEVELS:
        raise InputError("calibration_rms", f"{len(levels)} levels",
                         f"at most MAX_LEVELS = {MAX_LEVELS} RMS errors")
    levels = [_check_nonneg("calibration_rms", x, 45.0) for x in levels]
    m = check_mu(mu)
    options: dict[str, Any] = dict(engine=engine, mu=0.0 if m is None else float(m),
                   speed=_check_positive_speed(speed),
                   cg_error=_check_nonneg("cg_error", cg_error, 0.5),
                   mu_error=_check_nonneg("mu_error", mu_error, 10.0),
                   speed_error=_check_nonneg("speed_error", speed_error, 10.0))
    if workers is not None:
        workers = whole_number(workers, "workers", 0)
    if engine == "mujoco":
        require("mujoco", "sim", "the MuJoCo engine")
    tasks = [(lv, lo, min(n, lo + CHUNK)) for lv in levels for lo in range(0, n, CHUNK)]
    show = sys.stderr.isatty() if progress is None else bool(progress)
    counts = _run(part, sequence, s, tasks, options, workers, scheduler, show, n * len(levels))
    out = tuple(RobustnessLevel(lv, n, counts[_level_key(lv)]) for lv in levels)
    return RobustnessResult(out, engine, s, options["mu"], options["speed"], options["cg_error"],
                            options["mu_error"], options["speed_error"], sequence.start,
                            sequence.goal)


def _check_positive_speed(speed: Any) -> float:
    from .physics import _check_speed

    return _check_speed(speed)


def _progress(show: bool, total: int) -> Any:
    if not show:
        return None
    try:
        from tqdm import tqdm
    except ImportError:  # the bar is a convenience: no tqdm, no bar
        return None
    return tqdm(total=total, unit="trial", file=sys.stderr)


def _run(part: Part, sequence: MotionSequence, seed: int,
         tasks: list[tuple[float, int, int]], options: dict[str, Any], workers: int | None,
         scheduler: str | None, show: bool, total: int) -> dict[int, int]:
    counts: dict[int, int] = {}
    bar = _progress(show, total)

    def collect(lv: float, k: int, size: int) -> None:
        key = _level_key(lv)
        counts[key] = counts.get(key, 0) + k
        if bar is not None:
            bar.update(size)

    try:
        if workers == 0 and scheduler is None:
            for lv, lo, hi in tasks:
                collect(*_chunk(part, sequence, lv, seed, lo, hi, options), hi - lo)
        else:
            _on_dask(part, sequence, seed, tasks, options, workers, scheduler, collect)
    finally:
        if bar is not None:
            bar.close()
    return counts


def _on_dask(part: Part, sequence: MotionSequence, seed: int,
             tasks: list[tuple[float, int, int]], options: dict[str, Any], workers: int | None,
             scheduler: str | None, collect: Callable[[float, int, int], None]) -> None:
    distributed = require("distributed", "dask", "robustness studies on Dask")
    import os

    if scheduler is not None:
        try:
            client = distributed.Client(scheduler, timeout=SCHEDULER_TIMEOUT)
        except (OSError, TimeoutError, ValueError) as err:
            raise InputError("scheduler", scheduler, f"a reachable Dask scheduler ({err})"
                             ) from err
        cluster = None
    else:
        n = workers if workers is not None else (os.cpu_count() or 1)
        cluster = distributed.LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                           dashboard_address=None, silence_logs=40)
        client = distributed.Client(cluster)
    try:
        part_f, seq_f = client.scatter([part, sequence], broadcast=True)
        futures = {client.submit(_chunk, part_f, seq_f, lv, seed, lo, hi, options,
                                 pure=False): hi - lo for lv, lo, hi in tasks}
        for fut in distributed.as_completed(futures):
            lv, k = fut.result()
            collect(lv, k, futures[fut])
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def plot_study(result: RobustnessResult, path: str, title: str | None = None) -> None:
    """Success rate against the RMS calibration error with Wilson 95 % bars (``[plot]`` extra),
    written atomically to ``path`` (the format from its extension)."""
    from ..files import atomic_write, figure_format

    require("matplotlib", "plot", "--plot")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    x = [lv.calibration_rms for lv in result.levels]
    y = [lv.rate for lv in result.levels]
    lo = [lv.rate - lv.ci95[0] for lv in result.levels]
    hi = [lv.ci95[1] - lv.rate for lv in result.levels]
    fig, ax = plt.subplots(figsize=(5.0, 3.4))
    ax.errorbar(x, y, yerr=[lo, hi], fmt="o-", capsize=3,
                label=f"{result.engine} engine, {result.levels[0].trials} trials per level")
    ax.set_xlabel("RMS calibration error of each palm (deg)")
    ax.set_ylabel("success rate")
    ax.set_ylim(-0.02, 1.02)
    ax.grid(alpha=0.3)
    ax.set_title(title or f"{result.start} -> {result.goal}: mu {result.mu:g}, seed {result.seed}",
                 fontsize=9)
    ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    try:
        atomic_write(path, lambda tmp: fig.savefig(tmp, dpi=110, format=figure_format(path)))
    finally:
        plt.close(fig)
