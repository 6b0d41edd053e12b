"""The classical drivers' shared judgement: how fast to go given the curvature ahead,
and which way to steer to follow the centreline. Vectorised over a batch.

Speed (a point-mass friction-circle plan): a corner of curvature kappa can be taken at
``v_c = sqrt(a_lat / |kappa|)`` with ``a_lat = margin * mu_assumed * g``; to reach
``v_c`` at distance ``d`` braking at ``a_brake`` the driver may go
``sqrt(v_c^2 + 2 a_brake (d - v t_lag))`` now, where ``v t_lag`` is the distance
covered before a command passes the transmission lag. The plan is the least of these
over the preview, never above the demanded pace.

Steering (pure pursuit on the centreline): to come back onto the centreline at a
lookahead ``L`` the path curvature needed is ``kappa_ref - 2 (e + L sin(psi_e)) / L^2``,
with ``e`` the lateral error (left +) and ``psi_e`` the heading error; the yaw rate to
ask for is ``u`` times it. The belt-speed difference that asks for it
(:func:`belt_difference`): the kinematic ``B r_des`` with counter-steer past a slip
limit and feedback on the yaw-rate error.
"""

from __future__ import annotations

import math

import numpy as np

G = 9.81  # [m/s^2]


def planned_speed(
    curvature: np.ndarray,
    distances: np.ndarray,
    speed: np.ndarray,
    pace: np.ndarray,
    a_lat: float,
    a_brake: float,
    t_lag: float,
) -> np.ndarray:
    """(N,) [m/s] the speed to hold now.

    Args:
        curvature: (N, K) [1/m] curvature at ``distances`` ahead.
        distances: (K,) [m].
        speed: (N,) [m/s] current forward speed.
        pace: (N,) [m/s] the demanded speed, an upper bound.
        a_lat, a_brake: [m/s^2] lateral acceleration allowed in the corner, and the
            deceleration planned before it.
        t_lag: [s] delay before a speed command takes effect.
    """
    k = np.abs(curvature)
    v_corner = np.sqrt(a_lat / np.maximum(k, 1e-9))  # (N, K); huge on the straight
    room = np.maximum(0.0, distances[None, :] - np.maximum(speed, 0.0)[:, None] * t_lag)
    allowed = np.sqrt(v_corner**2 + 2.0 * a_brake * room)
    return np.minimum(pace, allowed.min(axis=1))


def pursuit_curvature(
    kappa_ref: np.ndarray, lateral_error: np.ndarray, heading_error: np.ndarray, lookahead
) -> np.ndarray:
    """(N,) [1/m] the path curvature that steers back onto the centreline."""
    return kappa_ref - 2.0 * (lateral_error + lookahead * np.sin(heading_error)) / lookahead**2


#: The speed plan's and the pursuit's parameters, shared by the path and gear drivers
#: (their docstrings give the meaning of each).
PLAN_DEFAULTS = {
    "assumed_friction": 0.5,
    "margin": 0.8,
    "brake": 0.5,
    "lag": 1.0,
    "lookahead": 1.2,
    "min_lookahead": 4.0,
    "speed_gain": 1.0,
}


#: The steering law's parameters (:func:`belt_difference`), the path driver's and the gear
#: driver's on a variable steer (docs/drivers.md gives their meaning).
STEER_DEFAULTS = {
    "yaw_gain": 1.0,
    "lead": 2.0,
    "slip_limit": 0.05,
    "slip_gain": 3.0,
}


def belt_difference(
    view, obs: np.ndarray, p: dict, u: np.ndarray, curvature: np.ndarray, track_width: float
) -> np.ndarray:
    """(N,) [m/s] the belt-speed difference (right - left) that follows ``curvature``
    [1/m] at forward speed ``u`` [m/s], before the lead on the transmission lag: the
    yaw rate ``r_des = max(u, 0) kappa``, plus ``slip_gain`` [1/s] per radian of side
    slip beyond ``slip_limit`` [rad] (counter-steer), as ``B (r_des + yaw_gain (r_des -
    r))`` with ``B`` the ``track_width`` [m] and ``r`` the yaw rate observed."""
    r = view(obs, "yaw_rate")
    beta = view(obs, "side_slip")
    lim = p["slip_limit"]
    r_des = np.maximum(u, 0.0) * curvature + p["slip_gain"] * (beta - np.clip(beta, -lim, lim))
    return track_width * (r_des + p["yaw_gain"] * (r_des - r))


def seen_curvature(view, obs: np.ndarray, p: dict) -> np.ndarray:
    """(N, K) [1/m] the curvature preview as a driver with ``p["preview_time"]`` [s]
    sees it: rows beyond ``preview_time * |u|`` metres read as straight road (0), all
    but the nearest (the near point, always seen). All rows without a preview time."""
    kappa = view.curvature(obs)
    preview_time = p.get("preview_time", math.inf)
    if not math.isfinite(preview_time):
        return kappa
    reach = np.maximum(preview_time * np.abs(view(obs, "u")), view.preview[0])
    return np.where(view.preview[None, :] <= reach[:, None], kappa, 0.0)


def plan(view, obs: np.ndarray, p: dict) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(forward speed u, planned speed v, pursuit curvature demand) (N,) each, from a
    batch of observations read through ``view`` (``agents.base.ObservationView``).
    With a ``preview_time`` [s] in ``p`` the curvature beyond it goes unseen
    (:func:`seen_curvature`) and the pursuit's lookahead time is at most it."""
    u = view(obs, "u")
    mu_g = p["assumed_friction"] * G
    kappa_ahead = seen_curvature(view, obs, p)
    pace = view(obs, "target_speed")
    v = planned_speed(
        kappa_ahead, view.preview, u, pace, p["margin"] * mu_g, p["brake"] * mu_g, p["lag"]
    )
    lookahead_time = min(p["lookahead"], p.get("preview_time", math.inf))
    lookahead = np.maximum(p["min_lookahead"], lookahead_time * np.abs(u))
    demand = pursuit_curvature(
        kappa_ahead[:, 0], view(obs, "lateral_error"), view(obs, "heading_error"), lookahead
    )
    return u, v, demand
