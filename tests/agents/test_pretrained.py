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
from agents.ppo import model_files, run_config, shipped_models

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


@pytest.mark.integration
@pytest.mark.parametrize("name", sorted(SHIPPED))
def test_shipped_model_still_drives(name):
    env_id, least = SHIPPED[name]
    r = evaluate(f"ppo:{PRETRAINED / name}", env_id, 100, seed=1000003)
    assert r["success_rate"] >= least, r


def test_shipped_models_by_name_from_another_directory(tmp_path, monkeypatch):
    """``ppo:corner`` and ``ppo:gear`` are the installed package's models wherever the
    command runs (a relative ``ppo:agents/pretrained/corner`` works from the root only)."""
    monkeypatch.chdir(tmp_path)
    assert shipped_models() == sorted(SHIPPED)
    for name, (env_id, _) in SHIPPED.items():
        assert model_files(name)[0] == PRETRAINED / name / "model.zip"
        assert run_config(name)["env_id"] == env_id  # what eval.loc runs it on
        env = gym.make(env_id)
        obs, _ = env.reset(seed=0)
        by_name = load_driver(f"ppo:{name}", env)
        by_path = load_driver(f"ppo:{PRETRAINED / name}", env)
        assert repr(by_name) == f"ppo:{name}"
        np.testing.assert_array_equal(by_name.predict(obs)[0], by_path.predict(obs)[0])
    with pytest.raises(ValueError, match="no model at 'agents/pretrained/corner'.*ppo:corner"):
        load_driver("ppo:agents/pretrained/corner", gym.make("CVRT-Corner-v0"))
    with pytest.raises(ValueError, match="no model at 'nope'.*ppo:corner, ppo:gear"):
        load_driver("ppo:nope", gym.make("CVRT-Corner-v0"))


def test_a_path_that_exists_wins_over_a_shipped_name(tmp_path, monkeypatch):
    import shutil

    shutil.copytree(PRETRAINED / "gear", tmp_path / "corner")  # a run of one's own, "corner"
    monkeypatch.chdir(tmp_path)
    assert run_config("corner")["env_id"] == "CVRT-CornerGear-v0"
    assert model_files("corner")[0].resolve() == tmp_path.resolve() / "corner" / "model.zip"
