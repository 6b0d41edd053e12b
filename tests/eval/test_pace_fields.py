"""The outcome fields eval.loc's new columns and agents.evaluate's summary rest on:
cone strikes, the pace kept, overspeed and the steady-turn limit speed, by hand on
synthetic outcomes and wired through run_jobs on an env that reports cone strikes."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

import tracked_env  # noqa: F401  (registers the ids)
from agents import EpisodeOutcome, summarise
from agents.evaluate import run_jobs
from agents.outcomes import limit_speed, pace_stats
from eval.loc.conditions import Condition
from eval.loc.results import row, to_json
from tracked_env.envs import CornerVectorEnv

G = 9.81


def outcome(mean_speed, pace, success=True, loc=None, strike=False, limit=math.nan):
    return EpisodeOutcome(
        seed=0, loss_of_control=loc, success=success, truncated=False, time_s=10.0,
        progress_m=10.0 * mean_speed, mean_speed=mean_speed, peak_side_slip=0.0,
        peak_roll=0.0, cone_strike=strike, target_speed=pace, limit_speed=limit,
    )  # fmt: skip


def test_limit_speed_from_the_episode_record():
    corner = {"course": {"corner_radius": 20.0}, "friction": {"mu": 0.5}}
    assert limit_speed(corner, G) == pytest.approx(math.sqrt(0.5 * G * 20.0))  # 9.90 m/s
    # the tightest curve wins over the corner radius where the record has it
    lane = {"course": {"max_curvature": -0.04, "corner_radius": 20.0}, "friction": {"mu": 0.8}}
    assert limit_speed(lane, G) == pytest.approx(math.sqrt(0.8 * G / 0.04))  # 14.0 m/s
    assert math.isnan(limit_speed({"course": {"kind": "open"}, "friction": {"mu": 0.8}}, G))
    assert math.isnan(limit_speed({"course": {"max_curvature": 0.0}, "friction": {"mu": 1}}, G))


def test_pace_stats_by_hand():
    got = pace_stats(
        [
            outcome(8.0, 10.0),  # finished at 80% of the pace
            outcome(11.5, 10.0, limit=12.0),  # finished above it: counts as 100%, overspeed
            outcome(10.9, 10.0, limit=9.0),  # 9% over: not overspeed
            outcome(12.0, 10.0, success=False, loc="spin_out"),  # lost: not in pace kept
            outcome(3.0, 10.0, success=False, strike=True),  # a cone struck
        ]
    )
    assert got == {
        "cone_strikes": 1,
        "failures": 2,
        "pace_kept": pytest.approx((0.8 + 1.0 + 1.0) / 3),
        "overspeed": pytest.approx(2 / 5),
        "limit_speed": 9.0,
    }
    nothing = pace_stats([outcome(3.0, 10.0, success=False, loc="rollover")])
    assert math.isnan(nothing["pace_kept"]) and math.isnan(nothing["limit_speed"])
    old = pace_stats([EpisodeOutcome(0, None, True, False, 1.0, 5.0, 5.0, 0.0, 0.0)])
    assert math.isnan(old["pace_kept"]) and math.isnan(old["overspeed"])  # not recorded


def test_summary_and_row_carry_the_pace_figures():
    outs = [outcome(8.0, 10.0, limit=9.5), outcome(5.0, 10.0, success=False, strike=True)]
    s = summarise(outs)
    assert s["cone_strikes"] == 1 and s["failures"] == 1 and s["failure_rate"] == 0.5
    assert s["pace_kept"] == pytest.approx(0.8) and s["limit_speed"] == 9.5
    r = row("path", Condition(speed=10.0), outs)
    assert r["cone_strike"] == 1 and r["pace_kept"] == pytest.approx(0.8)
    assert r["overspeed"] == 0.0 and r["limit_speed"] == 9.5
    r2 = row("path", Condition(speed=10.0), [outcome(3.0, 10.0, success=False, loc="rollover")])
    assert '"pace_kept": null' in to_json({}, [r2])  # strict JSON: NaN written null


class StrikingVectorEnv(CornerVectorEnv):
    """The corner env reporting a cone strike on every slot's third step, as the lane
    change will report ``info["cone_strike"]``."""

    def step(self, actions):
        obs, reward, term, trunc, info = super().step(actions)
        return obs, reward, term, trunc, {**info, "cone_strike": self.elapsed == 3}


@pytest.fixture
def striking_env():
    env_id = "TestStriking-v0"
    gym.register(
        env_id,
        entry_point="tracked_env.envs:CornerEnv",
        vector_entry_point=StrikingVectorEnv,
        max_episode_steps=600,
    )
    yield env_id
    del gym.registry[env_id]


def test_run_jobs_records_cone_strikes_pace_and_limit(striking_env):
    cfg = gym.make("CVRT-Corner-v0").unwrapped.cfg
    opts = Condition(friction=0.6, radius=25.0, speed=7.0).options(cfg)
    kw = {"max_episode_steps": 40}
    struck = run_jobs("path", striking_env, [(1, opts), (2, opts)], kw, slots=2)
    plain = run_jobs("path", "CVRT-Corner-v0", [(1, opts), (2, opts)], kw, slots=2)
    assert [o.cone_strike for o in struck] == [True, True]  # every episode ran 3 steps
    assert [o.cone_strike for o in plain] == [False, False]  # no gates: no strike
    assert all(o.failure for o in struck) and not any(o.failure for o in plain)
    for o in plain:
        assert o.target_speed == 7.0
        assert o.limit_speed == pytest.approx(np.sqrt(0.6 * G * 25.0))
