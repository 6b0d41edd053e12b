"""A trained SB3 PPO policy as a driver (``ppo:PATH``): ``PATH`` is a model directory
written by ``python -m train.ppo`` (``model.zip``, and ``vecnormalize.pkl`` when the
run normalised observations) or a ``.zip`` file."""

from __future__ import annotations

import pickle
from pathlib import Path

import numpy as np

from .base import Driver

NORMALISATION_FILE = "vecnormalize.pkl"
MODEL_FILE = "model.zip"


def model_files(path: str | Path) -> tuple[Path, Path | None]:
    """(model zip, normalisation statistics or None) of a model directory or zip."""
    p = Path(path)
    if p.is_dir():
        model, norm = p / MODEL_FILE, p / NORMALISATION_FILE
    else:
        model, norm = p, p.with_name(NORMALISATION_FILE)
    if not model.is_file():
        raise ValueError(
            f"ppo driver: no model at {str(path)!r} (expected a directory "
            f"holding {MODEL_FILE}, or a .zip file)"
        )
    return model, (norm if norm.is_file() else None)


class PPODriver(Driver):
    name = "ppo"

    def __init__(self, env, path: str):
        super().__init__(env)
        from stable_baselines3 import PPO

        model_path, norm_path = model_files(path)
        self.path = str(path)
        self.model = PPO.load(model_path, device="cpu")
        self.normaliser = None
        if norm_path is not None:
            with open(norm_path, "rb") as f:
                self.normaliser = pickle.load(f)  # a VecNormalize without its venv
        want = self.model.observation_space.shape
        if want != (len(self.obs.names),):
            raise ValueError(
                f"ppo driver: model {self.path!r} takes observations of shape {want}, "
                f"this env gives ({len(self.obs.names)},): trained on another env or kwargs?"
            )

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        obs = np.asarray(observation, dtype=np.float32)
        if self.normaliser is not None:
            obs = self.normaliser.normalize_obs(obs)
        return self.model.predict(obs, state, episode_start, deterministic)

    def __repr__(self) -> str:
        return f"ppo:{self.path}"
