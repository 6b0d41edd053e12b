"""The pace-relative action: one map (tracked_env.adapters.pace_relative.PaceRelativeMap) behind the
single-env and native-vector Gymnasium wrappers, SB3's VecEnv form and the ppo: driver;
importable without SB3; stacked as a CleanRL user stacks it (the docs' example)."""

from __future__ import annotations

import importlib
import re
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import tracked_env  # noqa: F401
from tracked_env.adapters.pace_relative import (
    PaceRelativeAction,
    PaceRelativeMap,
    PaceRelativeVectorAction,
)
from tracked_env.adapters.sb3 import VecPaceRelativeAction, make_vec_env

ID = "CVRT-Corner-v0"
TRAINING_PAGE = Path(__file__).resolve().parents[2] / "docs" / "training.md"


def test_the_map_by_hand():
    env = gym.make(ID)
    pace = PaceRelativeMap.of(env.unwrapped.cfg)
    obs = np.zeros((3, env.observation_space.shape[0]), np.float32)
    # target_speed 6 m/s (observed / 10) of max_track_speed 15 m/s: offset 0.4 on both belts
    obs[:, 15] = 0.6
    a = np.array([[0.0, 0.0], [0.5, -0.5], [0.9, -1.0]])
    expected = np.array([[0.4, 0.4], [0.9, -0.1], [1.0, -0.6]], np.float32)
    np.testing.assert_allclose(pace.env_action(a, obs), expected, atol=1e-7)
    assert pace.env_action(a, obs).dtype == np.float32
    np.testing.assert_allclose(pace.env_action(a[1], obs[1]), expected[1], atol=1e-7)  # one


def test_a_gear_env_and_a_step_before_reset_are_refused():
    with pytest.raises(ValueError, match="applies to CVRT-Corner-v0.*'gear'"):
        PaceRelativeAction(gym.make("CVRT-CornerGear-v0"))
    with pytest.raises(ValueError, match="not a tracked_env env"):
        PaceRelativeAction(gym.make("Pendulum-v1"))
    with pytest.raises(gym.error.ResetNeeded):
        PaceRelativeAction(gym.make(ID)).step(np.zeros(2, np.float32))


@pytest.mark.integration
def test_importable_and_usable_without_sb3_or_torch():
    code = (
        "import sys\n"
        "sys.modules.update(stable_baselines3=None, torch=None)  # import -> ImportError\n"
        "import gymnasium as gym\n"
        "from tracked_env.adapters.pace_relative import (\n"
        "    PaceRelativeAction, PaceRelativeVectorAction)\n"
        "env = PaceRelativeAction(gym.make('tracked_env:CVRT-Corner-v0'))\n"
        "env.reset(seed=0); env.step(env.action_space.sample())\n"
        "v = PaceRelativeVectorAction(gym.make_vec('tracked_env:CVRT-Corner-v0', 2,\n"
        "    vectorization_mode='vector_entry_point'))\n"
        "v.reset(seed=0); v.step(v.action_space.sample()); print('ok')\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout.strip() == "ok", r.stderr


def _docs_example() -> str:
    text = TRAINING_PAGE.read_text()
    block = re.search(r"<!-- cleanrl:begin -->\s*```python\n(.*?)```", text, re.S)
    assert block, (
        "docs/training.md: the CleanRL example between <!-- cleanrl:begin --> and its block"
    )
    return block.group(1)


def test_the_docs_cleanrl_example_runs():
    scope: dict = {}
    exec(compile(_docs_example(), "docs/training.md (CleanRL example)", "exec"), scope)
    envs = scope["envs"]
    assert isinstance(envs, gym.vector.SyncVectorEnv)
    # a zero action drives at the pace: after 20 s (200 steps) some episodes have ended,
    # counted by RecordEpisodeStatistics as CleanRL reads them
    assert scope["finished"] > 0


class _Received(gym.Wrapper):
    """Records the actions the env itself receives."""

    def __init__(self, env, log):
        super().__init__(env)
        self.log = log

    def step(self, action):
        self.log.append(np.array(action))
        return self.env.step(action)


def test_a_cleanrl_stack_maps_the_action_as_the_sb3_path_does():
    """CleanRL's wrapper stack (ppo_continuous_action.py's make_env) over a SyncVectorEnv
    with the wrapper inside it, against train.ppo's SB3 path on the same seeds: every
    env receives the same action until the first episode ends (then the autoresets of
    SyncVectorEnv, next-step, and SB3, same-step, part ways)."""
    n, steps = 4, 60
    logs = [[] for _ in range(n)]

    def make(i):
        def thunk():
            env = PaceRelativeAction(_Received(gym.make(f"tracked_env:{ID}"), logs[i]))
            env = gym.wrappers.FlattenObservation(env)
            env = gym.wrappers.RecordEpisodeStatistics(env)
            env = gym.wrappers.ClipAction(env)
            env = gym.wrappers.NormalizeObservation(env)
            env = gym.wrappers.TransformObservation(
                env, lambda o: np.clip(o, -10, 10), env.observation_space
            )
            env = gym.wrappers.NormalizeReward(env, gamma=0.99)
            return gym.wrappers.TransformReward(env, lambda r: np.clip(r, -10, 10))

        return thunk

    envs = gym.vector.SyncVectorEnv([make(i) for i in range(n)])
    sb3 = make_vec_env(ID, n, seed=1, monitor=False)
    received = []
    step_async = sb3.step_async
    sb3.step_async = lambda a: (received.append(np.array(a)), step_async(a))[1]
    venv = VecPaceRelativeAction(sb3)
    envs.reset(seed=1)
    venv.reset()
    rng = np.random.default_rng(0)
    ended, sent = False, []
    for _ in range(steps):
        a = rng.normal(0.0, 0.6, (n, 2)).astype(np.float32)  # a Gaussian policy's sample
        sent.append(np.clip(a, -1.0, 1.0))
        _, _, term, trunc, _ = envs.step(a)
        venv.step(np.clip(a, -1.0, 1.0))  # SB3's PPO clips to the action space
        if (term | trunc).any():
            ended = True
            break
    got = np.stack([np.stack(log) for log in logs], axis=1)
    assert got.shape == np.stack(received).shape and got.shape[0] > 10
    # the envs agree to about 1e-12 (tests/envs/test_vector.py), so the float32 pace
    # they observe may differ in its last bit: 1e-6 of an action in [-1, 1]
    np.testing.assert_allclose(got, np.stack(received), rtol=0, atol=1e-6)
    assert np.abs(got - np.stack(sent)).max() > 0.2  # paces of 4-12 m/s: offsets 0.27-0.8
    assert ended or got.shape[0] == steps


def test_the_vector_wrapper_equals_the_single_one_through_autoresets():
    """Native vector env with PaceRelativeVectorAction against SyncVectorEnv of
    PaceRelativeAction envs, next-step autoreset (CleanRL's): same observations
    across several episodes."""
    n, steps = 3, 250
    native = PaceRelativeVectorAction(
        gym.make_vec(ID, n, vectorization_mode="vector_entry_point", autoreset_mode="NextStep")
    )
    sync = gym.vector.SyncVectorEnv(
        [lambda: PaceRelativeAction(gym.make(ID)) for _ in range(n)], autoreset_mode="NextStep"
    )
    a_obs, _ = native.reset(seed=3)
    b_obs, _ = sync.reset(seed=3)
    rng = np.random.default_rng(1)
    episodes = 0
    for _ in range(steps):
        a = rng.uniform(-0.4, 0.2, (n, 2)).astype(np.float32)
        a_obs, _, a_term, a_trunc, _ = native.step(a)
        b_obs, _, b_term, b_trunc, _ = sync.step(a)
        np.testing.assert_allclose(a_obs, b_obs, rtol=0, atol=1e-5)
        np.testing.assert_array_equal(a_term | a_trunc, b_term | b_trunc)
        episodes += int((a_term | a_trunc).sum())
    assert episodes >= n  # through autoresets, not one episode each


def test_the_deprecated_names_are_the_wrapper():
    """The names older RL Zoo files and the shipped models' config.yml record still
    import, as the one class, and select the pace-relative action when loading a run."""
    from agents.pace_action import PaceResidual
    from tracked_env.adapters.pace_relative import WRAPPERS
    from tracked_env.wrappers import PaceRelativeAction as Old

    assert Old is PaceRelativeAction and PaceResidual is PaceRelativeAction
    for name in WRAPPERS:
        module, _, attr = name.rpartition(".")
        assert getattr(importlib.import_module(module), attr) is PaceRelativeAction
