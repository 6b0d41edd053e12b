"""The pace-residual action of a learned driver on ``CVRT-Corner-v0``: the policy
outputs belt speeds *relative to the demanded pace*, ``env action = clip(a + v_t /
max_track_speed, -1, 1)``, so an untrained policy (mean 0) drives straight at the pace
instead of standing on the brakes. A parametrisation of the policy, not of the env:
the env's action space is unchanged, and the PPO driver applies the same map.

- :class:`PaceResidual`: a ``gymnasium.ActionWrapper`` (the RL Zoo's ``env_wrapper``);
- :class:`VecPaceResidual`: the same on an SB3 ``VecEnv`` of the native batch (what
  ``python -m train.ppo`` uses), reading the pace from the raw observation;
- :func:`pace_offset`: the offset itself, shared by both and the PPO driver.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env import VecEnvWrapper

from .base import ObservationView, env_config

#: the hyperparameter file's ``env_wrapper`` value that selects this action map
WRAPPER = "agents.pace_action.PaceResidual"


def pace_offset(raw_obs: np.ndarray, view: ObservationView, max_track_speed: float) -> np.ndarray:
    """(N, 2) the env action that holds the pace on both belts, from raw observations."""
    pace = view(np.atleast_2d(raw_obs), "target_speed") / max_track_speed
    return np.repeat(pace[:, None], 2, axis=1)


def _setup(wrapper, env) -> None:
    """The pace reader of a wrapper around ``env`` (a belt-speed env only)."""
    cfg = env_config(env)
    if cfg.action_mode != "tracks":
        name = type(wrapper).__name__
        raise ValueError(f"{name} applies to CVRT-Corner-v0 (belt-speed actions)")
    wrapper._view = ObservationView(cfg)
    wrapper._max = cfg.max_track_speed
    wrapper._obs = None


def apply(action: np.ndarray, offset: np.ndarray) -> np.ndarray:
    return np.clip(np.asarray(action, dtype=np.float64) + offset, -1.0, 1.0).astype(np.float32)


class PaceResidual(gym.ActionWrapper):
    """Single-env form: the policy's action is relative to the pace."""

    def __init__(self, env: gym.Env):
        super().__init__(env)
        _setup(self, env)

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        self._obs = obs
        return obs, info

    def step(self, action):
        obs, reward, term, trunc, info = self.env.step(self.action(action))
        self._obs = obs
        return obs, reward, term, trunc, info

    def action(self, action):
        return apply(action, pace_offset(self._obs, self._view, self._max))[0]


class VecPaceResidual(VecEnvWrapper):
    """Batch form over an SB3 VecEnv of raw (un-normalised) observations."""

    def __init__(self, venv):
        super().__init__(venv)
        _setup(self, venv)

    def reset(self):
        self._obs = self.venv.reset()
        return self._obs

    def step_async(self, actions: np.ndarray) -> None:
        self.venv.step_async(apply(actions, pace_offset(self._obs, self._view, self._max)))

    def step_wait(self):
        obs, reward, done, infos = self.venv.step_wait()
        self._obs = obs  # after an autoreset: the new episode's first observation
        return obs, reward, done, infos
