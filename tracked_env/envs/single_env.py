"""The single-vehicle Gymnasium envs: ``CVRT-Corner-v0``, ``CVRT-CornerGear-v0``,
``CVRT-Course-v0`` and ``CVRT-LaneChange-v0``.

An adapter over a :class:`~tracked_env.task.DrivingTask` of one vehicle: no physics,
observation, reward or event code here.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.error import ResetNeeded

from ..config import EnvConfig, make_config, parse_options
from ..task import DrivingTask
from ..task.actions import action_space, check_actions
from .common import (
    COURSE_KWARGS,
    LANE_CHANGE_KWARGS,
    RENDER_MODES,
    check_render_mode,
    observation_space,
    with_defaults,
)
from .docs import ENV_DOC

_FIRST = np.zeros(1, dtype=np.int64)


class DrivingEnv(gym.Env):
    __doc__ = ENV_DOC

    metadata = {"render_modes": RENDER_MODES, "render_fps": 10}
    action_mode = "tracks"
    course_defaults: dict = {}  # the env id's own kwargs, under the user's

    def __init__(self, render_mode: str | None = None, **kwargs: Any):
        check_render_mode(render_mode)
        self.render_mode = render_mode
        self.cfg: EnvConfig = make_config(self.action_mode, **with_defaults(self, kwargs))
        self.task = DrivingTask(self.cfg, 1)
        self.action_space = action_space(self.cfg)
        self.observation_space = observation_space(self.task.obs_dim)
        self.metadata = {**self.metadata, "render_fps": round(1.0 / self.cfg.control_dt)}
        self._path: list[tuple[float, float]] = []
        self._renderer = None
        self._started = False

    @property
    def observation_names(self) -> list[str]:
        return [row.name for row in self.task.rows]

    @property
    def episode(self) -> dict:
        """This episode's conditions: course geometry and friction scenario."""
        return self.task.episode(0)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        opts = parse_options(options, self.cfg)
        self.task.reset(_FIRST, [self.np_random], [opts])
        self._started = True
        info = self.task.info_row(0)
        self._path = [(info["x"], info["y"])]
        return self.task.observe()[0], info

    def step(self, action):
        if not self._started:
            raise ResetNeeded(f"{type(self).__name__}: call reset() before step()")
        a = check_actions(action, self.cfg, 1, single=True)
        obs, reward, terminated = self.task.step(a)
        info = self.task.info_row(0)
        if self.render_mode is not None:
            self._path.append((info["x"], info["y"]))
        return obs[0], float(reward[0]), bool(terminated[0]), False, info

    def render(self):
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode='rgb_array'")
            return None
        from .rendering import Renderer

        if self._renderer is None:
            self._renderer = Renderer()
        return self._renderer.frame(self.task, 0, np.asarray(self._path))


class CornerEnv(DrivingEnv):
    __doc__ = ENV_DOC


class CornerGearEnv(DrivingEnv):
    __doc__ = ENV_DOC
    action_mode = "gear"


class CourseEnv(DrivingEnv):
    """``CVRT-Course-v0``: any course (``course=`` a preset name or a list of pieces;
    default the S-bend); ``action_mode="gear"`` for the gear controls."""

    course_defaults = COURSE_KWARGS


class LaneChangeEnv(DrivingEnv):
    """``CVRT-LaneChange-v0``: the double lane change (``layout="iso3888-1"`` or
    ``"iso3888-2"``), cones and cone strikes; ``action_mode="gear"`` for the gear
    controls."""

    course_defaults = LANE_CHANGE_KWARGS
