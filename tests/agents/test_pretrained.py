"""The shipped PPO baselines (agents/pretrained/) load and act through load_driver, on
one observation and a batch, and still drive: on 100 seeded episodes of their env's
default task they finish at least as often as the README's figure allows for (a
model that no longer fits the physics or the task fails here: retrain it)."""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import tracked_env  # noqa: F401
from agents import evaluate, load_driver

PRETRAINED = Path(__file__).resolve().parents[2] / "agents" / "pretrained"
#: model directory -> (env id, least success rate on 100 episodes). The README's 500-episode
#: figures (seeds from 1000003) are well above these; 100 episodes have a Wilson half-width
#: of about 0.1, so the bound sits below the measured rate by more than that.
SHIPPED = {"corner": ("CVRT-Corner-v0", 0.7), "gear": ("CVRT-CornerGear-v0", 0.45)}


@pytest.mark.parametrize("name", sorted(SHIPPED))
def test_shipped_model_loads_and_acts(name):
    env_id, _ = SHIPPED[name]
    path = PRETRAINED / name
    for f in ("model.zip", "vecnormalize.pkl", "config.yml", "curve.png"):
        assert (path / f).is_file(), f"{path / f} missing"
    env = gym.make(env_id)
    obs, _ = env.reset(seed=0)
    drv = load_driver(f"ppo:{path}", env)
    a, _ = drv.predict(obs)
    assert env.action_space.contains(np.asarray(a, env.action_space.dtype))
    batch, _ = drv.predict(np.stack([obs, obs]))
    # deterministic, the same per row (to float32 rounding: a batch matmul sums in
    # another order than a single row's)
    np.testing.assert_allclose(batch[0], a, rtol=1e-6, atol=1e-7)


@pytest.mark.parametrize("name", sorted(SHIPPED))
def test_shipped_model_still_drives(name):
    env_id, least = SHIPPED[name]
    r = evaluate(f"ppo:{PRETRAINED / name}", env_id, 100, seed=1000003)
    assert r["success_rate"] >= least, r
