"""Seeding (docs/environments.md, "The corner task"): all randomness comes from the
env's ``np_random``, so a seed reproduces a run, resets without a seed included;
options override the sampled episode conditions."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

from tests.env_helpers import (
    ENV_IDS,
    GEAR_ID,
    TRACKS_ID,
    assert_rollouts_equal,
    random_actions,
    rollout,
)
from tracked_env.physics import FrictionMap

#: short episodes so that a rollout crosses several resets without a seed
SHORT = {"max_episode_steps": 15}


def n_resets(r: list) -> int:
    return sum(t[0] == "reset" for t in r)


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_same_seed_same_rollout(env_id):
    env_a, env_b = gym.make(env_id, **SHORT), gym.make(env_id, **SHORT)
    actions = random_actions(env_a.action_space, 60, seed=11)
    ra = rollout(env_a, actions, seed=123)
    rb = rollout(env_b, actions, seed=123)
    assert n_resets(ra) >= 4  # several episodes, resets without a seed included
    assert_rollouts_equal(ra, rb)
    # the same env reseeded repeats itself, whatever ran before
    rc = rollout(env_a, actions, seed=123)
    assert_rollouts_equal(ra, rc)
    env_a.close()
    env_b.close()


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_episode_conditions_reproduce(env_id):
    env = gym.make(env_id)
    first = []
    env.reset(seed=99)
    first.append(env.unwrapped.episode)
    for _ in range(5):
        env.reset()
        first.append(env.unwrapped.episode)
    env.reset(seed=99)
    again = [env.unwrapped.episode] + [env.reset() and env.unwrapped.episode for _ in range(5)]
    assert first == again
    # and the conditions vary from episode to episode
    assert len({repr(e) for e in first}) == len(first)
    env.close()


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_different_seeds_give_different_episodes(env_id):
    env = gym.make(env_id)
    episodes, first_obs = [], []
    for seed in range(6):
        obs, _ = env.reset(seed=seed)
        episodes.append(repr(env.unwrapped.episode))
        first_obs.append(obs.tobytes())
    assert len(set(episodes)) == 6
    assert len(set(first_obs)) == 6  # initial speed differs too
    env.close()


def test_different_seeds_differ_in_course_and_friction():
    env = gym.make(TRACKS_ID)
    radii, mus = set(), set()
    for seed in range(8):
        env.reset(seed=seed)
        ep = env.unwrapped.episode
        radii.add(ep["course"]["corner_radius"])
        mus.add(ep["friction"]["mu"])
    assert len(radii) == 8 and len(mus) == 8
    env.close()


def test_episode_conditions_within_configured_ranges():
    env = gym.make(
        TRACKS_ID, corner_radius=(10.0, 15.0), corner_angle=(0.5, 1.0), friction=(0.3, 0.4)
    )
    directions = set()
    for seed in range(20):
        _, info = env.reset(seed=seed)
        ep = env.unwrapped.episode
        assert 10.0 <= ep["course"]["corner_radius"] <= 15.0
        assert 0.5 <= ep["course"]["corner_angle"] <= 1.0
        assert 0.3 <= ep["friction"]["mu"] <= 0.4
        assert ep["friction"]["scenario"] == "uniform"
        directions.add(ep["course"]["corner_direction"])
    assert directions == {"left", "right"}  # default: random direction
    env.close()


def test_default_ranges_make_a_real_driving_problem():
    """Defaults (item 1): tight and open corners, left and right, wet to dry, and
    every friction scenario."""
    env = gym.make(TRACKS_ID)
    radii, dirs, mus, scenarios = [], set(), [], set()
    for seed in range(60):
        env.reset(seed=seed)
        ep = env.unwrapped.episode
        radii.append(ep["course"]["corner_radius"])
        dirs.add(ep["course"]["corner_direction"])
        mus.append(ep["friction"]["mu"])
        scenarios.add(ep["friction"]["scenario"])
    assert min(radii) < 15.0 and max(radii) > 25.0
    assert dirs == {"left", "right"}
    assert min(mus) < 0.3 and max(mus) > 0.75
    assert scenarios == {"uniform", "patch", "split", "step"}
    env.close()


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_options_override_the_episode(env_id):
    env = gym.make(env_id)
    opts = {
        "corner_radius": 17.5,
        "corner_angle": 1.2,
        "corner_direction": "right",
        "initial_speed": 6.25,
        "friction": 0.33,
    }
    if env_id == GEAR_ID:
        opts["gear"] = 4
    for seed in (0, 1, None):
        obs, info = env.reset(seed=seed, options=opts)
        ep = env.unwrapped.episode
        assert ep["course"]["corner_radius"] == 17.5
        assert ep["course"]["corner_angle"] == 1.2
        assert ep["course"]["corner_direction"] == "right"
        assert ep["friction"]["scenario"] == "uniform"
        assert ep["friction"]["mu"] == pytest.approx(0.33)
        assert info["speed"] == pytest.approx(6.25, rel=1e-12)
        assert info["yaw"] == 0.0 and info["v"] == 0.0  # straight ahead
        assert info["x"] == 0.0 and info["y"] == 0.0
        length = 20.0 + 17.5 * 1.2 + 25.0  # default approach and exit
        assert ep["course"]["length"] == pytest.approx(length)
        if env_id == GEAR_ID:
            names = env.unwrapped.observation_names
            assert obs[names.index("gear")] == pytest.approx(4.0)
        # friction reaches the vehicle once it has moved
        *_, info = env.step(env.action_space.sample() * 0 + (1 if env_id == GEAR_ID else 0))
        np.testing.assert_allclose(info["friction_under_tracks"], [0.33, 0.33])
    env.close()


def test_options_apply_to_one_reset_only():
    env = gym.make(TRACKS_ID)
    env.reset(seed=0, options={"corner_radius": 9.0})
    assert env.unwrapped.episode["course"]["corner_radius"] == 9.0
    env.reset()
    assert env.unwrapped.episode["course"]["corner_radius"] != 9.0
    env.close()


@pytest.mark.parametrize(
    "override",
    [
        {"corner_radius": 30.0},
        {"corner_angle": 0.7},
        {"corner_direction": "left"},
        {"initial_speed": 3.0},
        {"friction": 0.5},
        {"friction": "split"},
        {"friction": FrictionMap.uniform(0.3)},
    ],
    ids=lambda o: f"{next(iter(o))}={type(next(iter(o.values()))).__name__}",
)
def test_options_do_not_shift_later_episodes(override):
    """An override replaces one sample; the next episode is the one the same seed
    gives without it (task.py: "draw every sample even when overridden, so options
    do not shift later draws")."""
    env = gym.make(TRACKS_ID)
    env.reset(seed=5)
    _, plain_info = env.reset()
    plain = env.unwrapped.episode
    env.reset(seed=5, options=override)
    _, info = env.reset()
    assert env.unwrapped.episode == plain
    assert info["speed"] == plain_info["speed"]
    env.close()


@pytest.mark.parametrize("friction", [("uniform",), "patch", "split", "step", (0.2, 0.3)])
def test_friction_option_forms(friction):
    """``friction``: a number, a (low, high) range, or a scenario name (item 7)."""
    env = gym.make(TRACKS_ID)
    env.reset(seed=0, options={"friction": friction})
    ep = env.unwrapped.episode["friction"]
    if isinstance(friction, tuple) and isinstance(friction[0], float):
        assert ep["scenario"] == "uniform" and 0.2 <= ep["mu"] <= 0.3
    else:
        name = friction if isinstance(friction, str) else friction[0]
        assert ep["scenario"] == name
    env.close()


def test_corner_direction_option_turns_the_road():
    env = gym.make(TRACKS_ID)
    for d, sign in (("left", 1), ("right", -1)):
        env.reset(seed=0, options={"corner_direction": d, "corner_radius": 10.0})
        names = env.unwrapped.observation_names
        obs, *_ = env.step(np.zeros(2, dtype=np.float32))
        kappa = obs[names.index("curvature_20m")] * 0.1
        assert sign * kappa == pytest.approx(1 / 10.0, rel=1e-5)
    env.close()


def test_seeded_action_space_reproduces_too():
    """``reset(seed=s)`` gives the same observations on two envs; their action spaces
    seeded alike sample the same actions (Gymnasium's convention)."""
    a, b = gym.make(GEAR_ID), gym.make(GEAR_ID)
    a.action_space.seed(3)
    b.action_space.seed(3)
    oa, _ = a.reset(seed=8)
    ob, _ = b.reset(seed=8)
    np.testing.assert_array_equal(oa, ob)
    for _ in range(10):
        xa, xb = a.action_space.sample(), b.action_space.sample()
        np.testing.assert_array_equal(xa, xb)
        ra, rb = a.step(xa), b.step(xb)
        np.testing.assert_array_equal(ra[0], rb[0])
        assert ra[1:4] == rb[1:4]
    assert not math.isnan(ra[1])
