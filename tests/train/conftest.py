"""Shared set-up for the training tests: a small hyperparameter file (rollouts of
8 x 64 = 512 steps, so a few thousand steps are several updates in a few seconds)."""

from __future__ import annotations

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
