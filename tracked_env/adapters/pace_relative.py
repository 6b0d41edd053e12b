"""The pace-relative action of ``CVRT-Corner-v0`` as plain Gymnasium wrappers, for any RL
library (CleanRL, the RL Zoo, SB3, one's own loop).

The policy's belt speeds are taken *relative to the demanded pace*: the env receives

    env action = clip(a + v_t / max_track_speed, -1, 1)   (both belts, ``v_t`` in m/s)

so an untrained policy (mean 0) drives straight at the pace instead of standing on the
brakes. ``v_t`` is read from the raw observation (``target_speed``), so stack the
wrapper *inside* any observation normalisation. :class:`PaceRelativeAction` wraps one
env, :class:`PaceRelativeVectorAction` the native vector env (any autoreset mode),
:class:`PaceRelativeMap` is the map itself (also applied by
``tracked_env.adapters.sb3.VecPaceRelativeAction`` and the ``ppo:`` driver). Imports
only Gymnasium and NumPy. Why, with measurements, and how to stack it in each library:
docs/training.md, "The pace-relative action"."""

from __future__ import annotations

from dataclasses import dataclass

import gymnasium as gym
import numpy as np
from gymnasium.vector import VectorActionWrapper, VectorEnv

from ..config import EnvConfig
from ..task import observation_table

PACE = "target_speed"  # the observation entry that carries the pace

#: the ``env_wrapper`` value of the shipped hyperparameters (the RL Zoo imports it)
WRAPPER = "tracked_env.adapters.pace_relative.PaceRelativeAction"
#: every ``env_wrapper`` value that selects the pace-relative action: the current one,
#: then the deprecated names recorded by older runs and the shipped models
WRAPPERS = (WRAPPER, "tracked_env.wrappers.PaceRelativeAction", "agents.pace_action.PaceResidual")


@dataclass(frozen=True)
class PaceRelativeMap:
    """The pace-relative action map of one env configuration."""

    column: int  # index of ``target_speed`` in the observation
    scale: float  # [m/s] per observation unit of that entry
    max_track_speed: float  # [m/s] belt speed at action 1

    @classmethod
    def of(cls, cfg: EnvConfig) -> PaceRelativeMap:
        """The map of a belt-speed env (``CVRT-Corner-v0``); ``ValueError`` otherwise."""
        if cfg.action_mode != "tracks":
            raise ValueError(
                "the pace-relative action applies to CVRT-Corner-v0 (belt-speed actions, "
                f"action_mode 'tracks'); this env's action_mode is {cfg.action_mode!r}"
            )
        rows = observation_table(cfg)
        column = next(i for i, row in enumerate(rows) if row[0] == PACE)
        return cls(column, float(rows[column][2]), float(cfg.max_track_speed))

    def offset(self, raw_obs: np.ndarray) -> np.ndarray:
        """(..., 2) the env action that holds the pace on both belts, for raw (not
        normalised) observations of shape (..., D)."""
        pace = np.asarray(raw_obs)[..., self.column] * np.float64(self.scale)
        pace = pace / self.max_track_speed
        return np.stack([pace, pace], axis=-1)

    def env_action(self, action: np.ndarray, raw_obs: np.ndarray) -> np.ndarray:
        """float32 (..., 2): the env action for the policy's ``action`` when the env last
        observed ``raw_obs`` (one observation or a batch, as ``action`` is)."""
        a = np.asarray(action, dtype=np.float64)
        return np.clip(a + self.offset(raw_obs), -1.0, 1.0).astype(np.float32)


def env_config(env) -> EnvConfig:
    """The :class:`EnvConfig` of a single env, a native vector env or an SB3 ``VecEnv``
    of the native batch, through any wrappers; ``ValueError`` for any other env."""
    for candidate in (env, getattr(env, "unwrapped", None)):
        cfg = getattr(candidate, "cfg", None)
        if isinstance(cfg, EnvConfig):
            return cfg
    if hasattr(env, "get_attr"):  # an SB3 VecEnv: ask its first env
        cfg = env.get_attr("cfg", [0])[0]
        if isinstance(cfg, EnvConfig):
            return cfg
    raise ValueError(
        f"{env!r} is not a tracked_env env: wrap gym.make('CVRT-Corner-v0'), its native "
        "vector env or its SB3 VecEnv"
    )


class PaceRelativeAction(gym.ActionWrapper):
    """One env: the policy's belt speeds are relative to the episode's pace."""

    def __init__(self, env: gym.Env):
        super().__init__(env)
        self.pace = PaceRelativeMap.of(env_config(env))
        self._obs: np.ndarray | None = None

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        self._obs = obs
        return obs, info

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(self.action(action))
        self._obs = obs
        return obs, reward, terminated, truncated, info

    def action(self, action):
        if self._obs is None:
            raise gym.error.ResetNeeded("call reset() before step(): the pace is not known yet")
        return self.pace.env_action(action, self._obs)


class PaceRelativeVectorAction(VectorActionWrapper):
    """The native vector env: each env's belt speeds relative to its episode's pace."""

    def __init__(self, env: VectorEnv):
        super().__init__(env)
        self.pace = PaceRelativeMap.of(env_config(env))
        self._obs: np.ndarray | None = None

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        self._obs = obs  # with a reset mask, the others' last observations stand
        return obs, info

    def step(self, actions):
        obs, reward, terminated, truncated, info = self.env.step(self.actions(actions))
        self._obs = obs  # same-step autoreset: the new episode's; next-step: the last one's
        return obs, reward, terminated, truncated, info

    def actions(self, actions):
        if self._obs is None:
            raise gym.error.ResetNeeded("call reset() before step(): the pace is not known yet")
        return self.pace.env_action(actions, self._obs)
