"""The manoeuvres US Army TOP 02-2-002A lists for tracked and wheeled vehicles, each run
on the model through the gear controls (:mod:`.runs`) and returning measured numbers.

All on open ground (no road) but the corner of claim (b); full steer is steer
fraction +1 (full left), which on a variable steer of authority 1 is the fixed steer's
difference to the bit. A turn is *held* if the vehicle keeps control and its radius
speed / |yaw rate| varies by less than :data:`SETTLE_TOL` over the final
:data:`SETTLE_WINDOW`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from tracked_env.actions import gear_arrays
from tracked_env.config import corner_radius_margin
from tracked_env.physics import VehicleParams

from .runs import Batch, Histories, Setup

GEARS = tuple(range(1, 8))
#: throttle fractions (of each gear's top speed) of the steady-circle sweep
CIRCLE_FRACTIONS = tuple(round(0.1 * k, 1) for k in range(1, 11))
CIRCLE_DURATION = 20.0  # [s] the 1 s belt lag and the slowest turns settle within ~10 s
SETTLE_WINDOW = 3.0  # [s] a turn is held if over this final window its radius ...
#: [-] ... varies by less than this fraction (max - min over mean): fifth gear's full
#: steer at top speed on mu 0.84 wanders +-1.5% about 27.8 m (a slow, lightly damped
#: mode of ~16 s period) and is held; a turn on its way to a loss drifts far more
SETTLE_TOL = 0.05
STEER_ON = 1.0  # [s] of straight running before a steer step
STEP_FRACTION = 0.5  # steer steps at half each gear's top speed
STEP_DURATION = 15.0  # [s]
BRAKE_FRACTION = 0.5  # braking in a turn from half each gear's top speed
BRAKE_AT = 10.0  # [s] steady full-steer turn, then throttle off, steer held
BRAKE_DURATION = 20.0  # [s]
STOPPED = 0.2  # [m/s] a vehicle slower than this has stopped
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


def _gravity() -> float:
    return VehicleParams().hull.gravity


def track_width() -> float:
    """B [m], the track centres' distance ([P] Table 2, through the parameters)."""
    return VehicleParams().suspension.track_width


def _held(h: Histories, i: int) -> tuple[bool, float]:
    """(held, radius spread) of vehicle ``i`` over the final window."""
    if h.loss[i] is not None:
        return False, math.nan
    w = h.t > h.t[-1] - SETTLE_WINDOW
    r = h["speed"][w, i] / np.maximum(np.abs(h["yaw_rate"][w, i]), 1e-9)
    spread = float((r.max() - r.min()) / r.mean())
    return spread < SETTLE_TOL, spread


def _final(h: Histories, name: str, i: int) -> float:
    w = h.t > h.t[-1] - SETTLE_WINDOW
    return float(np.mean(h[name][w, i]))


def _peak_deg(h: Histories, name: str, i: int, after: float = 0.0) -> float:
    x = np.abs(h[name][h.t > after, i])
    return float(np.degrees(np.nanmax(x))) if np.isfinite(x).any() else math.nan


def _full_steer_runs(setup: Setup, cases: Sequence[tuple[int, float]], duration: float):
    """Full left steer, throttle ``f``, held from straight running at ``f`` V_top in
    gear ``g`` for each case ``(g, f)``: the steady circle and the severe turn."""
    b = Batch(setup, len(cases))
    gear = np.array([g for g, _ in cases])
    frac = np.array([f for _, f in cases])
    speed = frac * b.top[gear - 1]
    opts = [{"gear": int(g), "initial_speed": float(v)} for g, v in zip(gear, speed, strict=True)]
    h = b.run(opts, lambda k, info: (gear, np.ones(len(cases)), frac), duration)
    b.close()
    return h, speed


def steady_circles(
    setup: Setup,
    gears: Sequence[int] = GEARS,
    fractions: Sequence[float] = CIRCLE_FRACTIONS,
    duration: float = CIRCLE_DURATION,
) -> list[dict]:
    """Fig 6 per gear: full steer held at each throttle fraction; per case the entry
    speed, whether the turn is held, its radius [m], lateral acceleration [g], hull
    speed and belt speed difference [m/s], or the loss of control."""
    cases = [(g, f) for g in gears for f in fractions]
    h, speed = _full_steer_runs(setup, cases, duration)
    out = []
    for i, (g, f) in enumerate(cases):
        held, spread = _held(h, i)
        row = {
            "gear": g,
            "fraction": f,
            "entry_speed_m_s": float(speed[i]),
            "held": held,
            "loss": h.loss[i],
            "radius_spread": spread,
        }
        if held:
            ts = h["track_speed"][:, i]
            row |= {
                "radius_m": _final(h, "speed", i) / abs(_final(h, "yaw_rate", i)),
                "lat_accel_g": abs(_final(h, "lat_accel", i)) / _gravity(),
                "speed_m_s": _final(h, "speed", i),
                "belt_dv_m_s": float(np.mean((ts[:, 1] - ts[:, 0])[h.t > h.t[-1] - SETTLE_WINDOW])),
            }
        out.append(row)
    return out


def tightest_held_turns(circles: list[dict]) -> dict[int, dict]:
    """Per gear, its full steer at its top speed (the sweep's fraction-1 case)."""
    return {c["gear"]: c for c in circles if c["fraction"] == 1.0}


def severe_thresholds(setup: Setup, circles: list[dict], duration: float = CIRCLE_DURATION):
    """Per gear, the entry speed [m/s] above which full steer ends in a loss of control:
    bisected (to 1% of the top speed) between the sweep's fastest kept entry below
    its first loss and that loss; None if full steer keeps control up to top speed.
    Assumes one crossing (no control regained at a higher speed)."""
    cells = {}
    for g in sorted({c["gear"] for c in circles}):
        rows = sorted((c for c in circles if c["gear"] == g), key=lambda c: c["fraction"])
        first = next((k for k, c in enumerate(rows) if c["loss"] is not None), None)
        if first is None:
            cells[g] = None
            continue
        lo = rows[first - 1]["fraction"] if first else 0.0
        cells[g] = [round(lo * 100), round(rows[first]["fraction"] * 100), rows[first]["loss"]]
    while todo := [g for g, c in cells.items() if c is not None and c[1] - c[0] > 1]:
        mids = [(g, (cells[g][0] + cells[g][1]) // 2 / 100) for g in todo]
        h, _ = _full_steer_runs(setup, mids, duration)
        for i, (g, f) in enumerate(mids):
            lost = h.loss[i]
            if lost is None:
                cells[g][0] = round(f * 100)
            else:
                cells[g][1], cells[g][2] = round(f * 100), lost
    top = gear_arrays("measured")[0]  # the battery keeps the default third gear
    out = {}
    for g in sorted(cells):
        c = cells[g]
        if c is None:
            out[g] = {"speed_m_s": None, "kind": None, "fraction": None}
        else:
            out[g] = {
                "speed_m_s": c[0] / 100 * top[g - 1],
                "fraction": c[0] / 100,
                "first_loss_speed_m_s": c[1] / 100 * top[g - 1],
                "kind": c[2]["kind"],
            }
    return out


def steer_step(
    setup: Setup,
    gears: Sequence[int] = GEARS,
    fraction: float = STEP_FRACTION,
    duration: float = STEP_DURATION,
) -> tuple[list[dict], Histories]:
    """The transient response to a full steer step after :data:`STEER_ON` of straight
    running: yaw-rate rise time (10-90% of its final value) [s], overshoot [%], peak
    side slip and roll [deg]; and the histories for the plot."""
    gear = np.array(gears)
    b = Batch(setup, len(gears))
    opts = [{"gear": int(g), "initial_speed": float(fraction * b.top[g - 1])} for g in gears]
    k_on = int(round(STEER_ON / b.cfg.control_dt))
    h = b.run(
        opts,
        lambda k, info: (gear, np.full(len(gears), 1.0 if k >= k_on else 0.0), fraction),
        duration,
    )
    b.close()
    out = []
    for i, g in enumerate(gears):
        row = {
            "gear": int(g),
            "entry_speed_m_s": float(opts[i]["initial_speed"]),
            "loss": h.loss[i],
            "peak_side_slip_deg": _peak_deg(h, "side_slip", i),
            "peak_roll_deg": _peak_deg(h, "roll", i),
        }
        held, _ = _held(h, i)
        if held:
            r = h["yaw_rate"][:, i]
            r_ss = _final(h, "yaw_rate", i)
            on = h.t >= STEER_ON
            t10 = h.t[on][np.argmax(r[on] >= 0.1 * r_ss)]
            t90 = h.t[on][np.argmax(r[on] >= 0.9 * r_ss)]
            row |= {
                "yaw_rate_deg_s": math.degrees(r_ss),
                "rise_time_s": float(t90 - t10),
                "overshoot_pct": float(100 * (np.max(r) / r_ss - 1.0)),
            }
        out.append(row)
    return out, h


def braking_in_turn(
    setup: Setup, gears: Sequence[int] = GEARS, fraction: float = BRAKE_FRACTION
) -> list[dict]:
    """A steady full-steer turn for :data:`BRAKE_AT` [s], then the throttle off (the
    belts commanded to rest, at the drive line's brake limit) with the steer held: the
    time and distance to stop, and peak side slip and roll while braking."""
    gear = np.array(gears)
    n = len(gears)
    b = Batch(setup, n)
    opts = [{"gear": int(g), "initial_speed": float(fraction * b.top[g - 1])} for g in gears]
    k_off = int(round(BRAKE_AT / b.cfg.control_dt))
    h = b.run(
        opts, lambda k, info: (gear, np.ones(n), fraction if k < k_off else 0.0), BRAKE_DURATION
    )
    b.close()
    out = []
    after = h.t > BRAKE_AT
    for i, g in enumerate(gears):
        row = {
            "gear": int(g),
            "entry_speed_m_s": float(opts[i]["initial_speed"]),
            "loss": h.loss[i],
        }
        if h.loss[i] is None or h.loss[i]["t_s"] > BRAKE_AT:
            v = h["speed"][:, i]
            stop = np.flatnonzero(after & (v < STOPPED))
            k0 = np.flatnonzero(after)[0] - 1
            row |= {
                "speed_at_brake_m_s": float(v[k0]),
                "stop_time_s": float(h.t[stop[0]] - BRAKE_AT) if stop.size else None,
                "stop_distance_m": float(
                    np.hypot(h["x"][stop[0], i] - h["x"][k0, i], h["y"][stop[0], i] - h["y"][k0, i])
                )
                if stop.size
                else None,
                "peak_side_slip_deg": _peak_deg(h, "side_slip", i, BRAKE_AT),
                "peak_roll_deg": _peak_deg(h, "roll", i, BRAKE_AT),
            }
        out.append(row)
    return out


def slalom(
    setup: Setup,
    gears: Sequence[int] = SLALOM_GEARS,
    fraction: float = SLALOM_FRACTION,
    spacing: float = SLALOM_SPACING,
) -> tuple[list[dict], Histories]:
    """A slalom on open ground: cones every ``spacing`` [m] along the start heading x,
    passed on alternate sides along y = A sin(pi x / spacing) (A =
    :data:`SLALOM_AMPLITUDE`), steered by the look-ahead tracker (:func:`_track`), which
    the fixed steer rounds to full or none and a variable steer to its nearest level.
    Peak lateral acceleration [g], side slip and roll [deg], RMS path error [m]."""
    gear = np.array(gears)
    n = len(gears)
    b = Batch(setup, n)
    speed = fraction * b.top[gear - 1]
    opts = [{"gear": int(g), "initial_speed": float(v)} for g, v in zip(gear, speed, strict=True)]
    duration = min(59.0, SLALOM_CONES * spacing / speed.min() + 2.0)
    w = np.pi / spacing
    full_k = _full_curvature(b, gear)

    def policy(k, info):
        x = info["x"]
        y_ref, slope = SLALOM_AMPLITUDE * np.sin(w * x), SLALOM_AMPLITUDE * w * np.cos(w * x)
        k_ref = -SLALOM_AMPLITUDE * w**2 * np.sin(w * x) / (1 + slope**2) ** 1.5
        e = info["y"] - y_ref  # left of the path
        return gear, _track(info, e, info["yaw"] - np.arctan(slope), k_ref) / full_k, fraction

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
                "peak_lat_accel_g": float(
                    np.nanmax(np.abs(h["lat_accel"][within, i])) / _gravity()
                ),
                "peak_side_slip_deg": _peak_deg(h, "side_slip", i),
                "peak_roll_deg": _peak_deg(h, "roll", i),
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


def _track(info: dict, e: np.ndarray, psi: np.ndarray, k_ref: np.ndarray) -> np.ndarray:
    """[1/m] the look-ahead tracker's curvature: the path's own ``k_ref`` plus the one
    that closes the lateral error ``e`` (left of the path) [m] and heading error
    ``psi`` [rad] over :data:`PREVIEW_S` of travel."""
    look = np.maximum(info["speed"], 1.0) * PREVIEW_S
    psi = np.angle(np.exp(1j * psi))  # wrapped
    return k_ref + 2.0 * (-e - look * psi) / look**2


def corner_runs(setup: Setup, held: dict[int, dict]) -> list[dict]:
    """Claim (b)'s runs: for each gear g that holds a full-steer turn of radius R_g at
    its top speed, and has a lower gear that holds a tighter one than
    ``CORNER_TIGHTER`` R_g, a left quarter corner of radius ``CORNER_TIGHTER`` R_g
    (on the default road) approached at g's top speed, driven by a look-ahead tracker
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
    """[1/m] the corner driver's curvature (:func:`_track` on the quarter corner)."""
    s = info["progress"]
    heading = np.clip((s - CORNER_APPROACH) / radius, 0.0, CORNER_ANGLE)
    on_arc = (s > CORNER_APPROACH) & (s < CORNER_APPROACH + radius * CORNER_ANGLE)
    return _track(
        info, info["lateral_error"], info["yaw"] - heading, np.where(on_arc, 1 / radius, 0.0)
    )


def pivot(setup: Setup) -> dict:
    """A pivot turn needs a neutral (belts driven in opposite senses at rest): the gear
    controls have none (:mod:`tracked_env.actions`)."""
    return {"offered": False, "reason": "not offered by this steering system (no neutral)"}
