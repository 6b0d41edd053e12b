"""The manoeuvres steered along a path by a look-ahead path follower (:func:`_follow_path`), which
the fixed steer rounds to full or none and a variable steer to its nearest level: a
slalom on open ground (US Army TOP 02-2-002A) and claim (b)'s corner (on the default
road), approached in a gear and in a lower one. Run through the gear controls
(:mod:`.runs`) like the turns of :mod:`.manoeuvres`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from tracked_env.config import corner_radius_margin

from .measures import gravity, peak_deg, track_width
from .runs import Batch, Histories, Setup

#: [m] slalom cone spacing (assumed: TOP 02-2-002A leaves it to the test plan)
SLALOM_SPACING = 30.0
SLALOM_CONES = 6  # cones passed
SLALOM_FRACTION = 0.8  # of each gear's top speed
SLALOM_GEARS = (3, 4, 5, 6, 7)
SLALOM_AMPLITUDE = 1.5  # [m] the path's swing either side of the cone line (assumed)
#: claim (b)'s corner: this fraction of the gear's tightest held turn, a quarter circle
CORNER_TIGHTER = 0.7
CORNER_ANGLE = math.pi / 2
CORNER_APPROACH = 40.0  # [m] room to slow in the lower gear before the corner
PREVIEW_S = 1.5  # [s] the corner driver's look-ahead time


def slalom(
    setup: Setup,
    gears: Sequence[int] = SLALOM_GEARS,
    fraction: float = SLALOM_FRACTION,
    spacing: float = SLALOM_SPACING,
) -> tuple[list[dict], Histories]:
    """A slalom on open ground: cones every ``spacing`` [m] along the start heading x,
    passed on alternate sides along y = A sin(pi x / spacing) (A =
    :data:`SLALOM_AMPLITUDE`), steered by the look-ahead path follower (:func:`_follow_path`), which
    the fixed steer rounds to full or none and a variable steer to its nearest level.
    Peak lateral acceleration [g], side slip and roll [deg], RMS path error [m]."""
    n = len(gears)
    b = Batch(setup, n)
    gear, speed, opts = b.straight_starts(gears, fraction)
    duration = min(59.0, SLALOM_CONES * spacing / speed.min() + 2.0)
    w = np.pi / spacing
    full_k = _full_curvature(b, gear)

    def policy(k, info):
        x = info["x"]
        y_ref, slope = SLALOM_AMPLITUDE * np.sin(w * x), SLALOM_AMPLITUDE * w * np.cos(w * x)
        k_ref = -SLALOM_AMPLITUDE * w**2 * np.sin(w * x) / (1 + slope**2) ** 1.5
        e = info["y"] - y_ref  # left of the path
        return gear, _follow_path(info, e, info["yaw"] - np.arctan(slope), k_ref) / full_k, fraction

    h = b.run(opts, policy, duration)
    b.close()
    out = []
    for i, g in enumerate(gears):
        x = h["x"][:, i]
        within = x <= SLALOM_CONES * spacing
        err = h["y"][within, i] - SLALOM_AMPLITUDE * np.sin(w * x[within])
        out.append(
            {
                "gear": int(g),
                "entry_speed_m_s": float(speed[i]),
                "loss": h.loss[i],
                "peak_lat_accel_g": float(np.nanmax(np.abs(h["lat_accel"][within, i])) / gravity()),
                "peak_side_slip_deg": peak_deg(h, "side_slip", i),
                "peak_roll_deg": peak_deg(h, "roll", i),
                "rms_path_error_m": float(np.sqrt(np.nanmean(err**2))),
                "cones_passed": int(min(SLALOM_CONES, np.nanmax(x) // spacing)),
            }
        )
    return out, h


def _full_curvature(b: Batch, gear: np.ndarray) -> np.ndarray:
    """[1/m] each gear's kinematic full-steer curvature dV / (B V_m) = 2 (n - 1) /
    ((n + 1) B), times the steer authority (no track slip)."""
    n = b.ratio[gear - 1]
    return b.cfg.steer_authority * 2 * (n - 1) / ((n + 1) * track_width())


def _follow_path(info: dict, e: np.ndarray, psi: np.ndarray, k_ref: np.ndarray) -> np.ndarray:
    """[1/m] the look-ahead path follower's curvature: the path's own ``k_ref`` plus the one
    that closes the lateral error ``e`` (left of the path) [m] and heading error
    ``psi`` [rad] over :data:`PREVIEW_S` of travel."""
    look = np.maximum(info["speed"], 1.0) * PREVIEW_S
    psi = np.angle(np.exp(1j * psi))  # wrapped
    return k_ref + 2.0 * (-e - look * psi) / look**2


def corner_runs(setup: Setup, held: dict[int, dict]) -> list[dict]:
    """Claim (b)'s runs: for each gear g that holds a full-steer turn of radius R_g at
    its top speed, and has a lower gear that holds a tighter one than
    ``CORNER_TIGHTER`` R_g, a left quarter corner of radius ``CORNER_TIGHTER`` R_g
    (on the default road) approached at g's top speed, driven by a look-ahead path follower
    (:func:`_corner_steer`) either staying in g or shifted down to that lower gear at
    the start of the approach. Per run: road departure, peak outward error [m]."""
    b0 = Batch(setup, 1, course="corner")
    min_radius = b0.cfg.course.road_width / 2 + corner_radius_margin(b0.cfg.vehicle)
    b0.close()
    plans = []
    for g, c in sorted(held.items()):
        if not c["held"]:
            continue
        radius = CORNER_TIGHTER * c["radius_m"]
        lower = [k for k, d in held.items() if k < g and d["held"] and d["radius_m"] < radius]
        if radius < min_radius or not lower:
            continue
        plans.append((g, max(lower), radius))
    if not plans:
        return []
    cases = [(g, gg, r, shifted) for g, low, r in plans for gg, shifted in ((g, 0), (low, 1))]
    n = len(cases)
    b = Batch(setup, n, course="corner", approach_length=CORNER_APPROACH)
    gear = np.array([c[1] for c in cases])
    radius = np.array([c[2] for c in cases])
    opts = [
        {
            "gear": int(c[1]),
            "initial_speed": float(b.top[c[0] - 1]),
            "corner_radius": float(c[2]),
            "corner_angle": CORNER_ANGLE,
            "corner_direction": "left",
        }
        for c in cases
    ]
    full_k = _full_curvature(b, gear)

    def policy(k, info):
        return gear, _corner_steer(info, radius) / full_k, 1.0

    end = (CORNER_APPROACH + radius * CORNER_ANGLE + b.cfg.course.exit_length) / b.top[gear - 1]
    h = b.run(opts, policy, float(min(59.0, 1.2 * end.max() + 5.0)))
    b.close()
    out = []
    for i, (g, gg, r, shifted) in enumerate(cases):
        s = h["progress"][:, i]
        in_corner = (s > CORNER_APPROACH) & (s < CORNER_APPROACH + r * CORNER_ANGLE + 10.0)
        e_out = -h["lateral_error"][in_corner, i]  # a left corner: outward is right
        lost = h.loss[i]
        out.append(
            {
                "approach_gear": g,
                "gear": gg,
                "shifted_down": bool(shifted),
                "corner_radius_m": r,
                "loss": lost,
                "departed": lost is not None and lost["kind"] == "road_departure",
                "peak_outward_m": float(np.nanmax(e_out)) if np.isfinite(e_out).any() else math.nan,
            }
        )
    return out


def _corner_steer(info: dict, radius: np.ndarray) -> np.ndarray:
    """[1/m] the corner driver's curvature (:func:`_follow_path` on the quarter corner)."""
    s = info["progress"]
    heading = np.clip((s - CORNER_APPROACH) / radius, 0.0, CORNER_ANGLE)
    on_arc = (s > CORNER_APPROACH) & (s < CORNER_APPROACH + radius * CORNER_ANGLE)
    return _follow_path(
        info, info["lateral_error"], info["yaw"] - heading, np.where(on_arc, 1 / radius, 0.0)
    )
