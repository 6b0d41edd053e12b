"""The batch every manoeuvre runs on: the gear controls through the public env API
(``gymnasium.make_vec(..., vectorization_mode="vector_entry_point")``), one reset
option set per vehicle, a policy of the step and the info, and the histories each
manoeuvre measures from, frozen at each vehicle's loss of control (judged by the env's
own rule, ``info["loss_of_control"]``)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import gymnasium as gym
import numpy as np

import tracked_env  # noqa: F401  (registers the ids)
from tracked_env.task.actions import gear_arrays, steer_fractions

#: throttle indices 0..100: a throttle fraction, hence an entry speed, to 1% of the
#: gear's top speed (the resolution of the severe-turn threshold)
THROTTLE_LEVELS = 101
#: a wanted steer fraction above this share of the smallest steer step engages it
ENGAGE = 0.25
#: the info fields recorded every step (SI units, radians); ``track_speed`` is (N, 2)
FIELDS = (
    "x",
    "y",
    "yaw",
    "speed",
    "yaw_rate",
    "lat_accel",
    "side_slip",
    "roll",
    "track_speed",
    "progress",
    "lateral_error",
)


@dataclass(frozen=True)
class Setup:
    """One steering system on one surface: the env kwargs of a battery's runs."""

    label: str  # the --steering spec as given, e.g. "variable:steer_levels=9"
    steer_kwargs: dict  # steering, steer_levels, steer_authority
    friction: float  # mu [-], uniform

    def env_kwargs(self, **more) -> dict:
        return {
            "friction": self.friction,
            "throttle_levels": THROTTLE_LEVELS,
            **self.steer_kwargs,
            **more,
        }


@dataclass
class Histories:
    """What a batch of N vehicles did, sampled every control step of ``dt`` [s]."""

    t: np.ndarray  # (T,) [s] time at the end of each step
    data: dict  # field -> (T, N) or (T, N, 2); NaN after a vehicle's loss of control
    loss: list  # (N,) {"kind", "t_s"} of the loss of control, or None
    cfg: object  # the env's EnvConfig
    steer: np.ndarray  # (T, N) [-] the steer fraction commanded (+1 full left)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.data[name]


class Batch:
    """N vehicles of one :class:`Setup` on one env id, ready for a policy."""

    def __init__(self, setup: Setup, n: int, env_id: str = "CVRT-CornerGear-v0", **kwargs):
        kw = setup.env_kwargs(**({"course": "open"} | kwargs))
        self.env = gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point", **kw)
        self.cfg = self.env.unwrapped.cfg
        self.n = n
        self.fractions = np.asarray(steer_fractions(self.cfg), dtype=float)
        self.top, self.ratio = gear_arrays(self.cfg.third_gear_ratio)

    def straight_starts(self, gears, fraction) -> tuple[np.ndarray, np.ndarray, list[dict]]:
        """Vehicle i straight ahead in gear ``gears[i]`` (1..7) at ``fraction`` (one
        number, or one per vehicle) of that gear's top speed: (gears (N,), entry speeds
        (N,) [m/s], the reset options for :meth:`run`)."""
        gear = np.asarray(gears)
        speed = fraction * self.top[gear - 1]
        options = [
            {"gear": int(g), "initial_speed": float(v)} for g, v in zip(gear, speed, strict=True)
        ]
        return gear, speed, options

    def steer_index(self, fraction: np.ndarray) -> np.ndarray:
        """The steer index nearest each wanted fraction (+1 full left); a wanted fraction
        below the smallest step but above :data:`ENGAGE` of it engages that step (as a
        driver pulses a fixed steer rather than never steering)."""
        f = np.clip(np.asarray(fraction, dtype=float), -1.0, 1.0)
        step = np.abs(self.fractions[self.fractions != 0]).min()
        small = (np.abs(f) < step) & (np.abs(f) > ENGAGE * step)
        f = np.where(small, np.sign(f) * step, f)
        return np.abs(f[..., None] - self.fractions).argmin(axis=-1)

    def throttle_index(self, fraction: np.ndarray) -> np.ndarray:
        return np.rint(np.clip(fraction, 0.0, 1.0) * (THROTTLE_LEVELS - 1)).astype(np.int64)

    def run(self, options: list[dict], policy: Callable, duration: float, seed: int = 0):
        """Reset vehicle i with ``options[i]``, then step ``policy(k, info) -> (gear
        1..7, steer fraction, throttle fraction)`` arrays of N for ``duration`` [s]."""
        _, info = self.env.unwrapped.reset_each(seed, options)
        steps = int(round(duration / self.cfg.control_dt))
        data = {f: np.full((steps, *np.shape(info[f])), np.nan) for f in FIELDS}
        steer = np.full((steps, self.n), np.nan)
        loss: list = [None] * self.n
        alive = np.ones(self.n, dtype=bool)
        for k in range(steps):
            gear, frac, throttle = (np.broadcast_to(x, (self.n,)) for x in policy(k, info))
            s_idx = self.steer_index(frac)
            act = np.stack([gear.astype(np.int64) - 1, s_idx, self.throttle_index(throttle)], 1)
            _, _, term, trunc, info = self.env.step(act)
            # a finished vehicle is autoreset in the same step: its last info is final_info
            ended = (term | trunc) & alive
            now = info
            if ended.any():
                fin = info["final_info"]
                now = {f: np.where(_wide(ended, info[f]), fin[f], info[f]) for f in FIELDS}
                for i in np.flatnonzero(ended & term):
                    if (kind := fin["loss_of_control"][i]) is not None:  # else: finished
                        loss[i] = {"kind": kind, "t_s": float(fin["sim_time"][i])}
            for f in FIELDS:
                data[f][k] = np.where(_wide(alive, now[f]), now[f], np.nan)
            steer[k] = np.where(alive, self.fractions[s_idx], np.nan)
            alive &= ~ended
        t = self.cfg.control_dt * np.arange(1, steps + 1)
        return Histories(t, data, loss, self.cfg, steer)

    def close(self) -> None:
        self.env.close()


def _wide(mask: np.ndarray, like) -> np.ndarray:
    """``mask`` (N,) broadcast against a field of shape (N,) or (N, 2)."""
    return mask.reshape(mask.shape + (1,) * (np.ndim(like) - 1))
