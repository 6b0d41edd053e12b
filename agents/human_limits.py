"""Human limits of the classical drivers (``path``, ``gear``): a reaction delay, a
neuromuscular lag, a preview time and seeded, signal-dependent steering noise.

Parameters (``path:name=value,...``, ``gear:name=value,...``), neutral by default, so
without them the drivers are exactly as they are: ``delay`` [s] (act on the observation
of ``round(delay / control_dt)`` steps ago), ``nm_lag`` [s] (the first-order filter
``y += (1 - exp(-dt / nm_lag)) (u - y)`` on the commands), ``preview_time`` [s]
(curvature beyond ``preview_time * u`` metres read as straight), ``noise``,
``noise_floor`` [-] (Gaussian steer noise of s.d. ``noise |s| + noise_floor``) and
``noise_seed``; presets ``preset=novice`` / ``preset=expert`` (explicit parameters
override them). The state each env needs (FIFO, filter, generator) is carried in
SB3's ``state`` and reset where ``episode_start`` is true (all envs when ``state`` is
None). Each parameter's exact meaning, its source in the literature and the presets'
values: docs/drivers.md, "Human-like drivers"."""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass

import numpy as np

#: the human limits' neutral values: a driver with these acts exactly as without them
HUMAN_DEFAULTS = {
    "delay": 0.0,
    "nm_lag": 0.0,
    "preview_time": math.inf,
    "noise": 0.0,
    "noise_floor": 0.0,
    "noise_seed": 0,
}

#: named presets (assumptions, see the module docstring)
PRESETS = {
    "expert": {
        "delay": 0.12,  # the lane-keeping model's 0.12 s
        "nm_lag": 0.1,
        "preview_time": 2.0,  # the top of 0.5-2 s
        "noise": 0.05,
        "noise_floor": 0.005,
    },
    # The novice keeps the expert's gains (a delay-adapted gain, as in McRuer's crossover
    # model, is not modelled), so its limits stay short of the ranges' ends: at 0.3 s,
    # 0.8 s and 0.2 together the tuned pursuit lost control in 88% of CVRT-Corner-v0's
    # default draws (150 episodes; the neutral path driver 29%), a driver no study
    # describes; these numbers give 45% [38, 53] there against the expert's 29% [23, 37],
    # and 53.7% [47.0, 60.2] against 36.1% [30.0, 42.7] on eval.loc's low-friction set.
    "novice": {
        "delay": 0.25,  # inside 0.1-0.3 s, twice the expert's 0.12 s
        "nm_lag": 0.1,
        "preview_time": 1.0,  # inside 0.5-2 s, half the expert's 2 s
        "noise": 0.15,  # three times the expert's
        "noise_floor": 0.015,
    },
}


def resolve_preset(params: dict, driver: str) -> dict:
    """``params`` with ``preset=NAME`` replaced by the preset's numbers (explicit
    parameters win); unchanged without ``preset``."""
    if "preset" not in params:
        return params
    rest = dict(params)
    name = rest.pop("preset")
    if name not in PRESETS:
        raise ValueError(
            f"unknown {driver} driver preset {name!r}; valid: {sorted(PRESETS)} "
            f"(e.g. {driver}:preset=novice)"
        )
    return {**PRESETS[name], **rest}


def check(params: dict, driver: str) -> None:
    """Refuse negative or non-integer human limits, naming the value and its unit."""
    for key, unit in (("delay", "s"), ("nm_lag", "s"), ("preview_time", "s")):
        if params[key] < 0:
            raise ValueError(
                f"{driver} driver: {key} must be >= 0 {unit} (0: none), got {params[key]!r}"
            )
    if params["preview_time"] == 0:
        raise ValueError(f"{driver} driver: preview_time must be > 0 s (inf: unlimited), got 0")
    for key in ("noise", "noise_floor"):
        if params[key] < 0:
            raise ValueError(f"{driver} driver: {key} must be >= 0 (0: none), got {params[key]!r}")
    if params["noise_seed"] != int(params["noise_seed"]) or params["noise_seed"] < 0:
        raise ValueError(
            f"{driver} driver: noise_seed must be a non-negative integer, got "
            f"{params['noise_seed']!r}"
        )


@dataclass
class LimitState:
    """Per-env state of the human limits, SB3's ``state``: ``history`` (N, k + 1, D)
    the last observations (oldest first), ``command`` (N, A) the lagged command (None
    before the first), ``rngs`` the envs' noise generators (None when noiseless)."""

    history: np.ndarray
    command: np.ndarray | None
    rngs: list
    start: np.ndarray | None = None  # (N,) bool, the envs whose episode starts this step


class HumanLimits:
    """Applies a driver's human limits; neutral ones (:attr:`active` False) are skipped."""

    def __init__(self, params: dict, control_dt: float):
        self.steps = int(round(params["delay"] / control_dt))
        self.alpha = 1.0 - math.exp(-control_dt / params["nm_lag"]) if params["nm_lag"] else 1.0
        self.noisy = params["noise"] > 0 or params["noise_floor"] > 0
        self.seed = int(params["noise_seed"])
        self.active = self.steps > 0 or self.alpha < 1.0 or self.noisy

    def perceive(self, obs: np.ndarray, state, episode_start) -> tuple[LimitState, np.ndarray]:
        """(the updated state, the observations the driver acts on) for a batch (N, D)."""
        n = obs.shape[0]
        if state is None or state.history.shape[0] != n:
            start = np.ones(n, dtype=bool)
            state = LimitState(np.repeat(obs[:, None, :], self.steps + 1, axis=1), None, [None] * n)
        else:
            start = (
                np.zeros(n, dtype=bool)
                if episode_start is None
                else np.broadcast_to(np.asarray(episode_start, dtype=bool), (n,))
            )
            state.history[:, :-1] = state.history[:, 1:]
            state.history[:, -1] = obs
            state.history[start] = obs[start, None, :]
        if self.noisy:
            for i in np.flatnonzero(start):
                digest = hashlib.blake2b(obs[i].tobytes(), digest_size=8).digest()
                key = [self.seed, *np.frombuffer(digest, dtype=np.uint32).tolist()]
                state.rngs[i] = np.random.default_rng(key)
        state.start = start
        return state, state.history[:, 0]

    def noise(self, state: LimitState) -> np.ndarray | None:
        """(N,) standard normal draws, one per env from its generator; None if noiseless."""
        if not self.noisy:
            return None
        return np.array([rng.standard_normal() for rng in state.rngs])

    def lag(self, state: LimitState, actions: np.ndarray, columns, discrete: bool) -> np.ndarray:
        """``actions`` with ``columns`` passed through the first-order lag (rounded to
        the nearest level for discrete actions)."""
        if self.alpha >= 1.0:
            return actions
        u = actions[:, columns].astype(np.float64)
        if state.command is None:
            state.command = u.copy()
        y = state.command
        y[state.start] = u[state.start]
        y += self.alpha * (u - y)
        out = actions.copy()
        out[:, columns] = np.rint(y) if discrete else y
        return out
