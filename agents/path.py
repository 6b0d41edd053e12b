"""The path driver (``CVRT-Corner-v0``): a speed plan from the curvature preview and an
*assumed* friction, pure-pursuit steering mapped to a belt-speed difference, and lead
compensation for the 1 s transmission lag (the plan and the steering law:
:mod:`agents.planning`).

Parameters (``path:name=value,...``): ``assumed_friction``, ``margin``, ``brake`` [-],
``lag`` [s], ``lookahead`` [s], ``min_lookahead`` [m], ``yaw_gain``, ``speed_gain`` [-],
``slip_limit`` [rad], ``slip_gain`` [1/s], ``lead`` [-], and the human limits and
presets of :mod:`agents.human_limits` (the steering noise acts on half the belt
difference over the top belt speed, the lag on both belt commands). Each parameter's
meaning and default: docs/drivers.md, "Parameters of path and gear"."""

from __future__ import annotations

import numpy as np

from .base import Driver
from .human_limits import HUMAN_DEFAULTS, PRESETS
from .planning import PLAN_DEFAULTS, STEER_DEFAULTS, belt_difference, plan


class PathDriver(Driver):
    name = "path"
    action_mode = "tracks"
    presets = PRESETS
    unbounded = ("preview_time",)
    lagged = (0, 1)

    @classmethod
    def defaults(cls) -> dict:
        return {
            **PLAN_DEFAULTS,
            **STEER_DEFAULTS,
            **HUMAN_DEFAULTS,
        }

    def __init__(self, env, **params):
        super().__init__(env, **params)
        p = self.params
        if not 0 < p["assumed_friction"] <= 2 or not 0 < p["margin"] <= 1.5:
            raise ValueError(f"path driver: assumed_friction and margin must be > 0, got {p}")
        self.track_width = self.cfg.vehicle.suspension.track_width  # B [m]
        self.max_speed = self.cfg.max_track_speed

    def act(self, obs: np.ndarray, noise: np.ndarray | None = None) -> np.ndarray:
        p, o = self.params, self.obs
        u, v, kappa = plan(o, obs, p)
        diff = belt_difference(o, obs, p, u, kappa, self.track_width)  # right - left
        mean = v + p["speed_gain"] * (v - u)  # the hull can outrun the belts' mean
        target = np.stack([mean - 0.5 * diff, mean + 0.5 * diff], axis=1)
        belts = np.stack([o(obs, "track_speed_left"), o(obs, "track_speed_right")], axis=1)
        command = target + p["lead"] * (target - belts)
        if noise is not None:  # on the steer s, half the belt difference over the top speed
            s = 0.5 * (command[:, 1] - command[:, 0]) / self.max_speed
            eps = (p["noise"] * np.abs(s) + p["noise_floor"]) * noise * self.max_speed
            command = command + np.stack([-eps, eps], axis=1)
        return np.clip(command / self.max_speed, -1.0, 1.0).astype(np.float32)
