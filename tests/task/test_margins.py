"""The running margins (tracked_env.task.margins) by hand, and in the envs: the final
info's margins are the episode's extremes of what each step's info shows, a negative
cone clearance is exactly a struck cone, and agents.evaluate keeps them."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

from agents import load_driver, run_episodes
from tests.env_helpers import LANE_CHANGE_ID, TRACKS_ID
from tracked_env import ground as C
from tracked_env.config import make_config
from tracked_env.physics import layout as L
from tracked_env.task.gates import ConeMargins
from tracked_env.task.margins import fresh_margins, rms_lateral_error, step_margins

EVENTS = make_config("tracks").events  # spin-out above 1 m/s


def _step(m, e, speed, peak_slip, cone=None, ok=True):
    n = len(e)
    states, outputs = np.zeros((n, L.NX)), np.zeros((n, L.NOUT))
    states[:, L.U] = speed
    outputs[:, L.PEAK_SIDE_SLIP] = peak_slip
    outputs[:, L.STATUS] = np.where(ok, L.STATUS_OK, L.STATUS_NONFINITE)
    return step_margins(m, np.asarray(e, dtype=float), states, outputs, cone, EVENTS)


def _cone(clearance, per_gate):
    c = np.array(clearance, dtype=float)
    return ConeMargins(c < 0, c, np.array(per_gate, dtype=float))


def test_the_margins_are_running_extremes_by_hand():
    inf, g = math.inf, C.MAX_GATES
    m = fresh_margins(2)
    assert (m.cone_clearance == inf).all() and (rms_lateral_error(m) == 0).all()
    gate = lambda *v: [*v, *[inf] * (g - len(v))]  # noqa: E731
    # step 1: vehicle 0 in gate 0 with 0.3 m to spare, vehicle 1 on open ground
    m = _step(m, [0.5, -1.0], [5.0, 0.5], [0.2, 0.9], _cone([0.3, inf], [gate(0.3), gate()]))
    # step 2: vehicle 0 deeper in gate 0 (0.1 m), vehicle 1 strikes gate 1 by 0.05 m
    m = _step(m, [-0.2, 2.0], [5.0, 3.0], [0.1, 0.4], _cone([0.1, -0.05],
              [gate(0.1), gate(inf, -0.05)]))  # fmt: skip
    # step 3: both past the gates, vehicle 0 failing numerically (counts for nothing)
    m = _step(m, [9.0, 1.0], [5.0, 3.0], [3.0, 0.1], _cone([inf, inf], [gate(), gate()]),
              ok=[False, True])  # fmt: skip
    assert m.cone_clearance.tolist() == [0.1, -0.05]
    assert m.gate_clearance[0].tolist() == gate(0.1)
    assert m.gate_clearance[1].tolist() == gate(inf, -0.05)
    assert m.peak_lateral_error.tolist() == [0.5, 2.0]
    assert m.steps.tolist() == [2, 3]
    np.testing.assert_allclose(rms_lateral_error(m), [math.sqrt((0.25 + 0.04) / 2),
                               math.sqrt((1 + 4 + 1) / 3)], rtol=1e-15)  # fmt: skip
    # vehicle 1's 0.9 rad came at 0.5 m/s, below the spin-out rule's 1 m/s: not counted
    assert m.peak_side_slip.tolist() == [0.2, 0.4]


def _drive(env_id, seed, **kw):
    env = gym.make(env_id, **kw)
    obs, info = env.reset(seed=seed)
    driver = load_driver("path", env.unwrapped)
    infos = [info]
    while True:
        action, _ = driver.predict(obs, deterministic=True)
        obs, _, term, trunc, info = env.step(action)
        infos.append(info)
        if term or trunc:
            env.close()
            return infos


@pytest.mark.parametrize(("env_id", "kw"), [(LANE_CHANGE_ID, {}), (TRACKS_ID, {"friction": 0.3})])
def test_the_final_info_holds_the_episodes_extremes(env_id, kw):
    for seed in range(3):
        infos = _drive(env_id, seed, **kw)
        last, steps = infos[-1], infos[1:]
        e = np.array([i["lateral_error"] for i in steps])
        assert last["peak_lateral_error"] == np.abs(e).max()
        assert last["rms_lateral_error"] == pytest.approx(np.sqrt(np.mean(e**2)), rel=1e-12)
        assert last["cone_clearance"] == min(i["cone_clearance"] for i in infos)
        struck = any(i["cone_strike"] for i in steps)
        assert (last["cone_clearance"] < 0) == struck
        if env_id == TRACKS_ID:
            assert last["cone_clearance"] == math.inf  # no gates: nothing to clear
        else:
            assert math.isfinite(last["cone_clearance"])
            assert last["gate_clearance"].min() == last["cone_clearance"]
        # never above the spin-out threshold unless it spun out
        spun = last["loss_of_control"] == "spin_out"
        assert (last["side_slip_ratio"] > 1) == spun


def test_evaluate_keeps_the_final_margins():
    infos = _drive(LANE_CHANGE_ID, 5)
    (o,) = run_episodes("path", LANE_CHANGE_ID, [5])
    last = infos[-1]
    assert o.cone_clearance == last["cone_clearance"]
    assert o.gate_clearance == tuple(g if math.isfinite(g) else math.nan
                                     for g in last["gate_clearance"])  # fmt: skip
    assert o.peak_lateral_error == last["peak_lateral_error"]
    assert o.rms_lateral_error == last["rms_lateral_error"]
    assert o.side_slip_ratio == last["side_slip_ratio"]
    assert o.first_failure == last["failure"]
    assert o.end == ("cone_strike" if last["cone_strike"] else "success")


def test_the_margins_kernel_is_its_numpy_twin_to_the_bit():
    """``step_margins`` (one kernel) against the same arithmetic in NumPy, on a random
    batch with failed steps, slow vehicles, NaN outputs and gates not reached."""
    from tracked_env import ground
    from tracked_env.physics import layout as L
    from tracked_env.task.gates import ConeMargins
    from tracked_env.task.margins import Margins, step_margins

    rng = np.random.default_rng(7)
    n, g = 64, ground.MAX_GATES
    m = Margins(
        np.where(rng.random(n) < 0.3, np.inf, rng.normal(0.2, 0.1, n)),
        np.where(rng.random((n, g)) < 0.5, np.inf, rng.normal(0.2, 0.1, (n, g))),
        rng.random(n),
        rng.random(n) * 10,
        rng.integers(0, 100, n),
        rng.random(n) * 0.3,
    )
    states = rng.normal(0, 2, (n, L.NX))
    outputs = rng.normal(0, 0.2, (n, L.NOUT))
    outputs[:, L.STATUS] = np.where(rng.random(n) < 0.2, L.STATUS_OK + 1, L.STATUS_OK)
    outputs[rng.random(n) < 0.1, L.PEAK_SIDE_SLIP] = np.nan
    e = rng.normal(0, 0.5, n)
    cone = ConeMargins(rng.random(n) < 0.1, rng.normal(0.1, 0.1, n), rng.normal(0.1, 0.1, (n, g)))

    class Events:
        spin_out_min_speed = 2.0

    for c in (cone, None):
        got = step_margins(m, e, states, outputs, c, Events)
        ok = outputs[:, L.STATUS] == L.STATUS_OK
        fast = np.hypot(states[:, L.U], states[:, L.V]) > Events.spin_out_min_speed
        slip = np.where(ok & fast, outputs[:, L.PEAK_SIDE_SLIP], 0.0)
        ee = np.where(ok, np.abs(e), np.nan)
        want = Margins(
            m.cone_clearance if c is None else np.minimum(m.cone_clearance, c.clearance),
            m.gate_clearance if c is None else np.minimum(m.gate_clearance, c.per_gate),
            np.fmax(m.peak_lateral_error, ee),
            m.lateral_error_sq + np.where(ok, ee, 0.0) ** 2,
            m.steps + ok,
            np.fmax(m.peak_side_slip, slip),
        )
        for name, a, b in zip(Margins._fields, got, want, strict=True):
            assert a.dtype == b.dtype and a.tobytes() == b.tobytes(), name
