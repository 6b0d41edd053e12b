"""Gymnasium's and SB3's env checkers on both ids (docs/environments.md).

The observation space is ``Box(-inf, inf)`` by design (the quantities have no hard
bounds); the checkers' two warnings about infinite bounds are the only ones allowed.
"""

from __future__ import annotations

import warnings
from functools import partial

import gymnasium as gym
import pytest
from gymnasium.utils.env_checker import check_env as gym_check_env

from tests.env_helpers import ENV_IDS

sb3_env_checker = pytest.importorskip("stable_baselines3.common.env_checker")

KWARGS = [{}, {"observe_friction": True}, {"course": "open"}]


def unexpected_warnings(check, env) -> list[str]:
    """Messages of the warnings ``check(env)`` raises, other than the two about the
    infinite bounds ("A Box observation space minimum value is -infinity", "... maximum
    ... infinity"); the env is closed after."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check(env)
    env.close()
    return [
        str(w.message)
        for w in caught
        if not ("observation space" in str(w.message) and "infinity" in str(w.message))
    ]


@pytest.mark.parametrize("kwargs", KWARGS, ids=["default", "observe_friction", "open"])
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_gymnasium_check_env(env_id, kwargs):
    env = gym.make(env_id, **kwargs).unwrapped
    assert unexpected_warnings(partial(gym_check_env, skip_render_check=True), env) == []


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_gymnasium_check_env_with_render(env_id):
    env = gym.make(env_id, render_mode="rgb_array").unwrapped
    assert unexpected_warnings(gym_check_env, env) == []


@pytest.mark.parametrize("kwargs", KWARGS, ids=["default", "observe_friction", "open"])
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_sb3_check_env(env_id, kwargs):
    env = gym.make(env_id, **kwargs)
    assert unexpected_warnings(partial(sb3_env_checker.check_env, warn=True), env) == []
