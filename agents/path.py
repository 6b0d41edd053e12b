"""The path driver (``CVRT-Corner-v0``): a speed plan from the curvature preview and an
*assumed* friction, pure-pursuit steering mapped to a belt-speed difference, and lead
compensation for the 1 s transmission lag.

Parameters (``path:name=value,...``):

- ``assumed_friction`` [-]: the friction the driver believes it has (0.5: a middling
  road; lower is cautious, higher over-confident);
- ``margin`` [-]: the share of that friction it uses in a corner;
- ``brake`` [-]: the share of it it plans to brake with before a corner;
- ``lag`` [s]: the delay it allows before a speed change takes effect (the
  transmission's 1 s time constant);
- ``lookahead`` [s]: pure-pursuit lookahead time (at least ``min_lookahead`` metres);
- ``yaw_gain`` [-]: belt-difference feedback on the yaw-rate error, per unit of the
  kinematic difference ``B r``;
- ``speed_gain`` [-]: the belts' mean is the planned speed plus this times its error;
- ``slip_limit`` [rad], ``slip_gain`` [1/s]: beyond this side slip the driver
  counter-steers, asking for ``slip_gain`` rad/s of yaw rate per radian of excess;
- ``lead`` [-]: each belt is commanded ``target + lead (target - belt)``, so the
  transmission lag closes about ``1 + lead`` times faster;
- human limits (``delay``, ``nm_lag``, ``preview_time``, ``noise``, ``noise_floor``,
  ``noise_seed``) and presets (``preset=novice``, ``preset=expert``): see
  :mod:`agents.human_limits`, sources there. The steering noise acts on half the belt
  difference over the top belt speed; the lag on both belt commands.
"""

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
