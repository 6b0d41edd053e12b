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
        # the schedules are not needed to act (and may be classes of train.config_io)
        fixed = {"learning_rate": 0.0, "lr_schedule": lambda _: 0.0, "clip_range": lambda _: 0.0}
        self.model = PPO.load(model_path, device="cpu", custom_objects=fixed)
        self.normaliser = None
        if norm_path is not None:
            with open(norm_path, "rb") as f:
                self.normaliser = pickle.load(f)  # a VecNormalize without its venv
        self.offset = None  # the pace-residual action map, if the run trained with it
        cfg_file = model_path.with_name("config.yml")
        if cfg_file.is_file():
            import yaml

            from .pace_action import WRAPPER

            hp = (yaml.safe_load(cfg_file.read_text()) or {}).get("hyperparams") or {}
            if hp.get("env_wrapper") == WRAPPER:
                self.offset = WRAPPER
        want = self.model.observation_space.shape
        if want != (len(self.obs.names),):
            raise ValueError(
                f"ppo driver: model {self.path!r} takes observations of shape {want}, "
                f"this env gives ({len(self.obs.names)},): trained on another env or kwargs?"
            )

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        raw = np.asarray(observation, dtype=np.float32)
        obs = raw if self.normaliser is None else self.normaliser.normalize_obs(raw)
        action, state = self.model.predict(obs, state, episode_start, deterministic)
        if self.offset is not None:
            from .pace_action import apply, pace_offset

            offset = pace_offset(raw, self.obs, self.cfg.max_track_speed)
            action = apply(action, offset if raw.ndim == 2 else offset[0])
        return action, state

    def __repr__(self) -> str:
        return f"ppo:{self.path}"
