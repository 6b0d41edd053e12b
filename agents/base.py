"""What every driver shares: SB3's ``predict`` on one observation or a batch, and
reading the observation by name (the env's observation table gives names and scales).

Classical drivers read only the observation, the information an agent gets, and the
env's configuration (the vehicle and its controls: what a driver knows of the
vehicle), never ``info`` or the friction map.
"""

from __future__ import annotations

import numpy as np

from tracked_env.adapters.pace_relative import env_config
from tracked_env.config import EnvConfig

from .human_limits import HumanLimits, check, resolve_preset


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
        params = resolve_preset(params, self.name) if self.presets else params
        unknown = sorted(set(params) - set(self.defaults()))
        if unknown:
            raise ValueError(
                f"unknown {self.name} driver parameter(s) {unknown}; valid: "
                f"{sorted(self.defaults())}"
            )
        self.params = {**self.defaults(), **params}
        for k, v in self.params.items():
            number = isinstance(v, (int, float)) and not isinstance(v, bool)
            if not number or not (np.isfinite(v) or (k in self.unbounded and v == np.inf)):
                raise ValueError(f"{self.name} driver parameter {k} must be a number, got {v!r}")
        self.obs = ObservationView(self.cfg)
        self.limits = None
        if "delay" in self.params:  # a driver with human limits (agents.human_limits)
            check(self.params, self.name)
            self.limits = HumanLimits(self.params, self.cfg.control_dt)

    name = "driver"
    #: named parameter sets (``preset=NAME``), resolved before the parameters' checks
    presets: dict = {}
    #: parameters that may be ``inf``
    unbounded: tuple = ()
    #: the action columns the neuromuscular lag filters, and whether actions are levels
    lagged: tuple = ()
    discrete: bool = False

    @classmethod
    def defaults(cls) -> dict:
        return {}

    def act(self, obs: np.ndarray, noise: np.ndarray | None = None) -> np.ndarray:
        """Actions (N, k) for observations (N, D); ``noise`` (N,) standard normal draws
        for the steering noise of drivers with human limits (None: none)."""
        raise NotImplementedError

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        """(actions, state) for one observation (D,) or a batch (N, D). A driver with
        active human limits (:mod:`agents.human_limits`) keeps per-env state in ``state``
        (pass back what it returned) and resets the envs where ``episode_start`` is
        true; without them ``state`` is returned as given."""
        obs = np.asarray(observation, dtype=np.float64)
        single = obs.ndim == 1
        batch = obs[None, :] if single else obs
        if batch.ndim != 2 or batch.shape[1] != len(self.obs.names):
            raise ValueError(
                f"observation must have shape ({len(self.obs.names)},) or "
                f"(N, {len(self.obs.names)}), got {obs.shape}"
            )
        limits = self.limits
        if limits is None or not limits.active:
            actions = self.act(batch)
            return (actions[0] if single else actions), state
        state, perceived = limits.perceive(batch, state, episode_start)
        actions = self.act(perceived, limits.noise(state))
        actions = limits.lag(state, actions, list(self.lagged), self.discrete)
        return (actions[0] if single else actions), state

    def __repr__(self) -> str:
        params = ",".join(f"{k}={v:g}" for k, v in self.params.items())
        return f"{self.name}:{params}" if params else self.name
