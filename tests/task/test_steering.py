"""The gear controls' steering systems (docs/actions.md, "Steering systems") as the env
gives them: the fixed steer unchanged seed for seed, a 3-level variable steer the fixed
steer to the bit, the observation's steer fraction, and bad settings refused.

(The law itself, by hand: ``tests/envs/test_actions.py``; the recorded corner episodes
of the default fixed steer: ``test_corner_unchanged.py``.)"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

from tests.env_helpers import COURSE_ID, GEAR_ID, TRACKS_ID
from tests.envs.corner_trajectories import run_episode

#: info entries compared between two runs (SI, rad), and the gear controls
KEYS = ("x", "y", "yaw", "u", "v", "yaw_rate", "track_speed", "progress", "steer", "gear")


def run(env_id: str, driver, seed: int, **kwargs) -> dict[str, np.ndarray]:
    """One episode's per-step obs, action, reward, terminated and :data:`KEYS`;
    ``driver``: a driver spec, ``"random"``, or an array of actions to replay."""
    return run_episode(env_id, driver, seed, KEYS, **kwargs)


def assert_same(a: dict, b: dict) -> None:
    assert a["reward"].size > 10  # a real episode
    for k in a:
        assert np.array_equal(a[k], b[k]), k  # values, to the bit


@pytest.mark.parametrize("driver,seed", [("gear", 11), ("random", 12), ("random", 13)])
def test_fixed_steer_is_the_default_seed_for_seed(driver, seed):
    """``steering="fixed"`` given is the default env (itself replayed against the
    recording by test_corner_unchanged.py)."""
    assert_same(run(GEAR_ID, driver, seed), run(GEAR_ID, driver, seed, steering="fixed"))


@pytest.mark.parametrize("driver,seed", [("gear", 11), ("random", 12), ("random", 14)])
def test_three_level_variable_steer_is_the_fixed_steer_to_the_bit(driver, seed):
    """3 levels: fractions +1, 0, -1 at the fixed steer's indices, the same belt floats,
    so the same actions give the same episode (observation, reward, state) bit for
    bit; only the steer's dtype differs (float fraction against int sign). The gear
    driver's fixed-steer actions are replayed (on a variable steer it steers
    proportionally, so its own actions differ)."""
    fixed = run(GEAR_ID, driver, seed)
    variable = run(GEAR_ID, fixed["action"], seed, steering="variable", steer_levels=3)
    assert variable["steer"].dtype.kind == "f" and fixed["steer"].dtype.kind == "i"
    assert set(np.unique(fixed["steer"])) >= {-1, 1}  # both turns taken
    assert_same(fixed, variable)


def test_the_observation_shows_the_steer_fraction():
    """A 5-level variable steer: index i reads (4 - 2 i)/4 in the ``steer`` row and in
    ``info``; its belts turn the hull that way (left +, ISO 8855), more for more steer."""
    env = gym.make(GEAR_ID, course="open", friction=0.84, steering="variable", steer_levels=5)
    j = env.unwrapped.observation_names.index("steer")
    rates = {}
    for i, s in enumerate((1.0, 0.5, 0.0, -0.5, -1.0)):
        env.reset(seed=0, options={"initial_speed": 3.0, "gear": 3})
        for _ in range(20):
            obs, _, _, _, info = env.step(np.array([2, i, 4]))
        assert obs[j] == np.float32(s) and info["steer"] == s
        rates[s] = info["yaw_rate"]
    env.close()
    assert rates[1.0] > rates[0.5] > 0.05 > abs(rates[0.0])
    assert rates[-1.0] < rates[-0.5] < -0.05
    assert rates[0.5] == pytest.approx(-rates[-0.5], rel=1e-6)  # mirror symmetry


def test_the_vector_env_takes_the_variable_steer():
    venv = gym.make_vec(
        GEAR_ID,
        num_envs=2,
        vectorization_mode="vector_entry_point",
        steering="variable",
        steer_levels=7,
    )
    np.testing.assert_array_equal(venv.single_action_space.nvec, [7, 7, 5])
    venv.reset(seed=0)
    _, _, _, _, info = venv.step(np.array([[2, 1, 3], [2, 6, 3]]))
    np.testing.assert_allclose(info["steer"], [2 / 3, -1.0], rtol=1e-15)
    venv.close()


@pytest.mark.parametrize(
    "kwargs,word",
    [
        ({"steering": "variable", "steer_levels": 4}, "steer_levels must be an odd int in 3..101"),
        ({"steering": "variable", "steer_levels": 1}, "steer_levels must be an odd int"),
        ({"steering": "variable", "steer_levels": 5.0}, "steer_levels must be an odd int"),
        ({"steer_levels": 5}, "steer_levels .*used by steering='variable' only"),
        ({"steer_authority": 0.0}, r"steer_authority must be a finite number in \(0, 10\]"),
        ({"steer_authority": -1.0}, "steer_authority must be"),
        ({"steer_authority": float("nan")}, "steer_authority must be"),
        ({"steering": "hydrostatic"}, r"steering must be one of \['fixed', 'variable'\]"),
    ],
    ids=str,
)
def test_bad_steering_settings_raise_naming_them(kwargs, word):
    with pytest.raises(ValueError, match=word):
        gym.make(GEAR_ID, **kwargs)


@pytest.mark.parametrize("env_id", [TRACKS_ID, COURSE_ID])
@pytest.mark.parametrize(
    "kwargs", [{"steer_levels": 5}, {"steering": "variable"}, {"steer_authority": 2.0}], ids=str
)
def test_steering_settings_without_the_gear_controls_raise(env_id, kwargs):
    (name,) = kwargs
    with pytest.raises(ValueError, match=f"{name} is used by gear actions only"):
        gym.make(env_id, **kwargs)
    with_gear = {"action_mode": "gear", "steering": "variable", **kwargs}
    gym.make(env_id, **with_gear).close()  # with them (and a variable steer): accepted
