"""Monte Carlo robustness studies (quasistatic.dynamics.robustness) and the ``robustness``
command: Wilson intervals, the calibration error model, reproducibility by seed with 1 or 2
Dask workers, the JSON contract and bad input."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from quasistatic.cli import main
from quasistatic.dynamics.robustness import (
    LEFT_RANGE_DEG,
    RIGHT_RANGE_DEG,
    DeviceErrors,
    actual_path,
    draw_errors,
    robustness_study,
    run_trial,
    wilson_interval,
)
from quasistatic.dynamics.sequence import sequence_from_plan
from quasistatic.errors import InputError
from quasistatic.palms.plan import plan
from quasistatic.part import builtin_part

RECT = builtin_part("rectangle-3x2")
SEQ = sequence_from_plan(plan(RECT, "0:left", "3:any"), RECT)

#: Published 95 % Wilson intervals are given to 4 decimals.
TABLE_TOL = 5e-5


def run(argv, capsys):
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("k,n,lo,hi", [
    (0, 10, 0.0, 0.2775),       # Wilson (1927) / Newcombe (1998) Table I
    (10, 10, 0.7225, 1.0),
    (5, 10, 0.2366, 0.7634),
    (81, 263, 0.2553, 0.3662),  # Newcombe's example 81/263
    (1, 29, 0.0061, 0.1718),    # 1/29
])
def test_wilson_interval_known_values(k, n, lo, hi):
    a, b = wilson_interval(k, n)
    assert a == pytest.approx(lo, abs=TABLE_TOL) and b == pytest.approx(hi, abs=TABLE_TOL)


def test_wilson_interval_symmetry_and_bad_input():
    for k in range(11):
        a, b = wilson_interval(k, 10)
        c, d = wilson_interval(10 - k, 10)
        assert a == pytest.approx(1 - d, abs=1e-15) and b == pytest.approx(1 - c, abs=1e-15)
        assert a <= k / 10 <= b
    for k, n in ((1, 0), (-1, 5), (6, 5), (1.5, 5), (True, 5)):
        with pytest.raises(InputError):
            wilson_interval(k, n)


def test_every_palm_gets_exactly_the_rms_level():
    """RMS over the palm's range of the affine error o + g (psi - mid) is sqrt(o^2 + g^2 L^2/12):
    checked against a dense average for each drawn calibration."""
    rng = np.random.default_rng(3)
    for sigma in (0.5, 5.0, 13.9):
        e, _ = draw_errors(rng, RECT, sigma, mu=0.2, speed=1.0)
        for palm, (a, b) in (("left", LEFT_RANGE_DEG), ("right", RIGHT_RANGE_DEG)):
            psi = np.radians(np.linspace(a, b, 200001))
            err = np.array([e.palm(palm, p) for p in psi[::100]]) - psi[::100]
            rms = math.degrees(math.sqrt(np.mean(err ** 2)))
            assert rms == pytest.approx(sigma, rel=1e-3)  # grid of 2001 points: O(1/n) error


def test_zero_error_trials_follow_the_validated_plan():
    assert all(run_trial(RECT, SEQ, 0.0, seed=5, trial=t) for t in range(5))


def test_actual_path_clamps_within_friction_and_loses_beyond():
    # the left palm 5 deg past the horizontal at the start of the plan
    over = DeviceErrors(math.radians(5.0), 0.0, 0.0, 0.0, (0.0, 0.0), 0.2, 1.0)
    ctrl = [SEQ.steps[0].start, SEQ.steps[0].end]
    path = actual_path(over, ctrl)
    assert path is not None and len(path) == 3      # start (clamped), crossing, end
    phi0, beta0 = path[0]
    assert 0.5 * (math.pi + phi0) + beta0 == pytest.approx(math.pi, abs=1e-12)  # held flat
    frictionless = DeviceErrors(math.radians(5.0), 0.0, 0.0, 0.0, (0.0, 0.0), 0.05, 1.0)
    assert actual_path(frictionless, ctrl) is None   # atan(0.05) = 2.9 deg < 5 deg: slides off
    exact = DeviceErrors(0.0, 0.0, 0.0, 0.0, (0.0, 0.0), 0.0, 1.0)
    got = actual_path(exact, ctrl)
    assert np.allclose(got, ctrl, rtol=0.0, atol=1e-12)  # round-off of psi -> (phi, beta)


def test_same_seed_same_numbers_in_process_and_on_1_or_2_workers():
    kw = dict(seed=11, mu=0.2)
    serial = robustness_study(RECT, SEQ, 30, [0.0, 3.0, 9.0], workers=0, **kw)
    one = robustness_study(RECT, SEQ, 30, [0.0, 3.0, 9.0], workers=1, **kw)
    two = robustness_study(RECT, SEQ, 30, [0.0, 3.0, 9.0], workers=2, **kw)
    assert serial.to_dict() == one.to_dict() == two.to_dict()
    assert serial.levels[0].successes == 30           # no error: the validated plan succeeds
    other = robustness_study(RECT, SEQ, 30, [9.0], workers=0, seed=12, mu=0.2)
    # a level's trials depend on (seed, level, trial) only, not on the other levels listed
    assert robustness_study(RECT, SEQ, 30, [9.0], workers=0, **kw).levels[0] == \
        serial.levels[2]
    assert other.seed == 12


def test_success_falls_with_the_calibration_error():
    r = robustness_study(RECT, SEQ, 60, [0.0, 12.0], workers=0, seed=1)
    assert r.levels[0].rate == 1.0 and r.levels[1].rate < 0.5


def test_mujoco_engine_trials_at_zero_error_succeed():
    r = robustness_study(RECT, SEQ, 2, [0.0], engine="mujoco", workers=0, seed=0, mu=0.0)
    assert r.engine == "mujoco" and r.levels[0].successes == 2


def test_robustness_json_contract_and_plot(capsys, tmp_path):
    png = tmp_path / "rob.png"
    code, out, err = run(["robustness", "rectangle-3x2", "--start", "0:left", "--goal", "3:left",
                          "--trials", "10", "--calibration-rms", "0", "6", "--workers", "0",
                          "--seed", "4", "--json", "--plot", str(png)], capsys)
    assert code == 0 and err == ""
    doc = json.loads(out)
    assert set(doc) == {"levels", "engine", "seed", "parameters"} and doc["engine"] == "model"
    assert doc["seed"] == 4
    for lv in doc["levels"]:
        assert set(lv) == {"calibration_rms", "trials", "successes", "rate", "ci95"}
        assert lv["trials"] == 10 and lv["rate"] == lv["successes"] / 10
        assert lv["ci95"] == list(wilson_interval(lv["successes"], 10))
    assert [lv["calibration_rms"] for lv in doc["levels"]] == [0.0, 6.0]
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    code, text, _ = run(["robustness", "rectangle-3x2", "--start", "0:left", "--goal", "3:left",
                         "--trials", "10", "--calibration-rms", "0", "--workers", "0"], capsys)
    assert code == 0 and "95% interval (Wilson)" in text


@pytest.mark.parametrize("extra", [
    [],                                                       # --trials and levels missing
    ["--trials", "0", "--calibration-rms", "1"],
    ["--trials", "5"],
    ["--trials", "5", "--calibration-rms", "-1"],
    ["--trials", "5", "--calibration-rms", "nan"],
    ["--trials", "5", "--calibration-rms", "1", "--engine", "bullet"],
    ["--trials", "5", "--calibration-rms", "1", "--seed", "-3"],
    ["--trials", "5", "--calibration-rms", "1", "--mu", "-0.1"],
    ["--trials", "5", "--calibration-rms", "1", "--workers", "-1"],
    ["--trials", "5", "--calibration-rms", "1", "--cg-error", "2"],
    ["--trials", "x", "--calibration-rms", "1"],
    ["--trials", "1000000000", "--calibration-rms", "1"],       # beyond MAX_TRIALS: no endless run
    ["--trials", "5", "--calibration-rms", *["1"] * 101],       # beyond MAX_LEVELS
])
def test_robustness_bad_input_is_one_line_exit_2(extra, capsys):
    code, out, err = run(["robustness", "rectangle-3x2", "--start", "0:left", "--goal", "3:left",
                          "--workers", "0"] + extra, capsys)
    assert code == 2 and out == "" and len(err.strip().splitlines()) == 1


def test_unreachable_scheduler_is_one_line_exit_2(capsys):
    code, out, err = run(["robustness", "rectangle-3x2", "--start", "0:left", "--goal", "3:left",
                          "--trials", "2", "--calibration-rms", "0", "--scheduler",
                          "tcp://127.0.0.1:9"], capsys)
    assert code == 2 and out == "" and len(err.strip().splitlines()) == 1
    assert "scheduler" in err


def test_study_size_limits_name_the_constant():
    from quasistatic.dynamics.robustness import MAX_LEVELS, MAX_TRIALS

    with pytest.raises(InputError, match="MAX_TRIALS"):
        robustness_study(RECT, SEQ, MAX_TRIALS + 1, [1.0], workers=0)
    with pytest.raises(InputError, match="MAX_LEVELS"):
        robustness_study(RECT, SEQ, 5, [1.0] * (MAX_LEVELS + 1), workers=0)


def test_an_empty_plan_succeeds_in_every_trial(capsys):
    """Start = goal: the plan has no step, the device does not move the part, and every trial
    ends in the goal whatever the errors; the CLI reports it like any other study."""
    empty = sequence_from_plan(plan(RECT, "0:left", "0:left"), RECT)
    errors = draw_errors(np.random.default_rng(0), RECT, 9.0, mu=0.2, speed=1.0)[0]
    assert empty.steps == () and actual_path(errors, []) == []
    r = robustness_study(RECT, empty, 5, [0.0, 9.0], workers=0, seed=3)
    assert [lv.successes for lv in r.levels] == [5, 5]
    code, out, err = run(["robustness", "square", "--start", "1:right", "--goal", "1:right",
                          "--trials", "3", "--calibration-rms", "6", "--workers", "0", "--json"],
                         capsys)
    assert code == 0 and err == ""
    assert [lv["successes"] for lv in json.loads(out)["levels"]] == [3]
