"""The gear driver (``CVRT-CornerGear-v0``): what a CVR(T) driver does with a gear lever,
a fixed-ratio steer and a throttle; stateless (the engaged steer is observed).

- **Gear**: the lowest gear whose top speed reaches the demanded pace, shifted down
  when the corner ahead is tighter than the gear's turning circle ([P] Table 1).
- **Throttle**: the path driver's planned speed as a fraction of the gear's top speed,
  with a lead on the speed error for the transmission lag.
- **Steer**: the fixed steer engaged when the curvature still missing (pure-pursuit
  demand less r/u) exceeds ``engage`` times the gear's turning curvature, held until it
  falls below ``-release`` times it; on a variable steer, the path driver's law as a
  fraction of the unit's full difference, to the nearest level.

Parameters (``gear:name=value,...``), defaults and the experiment behind the variable
steer's law: docs/drivers.md, "Parameters of path and gear"; docs/actions.md."""

from __future__ import annotations

import numpy as np

from tracked_env.physics import gear_table
from tracked_env.task.actions import full_steer_curvature

from .base import Driver
from .human_limits import HUMAN_DEFAULTS, PRESETS
from .planning import PLAN_DEFAULTS, STEER_DEFAULTS, belt_difference, plan, seen_curvature

STEER_LEFT, STEER_NONE, STEER_RIGHT = 0, 1, 2  # the fixed steer's action indices


class GearDriver(Driver):
    name = "gear"
    action_mode = "gear"
    presets = PRESETS
    unbounded = ("preview_time",)
    lagged = (1, 2)  # steer and throttle, not the gear lever
    discrete = True

    @classmethod
    def defaults(cls) -> dict:
        return {
            **PLAN_DEFAULTS,
            "engage": 0.3,
            "release": 0.1,
            "radius_margin": 1.0,
            **STEER_DEFAULTS,  # variable steer only: the path driver's steering law
            **HUMAN_DEFAULTS,
        }

    def __init__(self, env, **params):
        super().__init__(env, **params)
        p = self.params
        if not (p["engage"] > 0 and p["release"] >= 0):
            raise ValueError(f"gear driver: need engage > 0 and release >= 0, got {p}")
        gears = gear_table(self.cfg.third_gear_ratio)
        self.top = np.array([g.max_speed for g in gears])
        self.turn_curvature = full_steer_curvature(self.cfg)
        self.levels = self.cfg.throttle_levels
        self.variable = self.cfg.steering == "variable"
        # the fixed steer's difference per metre per second of mean belt speed,
        # 2 (n - 1) / (n + 1), of each gear ([P] Table 1's ratios n)
        n = np.array([g.steer_ratio for g in gears])
        self.full_ratio = 2.0 * (n - 1.0) / (n + 1.0)
        self.track_width = self.cfg.vehicle.suspension.track_width  # B [m]
        self.steer_levels = self.cfg.steer_levels

    def act(self, obs: np.ndarray, noise: np.ndarray | None = None) -> np.ndarray:
        p, o = self.params, self.obs
        n = obs.shape[0]
        u, v, demand = plan(o, obs, p)
        pace = o(obs, "target_speed")
        kappa_ahead = seen_curvature(o, obs, p)
        # gear: top speed reaches the pace; turning circle fits the tightest corner ahead
        by_pace = np.searchsorted(self.top, pace)  # first gear with top >= pace
        by_pace = np.minimum(by_pace, self.top.size - 1)
        tightest = np.abs(kappa_ahead).max(axis=1)
        fits = self.turn_curvature[None, :] >= p["radius_margin"] * tightest[:, None]
        highest_fit = np.where(
            fits.any(axis=1), fits.shape[1] - 1 - np.argmax(fits[:, ::-1], axis=1), 0
        )
        gear = np.minimum(by_pace, highest_fit)  # index 0..6
        # throttle: planned speed, with a lead on the speed error
        want = np.maximum(0.0, v + p["speed_gain"] * (v - u))
        level = np.clip(np.rint(want / self.top[gear] * (self.levels - 1)), 0, self.levels - 1)
        k_gear = self.turn_curvature[gear]
        if self.variable:
            fraction = self.steer_fraction(obs, u, demand, gear, level)
            if noise is not None:
                fraction = fraction + (p["noise"] * np.abs(fraction) + p["noise_floor"]) * noise
            steer = self.proportional_steer(fraction)
            return np.stack([gear, steer, level], axis=1).astype(np.int64)
        # steer with hysteresis on the curvature demand
        # judged on the curvature still missing (demand less the curvature now being
        # driven, r/u), since an engaged steer keeps turning the hull through the lag
        missing = demand - o(obs, "yaw_rate") / np.maximum(np.abs(u), 1.0)
        if noise is not None:  # on the steer signal, missing over the gear's curvature
            missing = missing + (p["noise"] * np.abs(missing) + p["noise_floor"] * k_gear) * noise
        engaged = np.rint(o(obs, "steer"))  # +1 left, 0, -1 right
        steer = np.full(n, STEER_NONE)
        steer[missing > p["engage"] * k_gear] = STEER_LEFT
        steer[missing < -p["engage"] * k_gear] = STEER_RIGHT
        hold_left = (engaged > 0) & (missing > -p["release"] * k_gear)
        hold_right = (engaged < 0) & (missing < p["release"] * k_gear)
        steer[hold_left & (steer == STEER_NONE)] = STEER_LEFT
        steer[hold_right & (steer == STEER_NONE)] = STEER_RIGHT
        return np.stack([gear, steer, level], axis=1).astype(np.int64)

    def steer_fraction(self, obs, u, demand, gear, level) -> np.ndarray:
        """(N,) the variable steer's fraction: the belt difference the path driver
        would command (yaw rate ``u`` times the pursuit curvature, counter-steer past
        the slip limit, yaw-rate feedback, a lead on the transmission lag), over the
        unit's full difference at this gear and throttle, ``A 2 (n - 1) / (n + 1) f
        V_top`` (zero throttle: no difference to steer with, so full steer's sign)."""
        p, o = self.params, self.obs
        diff = belt_difference(o, obs, p, u, demand, self.track_width)  # right - left
        belts = o(obs, "track_speed_right") - o(obs, "track_speed_left")
        diff = diff + p["lead"] * (diff - belts)
        mean = level / (self.levels - 1) * self.top[gear]
        full = self.cfg.steer_authority * self.full_ratio[gear] * mean
        return np.divide(diff, full, out=np.sign(diff), where=full > 1e-6)

    def proportional_steer(self, fraction: np.ndarray) -> np.ndarray:
        """(N,) the variable steer's index nearest to ``fraction`` (+1 full left),
        clipped: index i is the fraction (L - 1 - 2 i) / (L - 1)."""
        last = self.steer_levels - 1
        return np.rint((1.0 - np.clip(fraction, -1.0, 1.0)) * last / 2).astype(np.int64)
