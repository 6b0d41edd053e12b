"""The CVR(T)'s drive line as the gears command it: the controlled-differential steer
of the TN15X transmission ([P] Sec. 2 and Table 1: a fixed steer ratio per gear).

The transmission lag and the drive and brake limits that act on the belts are in the
kernel (``kernel.belt_lag_rates``, ``kernel.limit_belt_rates``); this module holds the
law that turns a gear's mean speed and steer into the two belt commands, used by the
gear env's action mapping (``tracked_env.actions``) and the validation manoeuvres.
"""

from __future__ import annotations

import numpy as np


def differential_speeds(mean_speed, steer_ratio, steer):
    """Belt speeds (left, right) [m/s] from a controlled-differential steer.

    The outer track runs at ``2n/(n+1)`` and the inner at ``2/(n+1)`` times the
    commanded mean, so the mean stays ``mean_speed`` and the ratio is ``n``.
    ``steer`` is +1 for a left turn (ISO 8855: positive yaw), -1 right, 0 straight.
    Scalars give floats; arrays (broadcast together) give arrays.
    """
    n = np.asarray(steer_ratio, dtype=np.float64)
    st = np.asarray(steer)
    if np.any(np.abs(st) > 1) or np.any(st != np.round(st)):
        raise ValueError(f"steer must be -1, 0 or +1, got {steer!r}")
    if not np.all(n >= 1.0) or not np.all(np.isfinite(n)):
        raise ValueError(f"steer_ratio must be finite and >= 1, got {steer_ratio!r}")
    left, right = differential_speeds_unchecked(np.asarray(mean_speed, dtype=np.float64), n, st)
    if left.ndim == 0:
        return float(left), float(right)
    return left, right


def differential_speeds_unchecked(mean: np.ndarray, n: np.ndarray, steer: np.ndarray):
    """:func:`differential_speeds` for arrays already checked (the env's hot path)."""
    outer = 2.0 * n / (n + 1.0) * mean
    inner = 2.0 / (n + 1.0) * mean
    left = np.where(steer > 0, inner, np.where(steer < 0, outer, mean))
    right = np.where(steer > 0, outer, np.where(steer < 0, inner, mean))
    return left, right
