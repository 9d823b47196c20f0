"""A point mass on the rotating palms (eq. 6.21-6.23 of the thesis), its hinge transfer, the
worked example of Sec. 6.2.2 and the palm-speed limit of a tilt step (Fig. 6.5's question)."""

from __future__ import annotations

import math

import pytest
from scipy.optimize import brentq

from quasistatic import InputError, builtin_part
from quasistatic.dynamics import (
    TRANSFER_MODELS,
    WORKED_EXAMPLE,
    hinge_transfer_speed,
    max_palm_speed,
    rotating_palm,
    tilt_step_holds,
    tumble_barrier,
    worked_example,
)

PHI = math.pi / 2 + math.atan(2.0 / 3.0)
G = 98.0
MU = 0.2
E = 0.1
S0 = 5.0

#: The integrator runs at rtol 1e-10; closed forms are evaluated in double precision. 1e-6 (cm,
#: s, cm/s) leaves four orders of magnitude for the event location and the phase restarts.
CLOSED_FORM = 1e-6

#: "about N cm" in the thesis: a whole-centimetre figure, i.e. +-0.5 cm.
ABOUT_CM = 0.5

#: The thesis's "almost 6" and "about 5" (omega = -2, -1) are ~0.6 cm above what this model
#: gives (5.3 and 4.4 cm, confirmed by the closed-form sub-cases below). Documented disagreement
#: (notes/dynamics.md): the model is at most this far BELOW the thesis's figure.
THESIS_GAP_CM = 0.8


def _expected_out(u, model):
    a = math.pi - PHI  # the angle between the incoming velocity and the new palm
    vt, vn = u * math.cos(a), u * math.sin(a)
    return {
        "tangential": vt,
        "energy": math.hypot(vt, E * vn),
        "coulomb": max(vt - MU * (1 + E) * vn, 0.0),
        "speed": u,
    }[model]


@pytest.mark.parametrize("model", TRANSFER_MODELS)
def test_static_palms_closed_form(model):
    # palms already tilted (left palm at pi - phi, right horizontal), no rotation: slide down,
    # transfer, slide out on the horizontal right palm; everything in closed form.
    r = rotating_palm(
        -1.0,
        opening=PHI,
        distance=S0,
        tilt=0.0,
        theta0=PHI - math.pi,
        wait=20.0,
        mu=MU,
        restitution=E,
        gravity=G,
        transfer=model,
    )
    a = G * (math.sin(PHI) + MU * math.cos(PHI))  # inward deceleration-free slide, cm/s^2
    u = math.sqrt(2 * a * S0)
    t_hinge = math.sqrt(2 * S0 / a)
    (tr,) = r.transfers
    assert tr.time == pytest.approx(t_hinge, abs=CLOSED_FORM)
    assert tr.speed_in == pytest.approx(u, abs=CLOSED_FORM)
    out = _expected_out(u, model)
    assert tr.speed_out == pytest.approx(out, abs=CLOSED_FORM)
    assert r.final_palm == "right" and r.at_rest and not r.contact_lost
    assert r.final_distance == pytest.approx(out**2 / (2 * MU * G), abs=CLOSED_FORM)


def test_frictionless_rotating_palm_closed_form():
    # mu = 0: s'' = w^2 s + g sin(w t) on the left palm (linear): s = A cosh + B sinh - K sin.
    w = -2.0
    t_tilt = (math.pi - PHI) / abs(w)
    k = G / (2 * w * w)

    def s(t):
        return S0 * math.cosh(w * t) + k * math.sinh(w * t) - k * math.sin(w * t)

    def sd(t):
        return w * (S0 * math.sinh(w * t) + k * math.cosh(w * t) - k * math.cos(w * t))

    r = rotating_palm(w, opening=PHI, distance=S0, mu=0.0, restitution=E, gravity=G, wait=0.5)
    first = r.transfers[0]
    if s(t_tilt) > 0:  # after the stop: constant acceleration g sin(w T) along -s
        s1, v1, acc = s(t_tilt), sd(t_tilt), G * math.sin(w * t_tilt)
        dt = (-v1 - math.sqrt(v1 * v1 - 2 * acc * s1)) / acc
        t_hit, u = t_tilt + dt, -(v1 + acc * dt)
    else:
        t_hit = brentq(s, 1e-9, t_tilt)
        u = -sd(t_hit)
    assert first.time == pytest.approx(t_hit, abs=CLOSED_FORM)
    assert first.speed_in == pytest.approx(u, abs=CLOSED_FORM)


def test_frictional_slip_phase_closed_form_and_stick_end():
    # omega = -1: the mass sticks, slips inwards (d = -1) and reaches the hinge before the palms
    # stop. That slip obeys s'' + 2 mu w s' - w^2 s = g sin(w t) + mu g cos(w t) (linear).
    w = -1.0
    r = worked_example(w, "energy")
    stick, slip = r.phases[0], r.phases[1]
    assert (stick.mode, stick.end, slip.mode, slip.end) == ("stick", "slip", "slip", "hinge")
    # the stick ends where the inward pull reaches the friction bound (s w^2 + g sin = -mu g cos)
    t1 = brentq(lambda t: S0 * w * w + G * math.sin(w * t) + MU * G * math.cos(w * t), 0, 1.5)
    assert stick.t_end == pytest.approx(t1, abs=CLOSED_FORM)
    # particular solution P sin(wt) + Q cos(wt): -2w^2 (P + mu Q) = g, 2 w^2 (mu P - Q) = mu g
    c = 2 * w * w
    p_ = -G * (1 - MU * MU) / (c * (1 + MU * MU))
    q_ = -2 * MU * G / (c * (1 + MU * MU))
    disc = math.sqrt((MU * w) ** 2 + w * w)
    r1, r2 = -MU * w + disc, -MU * w - disc

    def part(t):
        return p_ * math.sin(w * t) + q_ * math.cos(w * t)

    def dpart(t):
        return w * (p_ * math.cos(w * t) - q_ * math.sin(w * t))

    # homogeneous C1 e^{r1 (t - t1)} + C2 e^{r2 (t - t1)} from s(t1) = S0, s'(t1) = 0
    h0, h1 = S0 - part(t1), -dpart(t1)
    c2 = (h1 - r1 * h0) / (r2 - r1)
    c1 = h0 - c2

    def s(t):
        return c1 * math.exp(r1 * (t - t1)) + c2 * math.exp(r2 * (t - t1)) + part(t)

    def sd(t):
        return c1 * r1 * math.exp(r1 * (t - t1)) + c2 * r2 * math.exp(r2 * (t - t1)) + dpart(t)

    t_hit = brentq(s, t1 + 1e-6, r.tilt_duration)
    assert slip.t_end == pytest.approx(t_hit, abs=CLOSED_FORM)
    assert r.transfers[0].speed_in == pytest.approx(-sd(t_hit), abs=CLOSED_FORM)
    # after the palms stop the right palm is horizontal: work-energy mu g (s_end - s) = v^2 / 2
    stop = next(p for p in r.phases if p.end == "palms-stop")
    assert stop.palm == "right"
    assert r.final_distance - stop.s_end == pytest.approx(
        stop.speed_end**2 / (2 * MU * G), abs=CLOSED_FORM
    )


def test_worked_example_which_model_gives_which_numbers():
    d = {m: [worked_example(w, m) for w in (-2.0, -1.0, -0.5)] for m in TRANSFER_MODELS}
    for m in ("tangential", "energy"):
        r2, r1, r05 = d[m]
        for r in (r2, r1, r05):
            assert r.final_palm == "right" and r.at_rest and not r.contact_lost
            assert len(r.transfers) == 1
        # "about 1" cm at -0.5 rad/s: reproduced
        assert abs(r05.final_distance - 1.0) <= ABOUT_CM
        # "almost 6" and "about 5": the model is below, by less than THESIS_GAP_CM
        assert 0 < 6.0 - r2.final_distance <= THESIS_GAP_CM
        assert 0 < 5.0 - r1.final_distance <= THESIS_GAP_CM
        assert r2.final_distance > r1.final_distance > r05.final_distance
    # the energy model keeps the rebound's energy: always a little further than tangential
    for a, b in zip(d["energy"], d["tangential"], strict=True):
        assert a.final_distance > b.final_distance
    # Coulomb friction in the impact halves the distances; the lossless bound overshoots
    assert all(r.final_distance < 2.5 for r in d["coulomb"])
    assert all(r.final_distance > 3.5 for r in d["speed"])
    assert not d["speed"][0].at_rest  # still sliding after the 1 s wait


def test_hinge_transfer_speed_formulas_and_acute_cone():
    out, vt, vn, ratio = hinge_transfer_speed(2.0, PHI, E, MU, "energy")
    alpha = PHI - math.pi / 2  # eq. (6.3)'s angle for this opening: atan(2/3)
    assert ratio == pytest.approx(math.sin(alpha) ** 2 + E * E * math.cos(alpha) ** 2)
    assert out == pytest.approx(2.0 * math.sqrt(ratio))
    assert math.hypot(vt, vn) == pytest.approx(2.0)
    # acute cone: the velocity points into the corner, the mass stops there for every model
    for m in TRANSFER_MODELS:
        assert hinge_transfer_speed(2.0, 1.2, E, MU, m)[0] == 0.0


def test_slow_tilt_ends_in_the_hinge_corner_and_elastic_run_bounces():
    r = rotating_palm(-0.5, opening=1.2, distance=S0, mu=MU, restitution=E, gravity=G)
    assert r.at_hinge and r.at_rest and r.final_distance == 0.0
    # frictionless, lossless transfers: energy is not dissipated, the mass never rests
    r = rotating_palm(
        -1.0,
        opening=PHI,
        distance=S0,
        tilt=0.0,
        theta0=PHI - math.pi,
        wait=1.0,
        mu=0.0,
        restitution=1.0,
        gravity=G,
        transfer="speed",
    )
    assert not r.at_rest and r.final_palm == "right"
    assert r.final_speed == pytest.approx(math.sqrt(2 * G * math.sin(PHI) * S0), rel=1e-9)


def test_centrifugal_throw_and_palm_length():
    r = worked_example(-12.0, palm_length=10.0)
    assert r.off_palm and r.final_palm == "left" and r.final_distance == 10.0
    assert not r.to_dict()["at_rest"]


def test_speed_limit_brackets_the_tumbling_threshold():
    # the thesis's 6 x 4 cm rectangle (|CG - vertex| = sqrt 13 as in Sec. 6.1) on its long edge
    rect = builtin_part("rectangle-3x2").transformed(scale=2.0)
    barrier = tumble_barrier(rect, 0, 1, gravity=G)
    assert barrier == pytest.approx(G * (math.sqrt(13) - 2))
    lim = max_palm_speed(1.0, barrier=barrier, speed_min=0.2, speed_max=2.0, grid=4, tol=0.01)
    assert lim.bounded and lim.failure == "tumbles"
    ok = tilt_step_holds(lim.max_speed, 1.0, barrier=barrier)
    bad = tilt_step_holds(lim.max_speed + 0.01, 1.0, barrier=barrier)
    assert ok.holds and not bad.holds and bad.failure == "tumbles"
    assert ok.kept_energy <= barrier < bad.kept_energy
    # e = 0.1 keeps less energy at the same speed: the step still holds there
    assert tilt_step_holds(lim.max_speed + 0.01, 0.1, barrier=barrier).holds
    assert lim.to_dict()["max_speed"] == lim.max_speed


@pytest.mark.parametrize(
    ("kw", "field"),
    [
        ({"omega": 0.0}, "omega"),
        ({"opening": 0.0}, "opening"),
        ({"opening": 4.0}, "opening"),
        ({"distance": -1.0}, "distance"),
        ({"mu": -0.1}, "mu"),
        ({"restitution": 2.0}, "restitution"),
        ({"gravity": 0.0}, "gravity"),
        ({"transfer": "sticky"}, "transfer"),
        ({"start_palm": "top"}, "start_palm"),
        ({"wait": -1.0}, "wait"),
        ({"tilt": -0.1}, "tilt"),
        ({"palm_length": 2.0}, "palm_length"),
    ],
)
def test_bad_input_names_the_field(kw, field):
    params = {"omega": -1.0, **WORKED_EXAMPLE, **kw}
    omega = params.pop("omega")
    with pytest.raises(InputError) as info:
        rotating_palm(omega, **params)
    assert info.value.field == field


def test_speed_limit_bad_input():
    with pytest.raises(InputError) as info:
        max_palm_speed(0.5, barrier=-1.0)
    assert info.value.field == "barrier"
    with pytest.raises(InputError) as info:
        max_palm_speed(0.5, barrier=1.0, speed_min=2.0, speed_max=1.0)
    assert info.value.field == "speed_max"
