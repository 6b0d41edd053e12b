"""What every driver shares: SB3's ``predict`` on one observation or a batch, and
reading the observation by name (the env's observation table gives names and scales).

Classical drivers read only the observation, the information an agent gets, and the
env's configuration (the vehicle and its controls: what a driver knows of the
vehicle), never ``info`` or the friction map.
"""

from __future__ import annotations

import numpy as np

from tracked_env.config import EnvConfig


def env_config(env) -> EnvConfig:
    """The :class:`EnvConfig` of a single env, a native vector env or an SB3 VecEnv."""
    for candidate in (env, getattr(env, "unwrapped", None)):
        cfg = getattr(candidate, "cfg", None)
        if isinstance(cfg, EnvConfig):
            return cfg
    if hasattr(env, "get_attr"):  # SB3 VecEnv
        return env.get_attr("cfg", [0])[0]
    raise ValueError(f"cannot find the tracked_env configuration of {env!r}")


class ObservationView:
    """Named, unscaled columns of a batch of observations."""

    def __init__(self, cfg: EnvConfig):
        from tracked_env.task import observation_table

        table = observation_table(cfg)
        self.names = [row[0] for row in table]
        self.index = {name: i for i, name in enumerate(self.names)}
        self.scale = np.array([row[2] for row in table], dtype=np.float64)
        self.preview = np.asarray(cfg.preview_distances, dtype=np.float64)
        self.curvature_cols = [self.index[f"curvature_{d:g}m"] for d in cfg.preview_distances]

    def __call__(self, obs: np.ndarray, name: str) -> np.ndarray:
        i = self.index[name]
        return obs[:, i] * self.scale[i]

    def curvature(self, obs: np.ndarray) -> np.ndarray:
        """(N, K) [1/m] the curvature preview at ``self.preview`` metres ahead."""
        return obs[:, self.curvature_cols] * self.scale[self.curvature_cols]


class Driver:
    """Base of the drivers: ``predict`` with SB3's signature, single or batched."""

    #: the env action mode this driver drives ("tracks" or "gear"), None for any
    action_mode: str | None = None

    def __init__(self, env, **params):
        self.cfg = env_config(env)
        if self.action_mode is not None and self.cfg.action_mode != self.action_mode:
            env_id = "CVRT-Corner-v0" if self.action_mode == "tracks" else "CVRT-CornerGear-v0"
            raise ValueError(
                f"the {self.name} driver drives {env_id} (action_mode {self.action_mode!r}); "
                f"this env's action_mode is {self.cfg.action_mode!r}"
            )
        unknown = sorted(set(params) - set(self.defaults()))
        if unknown:
            raise ValueError(
                f"unknown {self.name} driver parameter(s) {unknown}; valid: "
                f"{sorted(self.defaults())}"
            )
        self.params = {**self.defaults(), **params}
        for k, v in self.params.items():
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not np.isfinite(v):
                raise ValueError(f"{self.name} driver parameter {k} must be a number, got {v!r}")
        self.obs = ObservationView(self.cfg)

    name = "driver"

    @classmethod
    def defaults(cls) -> dict:
        return {}

    def act(self, obs: np.ndarray) -> np.ndarray:
        """Actions (N, k) for observations (N, D)."""
        raise NotImplementedError

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        obs = np.asarray(observation, dtype=np.float64)
        single = obs.ndim == 1
        batch = obs[None, :] if single else obs
        if batch.ndim != 2 or batch.shape[1] != len(self.obs.names):
            raise ValueError(
                f"observation must have shape ({len(self.obs.names)},) or "
                f"(N, {len(self.obs.names)}), got {obs.shape}"
            )
        actions = self.act(batch)
        return (actions[0] if single else actions), state

    def __repr__(self) -> str:
        params = ",".join(f"{k}={v:g}" for k, v in self.params.items())
        return f"{self.name}:{params}" if params else self.name
