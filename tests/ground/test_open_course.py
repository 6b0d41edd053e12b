"""The open course reproduces the paper's steer step through the env (docs/validation.md).

[P] Figs 7-9: third gear at its maximum speed 3.61 m/s, steer engaged, on mu 0.84:
"constant radius of about 6.0 m ... side slip about -4 deg ... roll almost -2 deg".
Through ``CVRT-CornerGear-v0`` that is gear index 2, steer left (0), full throttle
(K-1), from a settled start at 3.61 m/s in third gear. After 40 s the turn is steady,
so the env must give what :func:`tracked_env.physics.open_loop.steer_step` gives
(which engages the steer after 1 s straight: the steady turn is the same) to ~1%,
and therefore the paper's numbers within the physics tests' tolerances
(tests/physics/test_paper.py: radius 10%, side slip +-1 deg, roll +-0.5 deg).
Signs: ISO axes, a left turn has negative side slip and positive roll.
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

from tests.env_helpers import GEAR_ID
from tracked_env.physics.open_loop import SteerStep, steer_step

SPEED = 3.61  # [m/s] third gear's maximum, [P] Table 1
DURATION = 40.0  # [s]
WINDOW = 2.0  # [s] steady values: means over the final window, as steer_step's
DEG = math.pi / 180
STEER_INDEX = {+1: 0, -1: 2}  # left, right


def env_steady(mu: float, steer: int, **kwargs) -> dict:
    env = gym.make(GEAR_ID, course="open", friction=mu, **kwargs)
    k = env.unwrapped.cfg.throttle_levels
    dt = env.unwrapped.cfg.control_dt
    _, info = env.reset(seed=0, options={"initial_speed": SPEED, "gear": 3})
    assert info["speed"] == pytest.approx(SPEED)
    rows, kinds = [], set()
    for _ in range(int(round(DURATION / dt))):
        _, _, term, trunc, info = env.step(np.array([2, STEER_INDEX[steer], k - 1]))
        assert not trunc
        rows.append([info["speed"], info["yaw_rate"], info["side_slip"], info["roll"]])
        kinds.add(info["loss_of_control"])
        if term:
            break
    env.close()
    h = np.array(rows)
    last = h[-int(round(WINDOW / dt)) :]
    return {
        "steps": len(rows),
        "radius": float(np.mean(last[:, 0] / np.abs(last[:, 1]))),
        "yaw_rate": float(last[:, 1].mean()),
        "side_slip": float(last[:, 2].mean()),
        "roll": float(last[:, 3].mean()),
        "peak_side_slip": float(np.abs(h[:, 2]).max()),
        "kinds": kinds,
    }


def reference(mu: float, steer: int) -> dict:
    res = steer_step([SteerStep(SPEED, gear=3, mu=mu, steer=steer)], duration=DURATION + 1.0)
    assert np.all(res.status == 0)
    return {
        "radius": float(res.steady_radius(WINDOW)[0]),
        "side_slip": float(res.steady("side_slip", WINDOW)[0]),
        "roll": float(res.steady("roll", WINDOW)[0]),
        "peak_side_slip": float(res.peak_side_slip.max()),
    }


@pytest.fixture(scope="module")
def high_left():
    return env_steady(0.84, +1)


def test_runs_the_whole_manoeuvre_in_control(high_left):
    assert high_left["steps"] == int(DURATION / 0.1)
    assert high_left["kinds"] == {None}
    assert high_left["yaw_rate"] > 0  # left turn


def test_equals_the_physics_steer_step(high_left):
    ref = reference(0.84, +1)
    for k in ("radius", "side_slip", "roll"):
        assert high_left[k] == pytest.approx(ref[k], rel=0.01), k


def test_matches_the_paper(high_left):
    assert high_left["radius"] == pytest.approx(6.0, rel=0.10)
    assert high_left["side_slip"] < 0 and high_left["roll"] > 0  # ISO signs, left turn
    assert abs(high_left["side_slip"]) == pytest.approx(4.0 * DEG, abs=1.0 * DEG)
    assert abs(high_left["roll"]) == pytest.approx(2.0 * DEG, abs=0.5 * DEG)


def test_right_steer_mirrors_left(high_left):
    right = env_steady(0.84, -1)
    assert right["radius"] == pytest.approx(high_left["radius"], rel=1e-6)
    assert right["side_slip"] == pytest.approx(-high_left["side_slip"], rel=1e-6)
    assert right["roll"] == pytest.approx(-high_left["roll"], rel=1e-6)
    assert right["yaw_rate"] < 0


def test_low_friction_case_spins_out_and_matches_steer_step():
    """[P] mu 0.17: side slip peaks near 70 deg, far beyond the 30 deg spin-out
    limit. With termination on, the episode ends in a spin-out; with it off the run
    goes on to the same steady turn as the physics (radius almost 4 m)."""
    ended = env_steady(0.17, +1)
    assert ended["kinds"] == {None, "spin_out"}
    assert ended["steps"] < 100
    kept = env_steady(0.17, +1, terminate_on_loss_of_control=False)
    ref = reference(0.17, +1)
    assert kept["steps"] == int(DURATION / 0.1)
    assert kept["radius"] == pytest.approx(ref["radius"], rel=0.01)
    assert kept["side_slip"] == pytest.approx(ref["side_slip"], rel=0.01)
    assert kept["roll"] == pytest.approx(ref["roll"], rel=0.02)
    assert kept["radius"] == pytest.approx(4.0, rel=0.10)
