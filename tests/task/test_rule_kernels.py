"""The task's numba kernels against slow, obvious NumPy twins, to the bit.

Each twin below is the NumPy code the kernel replaced (the rules as they were written
before the single env's speed work): the loss of control, the step's outcome, the
reward's terms and their sum, the observation's gather, the ``info`` block and row,
the action mapping and the steer laws. On random batches that reach every branch
(each branch's count is asserted, so no comparison passes vacuously), the kernel's
arrays equal the twin's with ``array_equal`` and the same signs of zero: episodes are
the same floats whichever runs them.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from tracked_env import ground as C
from tracked_env.config import make_config
from tracked_env.envs.common import info_rows
from tracked_env.physics import layout as L
from tracked_env.physics.driveline import differential_speeds_unchecked, variable_steer_speeds
from tracked_env.task import (
    REWARD_TERMS,
    EpisodeState,
    RewardTerms,
    batch_info,
    judge_step,
    observation_rows,
    observe,
    reward_terms,
)
from tracked_env.task.actions import command, gear_arrays, steer_fractions
from tracked_env.task.info import info_blocks
from tracked_env.task.loss_of_control import LOC_KINDS, loss_of_control
from tracked_env.task.margins import Margins
from tracked_env.task.observation import ObsPlan, ObsRow
from tracked_env.task.state import objects

CFG = make_config("tracks")
N = 4000  # vehicles per random batch: every branch many times over


def same(a, b) -> bool:
    """Equal arrays of one dtype and shape, float zeros of the same sign too."""
    a, b = np.asarray(a), np.asarray(b)
    if a.dtype != b.dtype or a.shape != b.shape:
        return False
    if a.dtype == object:
        return list(a.ravel()) == list(b.ravel())
    if a.dtype.kind == "f":
        return np.array_equal(a, b, equal_nan=True) and np.array_equal(np.signbit(a), np.signbit(b))
    return np.array_equal(a, b)


# ---------------------------------------------------------------- the NumPy twins


def loss_of_control_twin(states, outputs, events, departed):
    speed = np.hypot(states[:, L.U], states[:, L.V])
    flags = {
        "numerical": outputs[:, L.STATUS] != L.STATUS_OK,
        "rollover": (outputs[:, L.MIN_SIDE_LOAD] <= 0.0)
        | (outputs[:, L.PEAK_ROLL] > events.rollover_roll)
        | (outputs[:, L.PEAK_PITCH] > events.rollover_pitch),
        "spin_out": (outputs[:, L.PEAK_SIDE_SLIP] > events.spin_out_side_slip)
        & (speed > events.spin_out_min_speed),
        "road_departure": departed,
    }
    kind = np.full(states.shape[0], None, dtype=object)
    for k in reversed(LOC_KINDS):
        kind[flags[k]] = k
    return kind


def judge_step_twin(loc, had_loss, progress, courses, cfg, strike, had_strike):
    lost = loc != None  # noqa: E711
    first_loss = lost & ~had_loss
    had_loss = had_loss | lost
    n = lost.shape[0]
    strike = np.zeros(n, dtype=bool) if strike is None else strike
    had_strike = np.zeros(n, dtype=bool) if had_strike is None else had_strike
    first_strike = strike & ~had_strike
    had_strike = had_strike | strike
    reached_end = (progress >= C.course_length(courses)) & (cfg.course.kind != "open")
    finished = reached_end & ~had_loss & ~had_strike
    stop_on_loss = lost & cfg.events.terminate_on_loss_of_control
    stop_on_strike = strike & cfg.events.terminate_on_cone_strike
    terminated = stop_on_loss | (loc == "numerical") | reached_end | stop_on_strike
    return (first_loss, had_loss, finished, terminated, strike, first_strike, had_strike)


def reward_terms_twin(gain, target, lateral_error, first_loss, finished, late_s, cfg, strike):
    rw = cfg.reward
    n = gain.shape[0]
    if cfg.course.kind == "open":
        lateral = np.zeros(n)
    else:
        half_w = 0.5 * cfg.course.road_width
        lateral = -rw.lateral * (lateral_error / half_w) ** 2 * cfg.control_dt
    at_pace = target * cfg.control_dt
    kept = np.minimum(gain, at_pace) / at_pace
    return (
        -rw.pace * (1.0 - kept) * cfg.control_dt,
        rw.progress * np.minimum(gain, at_pace) / target,
        -rw.overspeed * np.maximum(gain / at_pace - 1.0, 0.0) * cfg.control_dt,
        lateral,
        -rw.loss_of_control * first_loss,
        rw.finish * finished,
        -np.minimum(rw.late * np.maximum(late_s, 0.0), rw.finish) * finished,
        np.zeros(n) if strike is None else -rw.cone_strike * strike,
    )


def observe_twin(rows, states, outputs, ep):
    cols = np.empty((states.shape[0], len(rows)))
    for j, r in enumerate(rows):
        cols[:, j] = r.get(states, outputs, ep)
    return (cols / np.array([r.scale for r in rows])).astype(np.float32)


def batch_info_twin(states, outputs, sim_time, ep, controls, slip_limit):
    s, o = states, outputs
    failure = ep.loss_of_control.copy()
    failure[ep.cone_strike & (failure == None)] = "cone_strike"  # noqa: E711
    info = {
        "x": s[:, L.X].copy(),
        "y": s[:, L.Y].copy(),
        "z": s[:, L.Z].copy(),
        "yaw": s[:, L.PSI].copy(),
        "roll": s[:, L.PHI].copy(),
        "pitch": s[:, L.THETA].copy(),
        "u": s[:, L.U].copy(),
        "v": s[:, L.V].copy(),
        "yaw_rate": s[:, L.R].copy(),
        "speed": np.hypot(s[:, L.U], s[:, L.V]),
        "side_slip": o[:, L.SIDE_SLIP].copy(),
        "lat_accel": o[:, L.LAT_ACCEL].copy(),
        "track_speed": s[:, L.BELTS].copy(),
        "track_slip": o[:, L.TRACK_SLIP].copy(),
        "station_forces": o[:, L.STATION_FORCES].copy(),
        "friction_under_tracks": o[:, L.TRACK_MU].copy(),
        "progress": ep.progress.copy(),
        "lateral_error": ep.lateral_error.copy(),
        "sim_time": sim_time.copy(),
        "target_speed": ep.target_speed.copy(),
        "mean_speed": np.divide(
            ep.progress, sim_time, out=np.zeros_like(ep.progress), where=sim_time > 0
        ),
        "loss_of_control": ep.loss_of_control.copy(),
        "cone_strike": ep.cone_strike.copy(),
        "failure": failure,
        "is_success": ep.is_success.copy(),
        "cost": (ep.loss_of_control != None).astype(np.float64),  # noqa: E711
        "cone_clearance": ep.margins.cone_clearance.copy(),
        "gate_clearance": ep.margins.gate_clearance.copy(),
        "peak_lateral_error": ep.margins.peak_lateral_error.copy(),
        "rms_lateral_error": np.sqrt(ep.margins.lateral_error_sq / np.maximum(ep.margins.steps, 1)),
        "peak_side_slip": ep.margins.peak_side_slip.copy(),
        "side_slip_ratio": ep.margins.peak_side_slip / slip_limit,
    }
    if controls:
        info.update(gear=ep.gear.copy(), steer=ep.steer.copy(), throttle=ep.throttle.copy())
    info.update({k: v.copy() for k, v in zip(REWARD_TERMS, ep.reward, strict=True)})
    return info


def command_twin(actions, cfg):
    if cfg.action_mode == "tracks":
        return np.clip(actions, -1.0, 1.0) * cfg.max_track_speed, None, None, None
    top, ratio = gear_arrays(cfg.third_gear_ratio)
    gear_idx, steer_idx, level = actions[:, 0], actions[:, 1], actions[:, 2]
    steer = steer_fractions(cfg)[steer_idx]
    throttle = level / (cfg.throttle_levels - 1)
    mean = throttle * top[gear_idx]
    if cfg.steering == "fixed" and cfg.steer_authority == 1.0:
        left, right = differential_twin(mean, ratio[gear_idx], steer)
    else:
        left, right = variable_twin(mean, ratio[gear_idx], steer, cfg.steer_authority)
    return np.stack([left, right], axis=1), gear_idx + 1, steer, throttle


def differential_twin(mean, n, steer):
    outer = 2.0 * n / (n + 1.0) * mean
    inner = 2.0 / (n + 1.0) * mean
    left = np.where(steer > 0, inner, np.where(steer < 0, outer, mean))
    right = np.where(steer > 0, outer, np.where(steer < 0, inner, mean))
    return left, right


def variable_twin(mean_speed, steer_ratio, fraction, authority=1.0):
    mean = np.asarray(mean_speed, dtype=np.float64)
    n = np.asarray(steer_ratio, dtype=np.float64)
    s = np.asarray(fraction, dtype=np.float64)
    half = s * authority * (n - 1.0) / (n + 1.0) * mean
    left, right = mean - half, mean + half
    exact = (s == 0.0) | ((np.abs(s) == 1.0) & (authority == 1.0))
    if np.any(exact):
        fixed_l, fixed_r = differential_twin(mean, n, np.sign(s))
        left, right = np.where(exact, fixed_l, left), np.where(exact, fixed_r, right)
    return left, right


# ---------------------------------------------------------------- random batches


def random_vehicles(rng, n=N):
    """States and outputs with each loss-of-control condition near its threshold in
    about a quarter of the vehicles, some of them together (priorities), some NaN."""
    ev = CFG.events
    states = rng.normal(0.0, 3.0, (n, L.NX))
    outputs = rng.normal(0.0, 1.0, (n, L.NOUT))
    outputs[:, L.STATUS] = np.where(rng.random(n) < 0.1, L.STATUS_NONFINITE, L.STATUS_OK)
    near = lambda limit: limit * rng.uniform(0.5, 1.5, n)  # noqa: E731
    outputs[:, L.PEAK_ROLL] = near(ev.rollover_roll)
    outputs[:, L.PEAK_PITCH] = near(ev.rollover_pitch)
    outputs[:, L.PEAK_SIDE_SLIP] = near(ev.spin_out_side_slip)
    outputs[:, L.MIN_SIDE_LOAD] = rng.choice([-1.0, 0.0, 1e4], n, p=[0.05, 0.05, 0.9])
    states[:, L.U] = near(ev.spin_out_min_speed) * rng.choice([-1, 1], n)
    nan = rng.random(n) < 0.02
    outputs[nan, L.PEAK_SIDE_SLIP] = np.nan
    states[rng.random(n) < 0.02, L.V] = np.nan
    return states, outputs


def random_episode(rng, cfg, states, n=N):
    """An episode state of n vehicles with every flag set in some and not others."""
    kinds = objects(list(rng.choice([None, *LOC_KINDS], n, p=[0.6, 0.1, 0.1, 0.1, 0.1])))
    p = len(cfg.preview_distances)
    gear_mode = cfg.action_mode == "gear"
    return EpisodeState(
        courses=np.tile(C.make_course(20.0, 15.0, 1.0, 1, 25.0, 7.0), (n, 1)),
        target_speed=rng.uniform(4.0, 12.0, n),
        progress=rng.uniform(-5.0, 80.0, n),
        lateral_error=rng.normal(0.0, 2.0, n),
        heading_error=rng.normal(0.0, 0.5, n),
        curvature=rng.normal(0.0, 0.05, (n, p)),
        gear=rng.integers(1, 8, n) if gear_mode else np.full(n, 3),
        steer=steer_fractions(cfg)[rng.integers(0, steer_fractions(cfg).size, n)],
        throttle=rng.random(n),
        loss_of_control=kinds,
        had_loss=rng.random(n) < 0.3,
        cone_strike=rng.random(n) < 0.3,
        had_strike=rng.random(n) < 0.3,
        is_success=rng.random(n) < 0.3,
        margins=Margins(
            cone_clearance=np.where(rng.random(n) < 0.3, np.inf, rng.normal(0.2, 0.3, n)),
            gate_clearance=np.where(rng.random((n, C.MAX_GATES)) < 0.5, np.inf, 0.4),
            peak_lateral_error=rng.uniform(0.0, 3.0, n),
            lateral_error_sq=rng.uniform(0.0, 9.0, n),
            steps=rng.integers(0, 3, n),
            peak_side_slip=rng.uniform(0.0, 1.0, n),
        ),
        reward=RewardTerms(*(rng.normal(0.0, 1.0, n) for _ in RewardTerms._fields)),
        friction=objects([{} for _ in range(n)]),
    )


# ---------------------------------------------------------------- the comparisons


def test_loss_of_control_equals_its_twin():
    rng = np.random.default_rng(1)
    states, outputs = random_vehicles(rng)
    departed = rng.random(N) < 0.2
    lateral = rng.normal(0.0, 3.0, N)
    got = loss_of_control(states, outputs, None, CFG.events, None, departed)
    want = loss_of_control_twin(states, outputs, CFG.events, departed)
    assert same(got, want)
    for kind in (None, *LOC_KINDS):
        assert sum(k == kind for k in want) > 50, kind  # every kind, many times
    by_width = loss_of_control(states, outputs, lateral, CFG.events, 3.5)
    assert same(by_width, loss_of_control_twin(states, outputs, CFG.events, abs(lateral) > 3.5))
    on_open = loss_of_control(states, outputs, lateral, CFG.events, None)
    assert same(on_open, loss_of_control_twin(states, outputs, CFG.events, np.zeros(N, bool)))


@pytest.mark.parametrize("gated", [False, True])
@pytest.mark.parametrize(
    "kw",
    [{}, {"course": "open"}, {"terminate_on_loss_of_control": False},
     {"terminate_on_cone_strike": False}],
    ids=["corner", "open", "go_on_after_loss", "go_on_after_strike"],
)  # fmt: skip
def test_judge_step_equals_its_twin(kw, gated):
    cfg = make_config("tracks", **kw)
    rng = np.random.default_rng(2)
    states, _ = random_vehicles(rng)
    ep = random_episode(rng, cfg, states)
    strike = rng.random(N) < 0.3 if gated else None
    had_strike = ep.had_strike if gated else None
    progress = C.course_length(ep.courses) + rng.choice([-1.0, 0.0, 1.0], N)
    args = (ep.loss_of_control, ep.had_loss, progress, ep.courses, cfg, strike, had_strike)
    got, want = judge_step(*args), judge_step_twin(*args)
    for name, a, b in zip(got._fields, got, want, strict=True):
        assert same(a, b), name
    assert 0 < int(got.terminated.sum()) < N
    if cfg.course.kind != "open":
        assert 0 < int(got.is_success.sum())


@pytest.mark.parametrize("gated", [False, True])
@pytest.mark.parametrize(
    "kw",
    [
        {},
        {"course": "open"},
        {
            "reward_pace": 0.7,
            "reward_overspeed": 0.4,
            "reward_lateral": 0.3,
            "reward_progress": 1.3,
        },
    ],
)
def test_reward_terms_and_total_equal_their_twins(kw, gated):
    cfg = make_config("tracks", **kw)
    rng = np.random.default_rng(3)
    target = rng.uniform(4.0, 12.0, N)
    at_pace = target * cfg.control_dt
    gain = at_pace * rng.choice([-0.5, 0.0, 0.5, 1.0, 1.7], N)  # behind, at, above the pace
    gain[:3] = np.nan  # NaN stays NaN, as NumPy's minimum and maximum have it
    args = (
        gain, target, rng.normal(0.0, 2.0, N), rng.random(N) < 0.3, rng.random(N) < 0.3,
        rng.normal(0.0, 5.0, N), cfg, rng.random(N) < 0.3 if gated else None,
    )  # fmt: skip
    got, want = reward_terms(*args), reward_terms_twin(*args)
    for name, a, b in zip(got._fields, got, want, strict=True):
        assert same(a, b), name
    assert same(got.total(), sum(want))
    assert (gain > at_pace).sum() > 100 and (gain < at_pace).sum() > 100


CONFIGS = [
    ("tracks", {}),
    ("tracks", {"observe_friction": True, "preview_distances": (0.0, 7.5)}),
    ("gear", {}),
    ("gear", {"steering": "variable", "steer_levels": 5, "observe_friction": True}),
    ("gear", {"steer_authority": 0.6}),
]


@pytest.mark.parametrize(("mode", "kw"), CONFIGS)
def test_observation_info_and_rows_equal_their_twins(mode, kw):
    cfg = make_config(mode, **kw)
    rng = np.random.default_rng(4)
    states, outputs = random_vehicles(rng, 50)
    ep = random_episode(rng, cfg, states, 50)
    sim_time = rng.choice([0.0, 0.1, 7.3], 50)
    rows = observation_rows(cfg)
    assert same(observe(rows, states, outputs, ep), observe_twin(rows, states, outputs, ep))
    controls = mode == "gear"
    limit = cfg.events.spin_out_side_slip
    want = batch_info_twin(states, outputs, sim_time, ep, controls, limit)
    got = batch_info(states, outputs, sim_time, ep, controls, limit)
    assert list(got) == list(want)  # the same entries, in the same order
    for k in want:
        assert same(got[k], want[k]), k
    blocks = info_blocks(states, outputs, sim_time, ep, controls, limit)
    for i in (0, 17, 49):
        row, old = blocks.row(i), info_rows(want, [i])[0]
        assert list(row) == list(old)
        for k, v in old.items():
            assert type(row[k]) is type(v), k
            assert same(row[k], v) if isinstance(v, np.ndarray) else repr(row[k]) == repr(v), k
    assert {type(v) for v in blocks.row(0).values()} >= {float, bool, np.ndarray}


@pytest.mark.parametrize(("mode", "kw"), CONFIGS)
def test_command_equals_its_twin(mode, kw):
    cfg = make_config(mode, **kw)
    rng = np.random.default_rng(5)
    if mode == "tracks":
        actions = rng.uniform(-1.5, 1.5, (N, 2))  # clipped beyond +-1
        actions[:10] = [[-1.0, 1.0], [1.0, -1.0], [0.0, -0.0]] * 3 + [[2.0, -3.0]]
        actions[10] = [np.nan, np.inf]  # unchecked: NumPy's clip keeps the NaN
    else:
        nvec = (7, steer_fractions(cfg).size, cfg.throttle_levels)
        actions = np.array(list(itertools.product(*(range(k) for k in nvec))), dtype=np.int64)
    got, want = command(actions, cfg), command_twin(actions, cfg)
    for name, a, b in zip(got._fields, got, want, strict=True):
        assert (a is None and b is None) or same(a, b), name


@pytest.mark.parametrize("authority", [1.0, 0.6])
def test_steer_laws_equal_their_twins(authority):
    rng = np.random.default_rng(6)
    mean = rng.uniform(-3.0, 12.0, (40, 3))
    n = rng.uniform(1.05, 7.5, (40, 3))
    signs = rng.integers(-1, 2, (40, 3))
    got = differential_speeds_unchecked(mean, n, signs)
    for a, b in zip(got, differential_twin(mean, n, signs), strict=True):
        assert same(a, b)
    fractions = rng.choice([-1.0, -0.5, 0.0, 0.25, 1.0], (40, 3))
    got = variable_steer_speeds(mean, n, fractions, authority)
    want = variable_twin(mean, n, fractions, authority)
    for a, b in zip(got, want, strict=True):
        assert same(a, b)
    scalar = variable_steer_speeds(3.61, 1.69, 0.5, authority)  # broadcasting 0-d inputs
    assert same(scalar[0], variable_twin(3.61, 1.69, 0.5, authority)[0])


def test_observation_plan_of_any_rows_equals_its_twin():
    """Rows the plan does not recognise (any getter) are called, and a table without
    episode rows (the plan's placeholder) still gathers the rest."""
    cfg = make_config("gear")
    rng = np.random.default_rng(7)
    states, outputs = random_vehicles(rng, 30)
    ep = random_episode(rng, cfg, states, 30)
    rows = observation_rows(cfg)
    odd = ObsRow("u_squared", "m^2/s^2", 3.7, "a getter of its own", _u_squared)
    for table in (
        (*rows, odd),
        (odd, *rows[:3]),  # no episode row
        tuple(r for r in rows if r.name != "u"),
    ):
        assert same(observe(table, states, outputs, ep), observe_twin(table, states, outputs, ep))
        assert ObsPlan.of(table).source.size == len(table)


def _u_squared(s, o, ep):
    return s[:, L.U] ** 2
