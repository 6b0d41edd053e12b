"""The single-vehicle Gymnasium envs: ``CVRT-Corner-v0`` and ``CVRT-CornerGear-v0``."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from ..actions import action_space, check_actions
from ..config import EnvConfig, make_config, parse_options
from ..task import CornerTask, observation_table
from .docs import ENV_DOC


def info_row(info: dict[str, np.ndarray], i: int) -> dict[str, Any]:
    """Vehicle ``i``'s entries of a batch ``info``: floats, bools, (k,) arrays, str/None."""
    row: dict[str, Any] = {}
    for k, v in info.items():
        x = v[i]
        if isinstance(x, np.ndarray):
            row[k] = x
        elif v.dtype == bool:
            row[k] = bool(x)
        elif v.dtype == object:
            row[k] = x
        else:
            row[k] = float(x)
    return row


class CornerEnv(gym.Env):
    __doc__ = ENV_DOC

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}
    action_mode = "tracks"

    def __init__(self, render_mode: str | None = None, **kwargs: Any):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode must be None or one of {self.metadata['render_modes']} "
                f"('human' comes through gymnasium.make), got {render_mode!r}"
            )
        self.render_mode = render_mode
        self.cfg: EnvConfig = make_config(self.action_mode, **kwargs)
        self.task = CornerTask(self.cfg, 1)
        self.action_space = action_space(self.cfg)
        self.observation_space = spaces.Box(
            -np.inf, np.inf, shape=(self.task.obs_dim,), dtype=np.float32
        )
        self.metadata = {**self.metadata, "render_fps": round(1.0 / self.cfg.control_dt)}
        self._path: list[tuple[float, float]] = []
        self._renderer = None

    @property
    def observation_names(self) -> list[str]:
        return [name for name, _, _ in observation_table(self.cfg)]

    @property
    def episode(self) -> dict:
        """This episode's conditions: course geometry and friction scenario."""
        return self.task.episode(0)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        opts = parse_options(options, self.cfg)
        self.task.reset_vehicle(0, self.np_random, opts)
        info = info_row(self.task.info(), 0)
        self._path = [(info["x"], info["y"])]
        return self.task.observe()[0], info

    def step(self, action):
        a = check_actions(action, self.cfg, 1, single=True)
        obs, reward, terminated = self.task.step(a)
        info = info_row(self.task.info(), 0)
        if self.render_mode is not None:
            self._path.append((info["x"], info["y"]))
        return obs[0], float(reward[0]), bool(terminated[0]), False, info

    def render(self):
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode='rgb_array'")
            return None
        from ..rendering import Renderer

        if self._renderer is None:
            self._renderer = Renderer()
        return self._renderer.frame(self.task, 0, np.asarray(self._path))


class CornerGearEnv(CornerEnv):
    __doc__ = ENV_DOC
    action_mode = "gear"
