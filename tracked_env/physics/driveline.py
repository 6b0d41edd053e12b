"""The CVR(T)'s drive line as the gears command it: the controlled-differential steer
of the TN15X transmission ([P] Sec. 2 and Table 1: a fixed steer ratio per gear), and
an infinitely variable steer on the same vehicle (:func:`variable_steer_speeds`).

The transmission lag and the drive and brake limits that act on the belts are in the
kernel (:mod:`.belt_rates`); this module holds the
law that turns a gear's mean speed and steer into the two belt commands, used by the
gear env's action mapping (``tracked_env.task.actions``) and the validation manoeuvres.
"""

from __future__ import annotations

import numpy as np
from numba import njit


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
    """:func:`differential_speeds` for arrays already checked: (left, right) arrays of
    the inputs' broadcast shape (:func:`differential_split` of each element)."""
    (mean, n, steer), shape = _flat_broadcast(
        np.asarray(mean, dtype=np.float64), np.asarray(n, dtype=np.float64), steer
    )
    left, right = np.empty(mean.size), np.empty(mean.size)
    _differential_all(mean, n, steer, left, right)
    return left.reshape(shape), right.reshape(shape)


@njit(cache=True, error_model="numpy")  # x / 0 is inf or NaN, as in NumPy
def differential_split(mean, n, steer):
    """(left, right) [m/s] of the controlled-differential steer, one vehicle: the law of
    :func:`differential_speeds` (``steer`` > 0 left, < 0 right, else straight)."""
    outer = 2.0 * n / (n + 1.0) * mean
    inner = 2.0 / (n + 1.0) * mean
    if steer > 0:
        return inner, outer
    if steer < 0:
        return outer, inner
    return mean, mean


@njit(cache=True, error_model="numpy")  # x / 0 is inf or NaN, as in NumPy
def variable_split(mean, n, fraction, authority):
    """(left, right) [m/s] of the infinitely variable steer, one vehicle: the law of
    :func:`variable_steer_speeds`, the fixed steer's floats where it is the fixed steer."""
    s = float(fraction)
    if s == 0.0 or (abs(s) == 1.0 and authority == 1.0):
        return differential_split(mean, n, np.sign(s))
    half = s * authority * (n - 1.0) / (n + 1.0) * mean  # dV / 2
    return mean - half, mean + half


@njit(cache=True, error_model="numpy")  # x / 0 is inf or NaN, as in NumPy
def gear_speeds(gear_index, steer, throttle, top, ratio, authority, fixed, out):
    """Belt speeds ``out`` (N, 2) [m/s] of N vehicles in gears ``gear_index`` (0..6,
    into the gears' top speeds ``top`` [m/s] and steer ratios ``ratio``) at steer
    fractions ``steer`` and throttle fractions ``throttle``: the mean speed is the
    throttle times the gear's top speed, split by the fixed steer's law (``fixed``:
    :func:`differential_split`) or the variable steer's at ``authority``
    (:func:`variable_split`)."""
    for i in range(gear_index.shape[0]):
        g = gear_index[i]
        mean = throttle[i] * top[g]
        if fixed:
            out[i, 0], out[i, 1] = differential_split(mean, ratio[g], steer[i])
        else:
            out[i, 0], out[i, 1] = variable_split(mean, ratio[g], steer[i], authority)


@njit(cache=True, error_model="numpy")  # x / 0 is inf or NaN, as in NumPy
def _differential_all(mean, n, steer, left, right):
    for i in range(mean.shape[0]):
        left[i], right[i] = differential_split(mean[i], n[i], steer[i])


@njit(cache=True, error_model="numpy")  # x / 0 is inf or NaN, as in NumPy
def _variable_all(mean, n, fraction, authority, left, right):
    for i in range(mean.shape[0]):
        left[i], right[i] = variable_split(mean[i], n[i], fraction[i], authority)


def _flat_broadcast(*arrays) -> tuple[list[np.ndarray], tuple[int, ...]]:
    """The arrays broadcast together, each as a flat copy, and their shape."""
    shape = np.broadcast_shapes(*(np.shape(a) for a in arrays))
    return [np.broadcast_to(a, shape).flatten() for a in arrays], shape


def variable_steer_speeds(mean_speed, steer_ratio, fraction, authority=1.0):
    """Belt speeds (left, right) [m/s] of an infinitely variable steer.

    The law. The fixed steer of a gear with ratio ``n`` at mean belt speed ``V_m``
    (throttle fraction x the gear's top speed) runs the belts apart by

        dV_full = outer - inner = 2 (n - 1) / (n + 1) V_m,

    proportional to engine speed, as the TN15X's steer drive (taken off the engine)
    gives it; at every gear's top speed ([P] Table 1) dV_full is 1.6-1.9 m/s. The
    variable steer at fraction ``s`` in [-1, 1] (+1 full left, ISO 8855) and authority
    ``A`` (the scale of the unit's largest difference, 1: the fixed steer's) gives

        dV = s A dV_full,  left = V_m - dV / 2,  right = V_m + dV / 2,

    so the mean stays ``V_m`` and a left turn speeds the right (outer) belt. At
    ``A = 1`` and ``s`` = +1, 0, -1 it is the fixed steer, and there it returns the
    fixed steer's floats (:func:`differential_speeds_unchecked`) to the bit. With
    ``s A (n - 1)/(n + 1) > 1`` the inner belt runs backwards (a bigger unit than
    the TN15X's; no limit on it is modelled). Arrays broadcast together; no checks
    (the env's config checked ``A > 0``, its action mapping ``|s| <= 1``).
    """
    (mean, n, s), shape = _flat_broadcast(
        np.asarray(mean_speed, dtype=np.float64),
        np.asarray(steer_ratio, dtype=np.float64),
        np.asarray(fraction, dtype=np.float64),
    )
    left, right = np.empty(mean.size), np.empty(mean.size)
    _variable_all(mean, n, s, float(authority), left, right)
    return left.reshape(shape), right.reshape(shape)
