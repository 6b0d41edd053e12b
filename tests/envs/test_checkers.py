"""Gymnasium's and SB3's env checkers on both ids (issue 3 item 11).

The observation space is ``Box(-inf, inf)`` by design (the quantities have no hard
bounds); the checkers' two warnings about infinite bounds are the only ones allowed.
"""

from __future__ import annotations

import warnings

import gymnasium as gym
import pytest
from gymnasium.utils.env_checker import check_env as gym_check_env

from .conftest import ENV_IDS

sb3_env_checker = pytest.importorskip("stable_baselines3.common.env_checker")

KWARGS = [{}, {"observe_friction": True}, {"course": "open"}]


def unexpected_warnings(caught) -> list[str]:
    """Messages of caught warnings other than the two about the infinite bounds
    ("A Box observation space minimum value is -infinity", "... maximum ... infinity")."""
    return [
        str(w.message)
        for w in caught
        if not ("observation space" in str(w.message) and "infinity" in str(w.message))
    ]


@pytest.mark.parametrize("kwargs", KWARGS, ids=["default", "observe_friction", "open"])
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_gymnasium_check_env(env_id, kwargs):
    env = gym.make(env_id, **kwargs)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        gym_check_env(env.unwrapped, skip_render_check=True)
    assert unexpected_warnings(caught) == []
    env.close()


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_gymnasium_check_env_with_render(env_id):
    env = gym.make(env_id, render_mode="rgb_array")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        gym_check_env(env.unwrapped)
    assert unexpected_warnings(caught) == []
    env.close()


@pytest.mark.parametrize("kwargs", KWARGS, ids=["default", "observe_friction", "open"])
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_sb3_check_env(env_id, kwargs):
    env = gym.make(env_id, **kwargs)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        sb3_env_checker.check_env(env, warn=True)
    assert unexpected_warnings(caught) == []
    env.close()
