"""Shared set-up for the training tests: a small hyperparameter file (rollouts of
8 x 64 = 512 steps, so a few thousand steps are several updates in a few seconds) and,
only while the ``agents`` package is absent, a stand-in for ``agents.evaluate``."""

from __future__ import annotations

import importlib.util
import sys
import types
from pathlib import Path

import pytest
import yaml

from train.config_io import read_yaml
from train.settings import DEFAULT_CONFIG

N_ENVS, N_STEPS = 8, 64
ROLLOUT = N_ENVS * N_STEPS


def write_small_config(path: Path) -> Path:
    """The shipped file with small rollouts and minibatches (same keys and conventions),
    written to ``path``."""
    data = read_yaml(DEFAULT_CONFIG)
    for entry in data.values():
        entry.update(n_envs=N_ENVS, n_steps=N_STEPS, batch_size=256, n_epochs=2)
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.fixture
def small_config(tmp_path) -> Path:
    return write_small_config(tmp_path / "small.yml")


def _stand_in_evaluate(spec, env_id, episodes, seed, env_kwargs=None):
    if spec.startswith("ppo:"):
        assert (Path(spec[4:]) / "model.zip").is_file()
    return {
        "episodes": episodes, "successes": episodes // 2, "success_rate": 0.5,
        "success_ci": (0.2, 0.8), "losses_of_control": 1, "loc_rate": 1 / episodes,
        "loc_ci": (0.0, 0.6), "by_kind": {"spin_out": 1}, "mean_speed": 3.0,
        "mean_time_s": 20.0,
    }  # fmt: skip


@pytest.fixture
def agents_available(monkeypatch):
    """The real ``agents`` when installed, else a stand-in module (never committed as a
    package: the lead's ``agents/`` takes its place)."""
    if importlib.util.find_spec("agents") is None:
        fake = types.ModuleType("agents")
        fake.evaluate = _stand_in_evaluate
        monkeypatch.setitem(sys.modules, "agents", fake)
    return sys.modules.get("agents")
