"""The belts' rates of change: the transmission's first-order lag ([P] Sec. 2) and the
drive and brake limits on their mean (an extension, off in :func:`.parameters.paper_model`).

The gears' law from a mean speed and steer to the two belt commands is :mod:`.driveline`.
"""

from __future__ import annotations

from numba import njit

from .layout import BELT_L
from .parameters import drive_accel_limit


@njit(cache=True)
def belt_lag_rates(y, cmd, track):
    """[P] Sec. 2 transmission: each belt's first-order lag rate [m/s^2] towards its
    command, ``(V_cmd - V) / tau``."""
    tau = track.transmission_lag
    return (cmd[0] - y[BELT_L]) / tau, (cmd[1] - y[BELT_L + 1]) / tau


@njit(cache=True)
def limit_belt_rates(a_l, a_r, y, cmd, params):
    """Extension: the belt rates (a_l, a_r) [m/s^2] under the drive and brake limits.

    The commanded mean is first clipped to +-V_max (both lag rates shifted by the
    excess over tau). Then the mean rate ``a_m`` is clipped to ``a_b`` when it slows
    the mean belt speed ``V_m`` and to ``min(a_t, eta P / (m |V_m|))`` when it speeds
    it up, by shifting both belts equally: the steering difference keeps the lag.
    Returns the rates unchanged (bit for bit) when no limit binds.
    """
    drive, tau = params.drive, params.track.transmission_lag
    c_mean = 0.5 * (cmd[0] + cmd[1])
    if c_mean > drive.max_speed:
        shift = (c_mean - drive.max_speed) / tau
        a_l -= shift
        a_r -= shift
    elif c_mean < -drive.max_speed:
        shift = (c_mean + drive.max_speed) / tau
        a_l -= shift
        a_r -= shift
    v_mean = 0.5 * (y[BELT_L] + y[BELT_L + 1])
    a_mean = 0.5 * (a_l + a_r)
    if a_mean * v_mean < 0.0:
        limit = drive.brake_accel
    else:
        limit = drive_accel_limit(v_mean, drive, params.hull)
    if a_mean > limit:
        corr = limit - a_mean
    elif a_mean < -limit:
        corr = -limit - a_mean
    else:
        return a_l, a_r
    return a_l + corr, a_r + corr
