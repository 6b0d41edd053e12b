"""The observation table (tracked_env.task.observation): every row reads the quantity
its name says. On a hand-built state where every quantity is nonzero and distinct,
each entry times its scale equals its ``info`` entry (or, for the few quantities not
in ``info``, the state's): swapping two rows' getters, names or scales fails here."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from tracked_env import ground as C
from tracked_env.config import make_config
from tracked_env.physics import gear_table
from tracked_env.physics import layout as L
from tracked_env.task import (
    EpisodeState,
    RewardTerms,
    batch_info,
    observation_rows,
    observation_table,
    observe,
)
from tracked_env.task.margins import fresh_margins
from tracked_env.task.state import objects

N = 3


def hand_built(cfg, seed: int = 0):
    """States, outputs, sim time and episode state of N vehicles, every number
    nonzero and different from every other (drawn from disjoint random values)."""
    rng = np.random.default_rng(seed)
    p = len(cfg.preview_distances)
    values = iter(rng.permutation(np.linspace(0.05, 0.95, 4 * N * (L.NX + L.NOUT + p + 10))))

    def take(*shape):
        k = int(np.prod(shape))
        return np.array([next(values) for _ in range(k)]).reshape(shape) * rng.choice(
            [-1, 1], shape
        )

    states, outputs = take(N, L.NX), take(N, L.NOUT)
    outputs[:, L.STATUS] = L.STATUS_OK
    ep = EpisodeState(
        courses=np.tile(C.make_course(20.0, 15.0, 1.0, 1, 25.0, 7.0), (N, 1)),
        target_speed=take(N),
        progress=take(N),
        lateral_error=take(N),
        heading_error=take(N),
        curvature=take(N, p),
        gear=np.array([2, 5, 7]),
        steer=np.array([1, -1, 1]),
        throttle=np.abs(take(N)),
        loss_of_control=objects([None, "spin_out", None]),
        had_loss=np.array([False, True, False]),
        cone_strike=np.zeros(N, dtype=bool),
        had_strike=np.zeros(N, dtype=bool),
        is_success=np.zeros(N, dtype=bool),
        margins=fresh_margins(N),
        reward=RewardTerms(*(take(N) for _ in RewardTerms._fields)),
        friction=objects([{}, {}, {}]),
    )
    return states, outputs, np.full(N, 1.5), ep


def expected(cfg, states, outputs, sim_time, ep) -> dict[str, np.ndarray]:
    """Each entry's quantity by name, read from ``info`` where it is there."""
    info = batch_info(states, outputs, sim_time, ep)
    want = {
        "u": info["u"],
        "v": info["v"],
        "yaw_rate": info["yaw_rate"],
        "side_slip": info["side_slip"],
        "roll": info["roll"],
        "roll_rate": states[:, L.P],  # not in info
        "pitch": info["pitch"],
        "pitch_rate": states[:, L.Q],  # not in info
        "lat_accel": info["lat_accel"],
        "track_slip_left": info["track_slip"][:, 0],
        "track_slip_right": info["track_slip"][:, 1],
        "track_speed_left": info["track_speed"][:, 0],
        "track_speed_right": info["track_speed"][:, 1],
        "lateral_error": info["lateral_error"],
        "heading_error": ep.heading_error,  # not in info
        "target_speed": info["target_speed"],
    }
    for k, d in enumerate(cfg.preview_distances):
        want[f"curvature_{d:g}m"] = ep.curvature[:, k]
    if cfg.action_mode == "gear":
        want.update(gear=ep.gear, steer=ep.steer, throttle=ep.throttle)
    if cfg.observe_friction:
        want["friction_left"] = info["friction_under_tracks"][:, 0]
        want["friction_right"] = info["friction_under_tracks"][:, 1]
    return want


CONFIGS = [
    ("tracks", {}),
    ("tracks", {"observe_friction": True, "road_width": 9.0, "max_track_speed": 11.0}),
    ("gear", {"observe_friction": True, "preview_distances": (3.0, 7.5, 30.0)}),
]


@pytest.mark.parametrize(("mode", "kwargs"), CONFIGS)
def test_every_entry_is_its_quantity(mode, kwargs):
    cfg = make_config(mode, **kwargs)
    states, outputs, t, ep = hand_built(cfg)
    rows = observation_rows(cfg)
    obs = observe(rows, states, outputs, ep)
    want = expected(cfg, states, outputs, t, ep)
    assert [r.name for r in rows] == list(want)  # the same entries, in the table's order
    assert obs.shape == (N, len(rows)) and obs.dtype == np.float32
    # the hand-built quantities are pairwise distinct, so a swap cannot pass unseen
    for a, b in itertools.combinations(want, 2):
        assert np.all(np.abs(want[a] - want[b]) > 1e-3 * np.abs(want[a])), (a, b)
    for j, row in enumerate(rows):
        assert np.all(want[row.name] != 0.0), row.name
        # float32 observation: relative 1e-6 (eps 6e-8, with margin)
        np.testing.assert_allclose(
            obs[:, j] * row.scale, want[row.name], rtol=1e-6, err_msg=row.name
        )


def test_scales_come_from_the_config():
    """Belt speeds scale by the largest commandable belt speed (max_track_speed, or
    the top gear's maximum in gear mode); lateral error by half the road width."""
    cfg = make_config("tracks", max_track_speed=11.0, road_width=9.0)
    scale = {n: s for n, _, s in observation_table(cfg)}
    assert scale["track_speed_left"] == scale["track_speed_right"] == 11.0
    assert scale["lateral_error"] == 4.5
    gear = {n: s for n, _, s in observation_table(make_config("gear"))}
    assert gear["track_speed_left"] == max(g.max_speed for g in gear_table())  # 7th gear


def test_every_row_is_documented():
    for mode, kwargs in CONFIGS:
        for row in observation_rows(make_config(mode, **kwargs)):
            assert row.name and row.unit and row.meaning and row.scale > 0, row
