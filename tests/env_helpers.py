"""Shared fixtures and helpers of the env tests (ids, rollouts, info comparisons)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import tracked_env  # noqa: F401  (registers the ids)

TRACKS_ID = "CVRT-Corner-v0"
GEAR_ID = "CVRT-CornerGear-v0"
ENV_IDS = (TRACKS_ID, GEAR_ID)
COURSE_ID = "CVRT-Course-v0"
LANE_CHANGE_ID = "CVRT-LaneChange-v0"
#: every registered id
ALL_ENV_IDS = (TRACKS_ID, GEAR_ID, COURSE_ID, LANE_CHANGE_ID)

#: The ``info`` keys docs/environments.md ("info") names, with the
#: shape of each value; the reward terms (``reward_*``) come on top.
INFO_SHAPES = {
    "x": (),
    "y": (),
    "z": (),
    "yaw": (),
    "roll": (),
    "pitch": (),
    "u": (),
    "v": (),
    "yaw_rate": (),
    "speed": (),
    "side_slip": (),
    "lat_accel": (),
    "track_speed": (2,),
    "track_slip": (2,),
    "station_forces": (10,),
    "friction_under_tracks": (2,),
    "progress": (),
    "lateral_error": (),
    "sim_time": (),
    "target_speed": (),
    "mean_speed": (),
    "loss_of_control": None,  # str or None
    "cone_strike": None,  # bool: this step's footprint left a gate's cone lines
    "failure": None,  # a loss-of-control kind, "cone_strike", or None
    "is_success": None,  # bool
    "cost": (),
    # the running margins: the cone clearance is +inf until a gate is reached (checked
    # in check_info), the others finite
    "cone_clearance": None,  # float [m]
    "gate_clearance": None,  # (MAX_GATES,) float [m]
    "peak_lateral_error": (),
    "rms_lateral_error": (),
    "peak_side_slip": (),
    "side_slip_ratio": (),
}
#: The gear env's ``info`` adds its controls (docs/environments.md, "info"), with their types.
GEAR_INFO = {"gear": int, "steer": int, "throttle": float}


@pytest.fixture(params=ENV_IDS)
def env_id(request) -> str:
    return request.param


def throttle_levels(env) -> int:
    """K of the gear env's MultiDiscrete([7, 3, K])."""
    return int(env.unwrapped.cfg.throttle_levels)


def random_actions(space: gym.Space, n: int, seed: int) -> list:
    """``n`` actions sampled from a copy of ``space`` seeded with ``seed``."""
    import copy

    sp = copy.deepcopy(space)
    sp.seed(seed)
    return [sp.sample() for _ in range(n)]


def rollout(env, actions, seed=None, options=None):
    """Reset (with ``seed``/``options``) and step through ``actions``, resetting
    without a seed whenever an episode ends. Returns the list of every transition:
    ("reset", obs, info) and ("step", obs, reward, terminated, truncated, info)."""
    out = []
    obs, info = env.reset(seed=seed, options=options)
    out.append(("reset", obs, info))
    for a in actions:
        obs, reward, terminated, truncated, info = env.step(a)
        out.append(("step", obs, reward, terminated, truncated, info))
        if terminated or truncated:
            obs, info = env.reset()
            out.append(("reset", obs, info))
    return out


def assert_info_equal(a: dict, b: dict, rtol: float = 0.0) -> None:
    """Same keys, and equal values (floats/arrays to ``rtol``; str/None/bool exactly)."""
    assert set(a) == set(b)
    for k in a:
        x, y = a[k], b[k]
        if x is None or isinstance(x, (str, bool, np.bool_)):
            assert x == y, (k, x, y)
        else:
            np.testing.assert_allclose(x, y, rtol=rtol, atol=0.0, err_msg=k)


def assert_rollouts_equal(r1: list, r2: list) -> None:
    assert len(r1) == len(r2)
    for t1, t2 in zip(r1, r2, strict=True):
        assert t1[0] == t2[0]
        np.testing.assert_array_equal(t1[1], t2[1])
        if t1[0] == "step":
            assert t1[2:5] == t2[2:5]
        assert_info_equal(t1[-1], t2[-1])
