"""A trained SB3 PPO policy as a driver (``ppo:PATH`` or ``ppo:NAME``): ``PATH`` is a
model directory written by ``python -m train.ppo`` (``model.zip``, and
``vecnormalize.pkl`` when the run normalised observations) or a ``.zip`` file; ``NAME``
is a shipped model (``corner``, ``gear``: ``agents/pretrained/<NAME>`` of the installed
package), so ``ppo:corner`` works from any directory. A path that exists wins over a
shipped name."""

from __future__ import annotations

import pickle
from pathlib import Path

import numpy as np

from .base import Driver

#: The files of a ``python -m train.ppo`` run directory (train.settings writes them).
MODEL_FILE = "model.zip"
NORMALISATION_FILE = "vecnormalize.pkl"
CONFIG_FILE = "config.yml"
#: the shipped models, inside the installed package
PRETRAINED = Path(__file__).resolve().with_name("pretrained")


def shipped_models() -> list[str]:
    """The names ``ppo:NAME`` accepts: the model directories of ``agents/pretrained``."""
    return sorted(p.parent.name for p in PRETRAINED.glob(f"*/{MODEL_FILE}"))


def model_path(path: str | Path) -> Path:
    """``path`` if it exists, else the shipped model it names (a bare name such as
    ``corner``), else ``path`` unchanged (for the caller to report)."""
    p = Path(path)
    if not p.exists() and len(p.parts) == 1 and (PRETRAINED / p.name / MODEL_FILE).is_file():
        return PRETRAINED / p.name
    return p


def model_files(path: str | Path) -> tuple[Path, Path | None]:
    """(model zip, normalisation statistics or None) of a model directory, zip or
    shipped model's name."""
    p = model_path(path)
    if p.is_dir():
        model, norm = p / MODEL_FILE, p / NORMALISATION_FILE
    else:
        model, norm = p, p.with_name(NORMALISATION_FILE)
    if not model.is_file():
        names = ", ".join(f"ppo:{n}" for n in shipped_models())
        raise ValueError(
            f"ppo driver: no model at {str(path)!r} (expected a directory "
            f"holding {MODEL_FILE}, a .zip file, or a shipped model: {names})"
        )
    return model, (norm if norm.is_file() else None)


def run_config(path: str | Path) -> dict:
    """The ``config.yml`` of the run a model directory, zip or shipped model's name
    belongs to ({} if none)."""
    p = model_path(path)
    f = p / CONFIG_FILE if p.is_dir() else p.with_name(CONFIG_FILE)
    if not f.is_file():
        return {}
    import yaml

    return yaml.safe_load(f.read_text()) or {}


class PPODriver(Driver):
    name = "ppo"

    def __init__(self, env, path: str):
        super().__init__(env)
        from stable_baselines3 import PPO

        zip_path, norm_path = model_files(path)
        self.path = str(path)
        # the schedules are not needed to act (and may be classes of train.config_io)
        fixed = {"learning_rate": 0.0, "lr_schedule": lambda _: 0.0, "clip_range": lambda _: 0.0}
        self.model = PPO.load(zip_path, device="cpu", custom_objects=fixed)
        self.normaliser = None
        if norm_path is not None:
            with open(norm_path, "rb") as f:
                self.normaliser = pickle.load(f)  # a VecNormalize without its venv
        from tracked_env.adapters.pace_relative import WRAPPERS, PaceRelativeMap

        # the pace-relative action map, if the run trained with it
        hp = run_config(zip_path).get("hyperparams") or {}
        self.pace = PaceRelativeMap.of(self.cfg) if hp.get("env_wrapper") in WRAPPERS else None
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
        if self.pace is not None:
            action = self.pace.env_action(action, raw)
        return action, state

    def __repr__(self) -> str:
        return f"ppo:{self.path}"
