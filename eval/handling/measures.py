"""What the manoeuvres measure from a batch's histories (:class:`~.runs.Histories`):
whether a turn is held, final means, peaks; and the vehicle constants they use.

A turn is *held* if the vehicle keeps control and its radius speed / |yaw rate| varies
by less than :data:`SETTLE_TOL` over the final :data:`SETTLE_WINDOW`.
"""

from __future__ import annotations

import math

import numpy as np

from tracked_env.physics import VehicleParams

from .runs import Histories

SETTLE_WINDOW = 3.0  # [s] a turn is held if over this final window its radius ...
#: [-] ... varies by less than this fraction (max - min over mean): fifth gear's full
#: steer at top speed on mu 0.84 wanders +-1.5% about 27.8 m (a slow, lightly damped
#: mode of ~16 s period) and is held; a turn on its way to a loss drifts far more
SETTLE_TOL = 0.05


def gravity() -> float:
    """g [m/s^2], through the parameters."""
    return VehicleParams().hull.gravity


def track_width() -> float:
    """B [m], the track centres' distance ([P] Table 2, through the parameters)."""
    return VehicleParams().suspension.track_width


def held(h: Histories, i: int) -> tuple[bool, float]:
    """(held, radius spread) of vehicle ``i`` over the final window."""
    if h.loss[i] is not None:
        return False, math.nan
    w = h.t > h.t[-1] - SETTLE_WINDOW
    r = h["speed"][w, i] / np.maximum(np.abs(h["yaw_rate"][w, i]), 1e-9)
    spread = float((r.max() - r.min()) / r.mean())
    return spread < SETTLE_TOL, spread


def final(h: Histories, name: str, i: int) -> float:
    """The mean of field ``name`` of vehicle ``i`` over the final window."""
    w = h.t > h.t[-1] - SETTLE_WINDOW
    return float(np.mean(h[name][w, i]))


def peak_deg(h: Histories, name: str, i: int, after: float = 0.0) -> float:
    """[deg] the peak |``name``| [rad] of vehicle ``i`` after ``after`` [s] (NaN: none)."""
    x = np.abs(h[name][h.t > after, i])
    return float(np.degrees(np.nanmax(x))) if np.isfinite(x).any() else math.nan
