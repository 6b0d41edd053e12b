"""Registration (docs/environments.md): ``import tracked_env`` registers both ids with a
``max_episode_steps`` and a ``vector_entry_point``; registering again is harmless;
``"tracked_env:CVRT-Corner-v0"`` works without the import; SB3 is not imported."""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

import gymnasium as gym
import pytest

import tracked_env
from tests.env_helpers import ALL_ENV_IDS, ENV_IDS

ROOT = Path(__file__).resolve().parents[2]


def run_fresh(code: str) -> subprocess.CompletedProcess:
    """Run ``code`` in a fresh interpreter (nothing imported yet) from the repo root."""
    return subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_ids_registered_with_time_limit_and_vector_entry_point(env_id):
    spec = gym.spec(env_id)
    assert isinstance(spec.max_episode_steps, int) and spec.max_episode_steps > 0
    assert spec.max_episode_steps == tracked_env.MAX_EPISODE_STEPS
    assert spec.entry_point is not None
    assert spec.vector_entry_point is not None
    # both entry points load and are what make / make_vec build
    env = gym.make(env_id)
    assert isinstance(env.unwrapped, gym.Env)
    assert env.spec.max_episode_steps == spec.max_episode_steps
    venv = gym.make_vec(env_id, num_envs=2, vectorization_mode="vector_entry_point")
    assert isinstance(venv.unwrapped, gym.vector.VectorEnv)
    env.close()
    venv.close()


def test_exactly_the_registered_ids():
    assert set(tracked_env.ENV_IDS) == set(ALL_ENV_IDS)
    assert all(i in gym.registry for i in ALL_ENV_IDS)


def test_register_envs_twice_is_harmless():
    before = {i: gym.spec(i) for i in ENV_IDS}
    n_before = len(gym.registry)
    tracked_env.register_envs()
    tracked_env.register_envs()
    assert len(gym.registry) == n_before
    for i in ENV_IDS:
        assert gym.spec(i) == before[i]
    gym.make(ENV_IDS[0]).close()


@pytest.mark.integration
def test_reimport_does_not_re_register():
    """Importing twice in a fresh process gives no "overriding environment" warning."""
    proc = run_fresh(
        """
        import warnings, importlib
        warnings.simplefilter("error")
        import tracked_env, tracked_env.registration
        importlib.reload(tracked_env.registration)
        tracked_env.registration.register_envs()
        importlib.reload(tracked_env)
        print("ok")
        """
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "ok"


@pytest.mark.integration
def test_make_with_module_prefix_in_fresh_process():
    proc = run_fresh(
        """
        import sys
        import gymnasium as gym
        assert "tracked_env" not in sys.modules
        env = gym.make("tracked_env:CVRT-Corner-v0")
        obs, info = env.reset(seed=0)
        obs, r, term, trunc, info = env.step(env.action_space.sample())
        assert obs.shape == env.observation_space.shape
        env2 = gym.make("tracked_env:CVRT-CornerGear-v0")
        env2.reset(seed=0)
        env2.step(env2.action_space.sample())
        print(env.spec.max_episode_steps)
        """
    )
    assert proc.returncode == 0, proc.stderr
    assert int(proc.stdout.strip()) == tracked_env.MAX_EPISODE_STEPS


@pytest.mark.integration
def test_import_does_not_import_stable_baselines3():
    proc = run_fresh(
        """
        import sys
        import gymnasium as gym
        import tracked_env
        import tracked_env.envs
        env = gym.make("CVRT-Corner-v0")
        env.reset(seed=0)
        env.step(env.action_space.sample())
        venv = gym.make_vec("CVRT-CornerGear-v0", num_envs=2,
                            vectorization_mode="vector_entry_point")
        venv.reset(seed=0)
        venv.step(venv.action_space.sample())
        bad = sorted(m for m in sys.modules if m.split(".")[0] in ("stable_baselines3", "torch"))
        print(bad)
        """
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "[]"
