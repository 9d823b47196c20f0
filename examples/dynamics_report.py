"""The numbers of notes/dynamics.md: the worked example of Sec. 6.2.2 and the palm-speed table.

Run:  .venv/bin/python examples/dynamics_report.py [--quick]

(a) the worked example (opening pi/2 + atan(2/3), q_x = -5 cm, e = 0.1, mu = 0.2, g = 98 cm/s^2,
    tilt by pi - phi, wait 1 s) at omega = -2, -1, -0.5 rad/s for every hinge-transfer model:
    where the mass ends on the right palm, whether it is at rest, the speed reaching the hinge;
(b) the instantaneous-tilt bound (static palms, closed form) for each model;
(c) eq. (6.5)'s percent of kinetic energy kept against alpha and e (the lost Fig. 6.4);
(d) the largest palm speed of the tilt step against e (Fig. 6.5's question), for the 6 x 4 cm
    rectangle of Sec. 6.1 (|CG - vertex| = sqrt 13 cm) resting on its long edge.
``--quick`` does (a), (b), (c) and three values of e on a coarse grid (a few seconds).
"""

from __future__ import annotations

import argparse
import math

from quasistatic import builtin_part
from quasistatic.dynamics import (
    TRANSFER_MODELS,
    WORKED_EXAMPLE,
    hinge_transfer_speed,
    kinetic_energy_ratio,
    speed_limit_table,
    tumble_barrier,
    worked_example,
)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="a few seconds: coarse speed table")
    args = ap.parse_args()

    print("(a) worked example, final distance on the right palm (cm); * = still sliding")
    print(f"{'model':<11}" + "".join(f"{f'omega={w:g}':>14}" for w in (-2, -1, -0.5)))
    for model in TRANSFER_MODELS:
        cells = []
        for w in (-2.0, -1.0, -0.5):
            r = worked_example(w, model)
            mark = "" if r.at_rest else "*"
            cells.append(f"{r.final_distance:.2f}{mark} ({r.transfers[0].speed_in:.1f})")
        print(f"{model:<11}" + "".join(f"{c:>14}" for c in cells))
    print("    (in parentheses: the speed reaching the hinge, cm/s)")
    print("    phases of the 'energy' runs (Fig. 6.7's radial motion): palm mode t0-t1 s0->s1 end")
    for w in (-2.0, -1.0, -0.5):
        r = worked_example(w, "energy")
        print(f"    omega = {w:g}: tilt lasts {r.tilt_duration:.3f} s")
        for p in r.phases:
            print(
                f"      {p.palm:<5} {p.mode:<5} {p.t_start:6.3f}-{p.t_end:6.3f} s"
                f"  {p.s_start:6.3f} -> {p.s_end:6.3f} cm  ({p.speed_end:+7.2f} cm/s)  {p.end}"
            )

    phi, s0 = WORKED_EXAMPLE["opening"], WORKED_EXAMPLE["distance"]
    mu, e, g = WORKED_EXAMPLE["mu"], WORKED_EXAMPLE["restitution"], WORKED_EXAMPLE["gravity"]
    u = math.sqrt(2 * g * (math.sin(phi) + mu * math.cos(phi)) * s0)
    print(f"(b) instantaneous tilt (static palms): hinge speed {u:.2f} cm/s")
    for model in TRANSFER_MODELS:
        out = hinge_transfer_speed(u, phi, e, mu, model)[0]
        print(f"    {model:<11} {out**2 / (2 * mu * g):.2f} cm")

    print("(c) eq. (6.5): percent of the kinetic energy kept by one bounce (Fig. 6.4)")
    restitutions = (0.0, 0.1, 0.3, 0.5, 0.7, 1.0)
    print("    alpha(deg)" + "".join(f"{f'e={x:g}':>8}" for x in restitutions))
    for deg in (0, 15, 30, 33.69, 45, 60, 75, 90):
        a = math.radians(deg)
        cells = "".join(f"{100 * kinetic_energy_ratio(a, x):8.1f}" for x in restitutions)
        print(f"    {deg:>10g}{cells}")

    rect = builtin_part("rectangle-3x2").transformed(scale=2.0)
    barrier = tumble_barrier(rect, 0, 1, gravity=g)
    es = (0.0, 0.5, 1.0) if args.quick else tuple(i / 10 for i in range(11))
    kw = {"grid": 8, "tol": 0.01} if args.quick else {}
    print(
        f"(d) largest palm speed of the tilt step, barrier g (sqrt 13 - 2) = {barrier:.1f}"
        " cm^2/s^2 (transfer 'energy', wait 10 s)"
    )
    print(f"    {'e':>4} {'max |omega| (rad/s)':>20}  failure above it")
    for lim in speed_limit_table(es, barrier=barrier, **kw):
        ms = "none" if lim.max_speed is None else f"{lim.max_speed:.3f}"
        more = "" if lim.bounded else " (no failure up to speed_max)"
        print(f"    {lim.restitution:>4.1f} {ms:>20}  {lim.failure}{more}")


if __name__ == "__main__":
    main()
