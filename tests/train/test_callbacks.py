"""TaskStats: per-rollout success, loss-of-control and speed from episode-end infos."""

from __future__ import annotations

import math
from collections import deque
from types import SimpleNamespace

import numpy as np
from stable_baselines3.common.logger import Logger

from tracked_env.task.loss_of_control import LOC_KINDS
from train.callbacks import TaskStats, episode_mean_speed, line_interval


def _info(done_kind=None, success=False, progress=30.0, t=10.0, term=-1.0, end=True, r=0.0,
          strike=False):  # fmt: skip
    info = {"progress": progress, "sim_time": t, "reward_progress": term, "is_success": success}
    info["loss_of_control"] = done_kind
    info["failure"] = done_kind or ("cone_strike" if strike else None)
    if end:
        info["episode"] = {"r": r, "l": 1}
    return info


def test_rollout_statistics_from_episode_ends():
    cb = TaskStats()
    logger = Logger(None, [])
    cb.model = SimpleNamespace(logger=logger)
    # step 1: nothing ends; step 2: all six end
    cb.locals = {"infos": [_info(end=False) for _ in range(6)], "dones": np.zeros(6, bool)}
    cb._on_step()
    cb.locals = {
        "infos": [
            _info(success=True, progress=40.0, t=10.0),
            _info("spin_out", progress=10.0, t=5.0),
            _info("rollover", progress=6.0, t=2.0),
            _info(progress=12.0, t=60.0),  # stopped by the time limit in control
            _info(progress=8.0, t=4.0, strike=True),
            _info("spin_out", progress=10.0, t=5.0, strike=True),  # both: LOC first on a tie
        ],
        "dones": np.array([True] * 6),
    }
    cb._on_step()
    cb._on_rollout_end()
    v = logger.name_to_value
    assert v["task/episodes"] == 6
    assert math.isclose(v["task/success_rate"], 1 / 6)
    assert math.isclose(v["task/loc_rate"], 3 / 6)
    assert math.isclose(v["task/strike_rate"], 1 / 6)
    assert math.isclose(v["task/timeout_rate"], 1 / 6)
    ends = ("success_rate", "loc_rate", "strike_rate", "timeout_rate")
    assert math.isclose(sum(v[f"task/{k}"] for k in ends), 1.0)  # the four sum to 1
    assert math.isclose(v["task/loc_spin_out"], 2 / 6) and v["task/loc_road_departure"] == 0
    assert all(f"task/loc_{k}" in v for k in LOC_KINDS)
    assert math.isclose(v["task/mean_speed"], (4.0 + 2.0 + 3.0 + 0.2 + 2.0 + 2.0) / 6)
    assert math.isclose(v["task/ep_progress"], -2.0)  # two steps of -1 per episode
    # the window restarts: a rollout with no episode ending records nothing new
    logger.name_to_value.clear()
    cb.locals = {"infos": [_info(end=False) for _ in range(6)], "dones": np.zeros(6, bool)}
    cb._on_step()
    cb._on_rollout_end()
    assert "task/episodes" not in logger.name_to_value


def test_a_line_every_n_rollouts_over_their_episodes():
    lines = []
    cb = TaskStats(line_every=2, total=4000, write=lines.append)
    cb.model = SimpleNamespace(logger=Logger(None, []), ep_success_buffer=deque([1.0]))
    ends = [
        [_info(success=True, r=10.0), _info("spin_out", r=-20.0)],
        [_info(progress=6.0, t=60.0, r=4.0), _info(end=False)],
    ]
    for k, infos in enumerate(ends):
        cb.num_timesteps = 1000 * (k + 1)
        cb.locals = {"infos": infos, "dones": np.array(["episode" in i for i in infos])}
        cb._on_step()
        cb._on_rollout_end()
    assert not cb.model.ep_success_buffer  # SB3's second success rate is not logged
    assert lines == [
        "2,000/4,000 steps, 3 episodes: success 0.333, loss of control 0.333, "
        "cone strike 0.000, time-out 0.333, 2.03 m/s, return -2.0"
    ]
    assert line_interval(123) == 12 and line_interval(3) == 1  # about ten lines a run


def test_mean_speed_prefers_the_tasks_own():
    assert episode_mean_speed({"mean_speed": 2.5, "progress": 1.0, "sim_time": 1.0}) == 2.5
    assert episode_mean_speed({"progress": 10.0, "sim_time": 4.0}) == 2.5
    assert math.isnan(episode_mean_speed({"progress": 0.0, "sim_time": 0.0}))
