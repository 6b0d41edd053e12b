"""The turns US Army TOP 02-2-002A lists for tracked and wheeled vehicles, each run on
the model through the gear controls (:mod:`.runs`) from straight running in a gear, and
returning measured numbers (:mod:`.measures`): the steady circle, the severe turn's
threshold, the steer step, braking in a turn, the pivot. The manoeuvres steered along
a path (the slalom, claim (b)'s corner): :mod:`.tracker`.

All on open ground (no road); full steer is steer fraction +1 (full left), which on a
variable steer of authority 1 is the fixed steer's difference to the bit.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from tracked_env.task.actions import gear_arrays

from .measures import SETTLE_WINDOW, final, gravity, held, peak_deg
from .runs import Batch, Histories, Setup

GEARS = tuple(range(1, 8))
#: throttle fractions (of each gear's top speed) of the steady-circle sweep
CIRCLE_FRACTIONS = tuple(round(0.1 * k, 1) for k in range(1, 11))
CIRCLE_DURATION = 20.0  # [s] the 1 s belt lag and the slowest turns settle within ~10 s
STEER_ON = 1.0  # [s] of straight running before a steer step
STEP_FRACTION = 0.5  # steer steps at half each gear's top speed
STEP_DURATION = 15.0  # [s]
BRAKE_FRACTION = 0.5  # braking in a turn from half each gear's top speed
BRAKE_AT = 10.0  # [s] steady full-steer turn, then throttle off, steer held
BRAKE_DURATION = 20.0  # [s]
STOPPED = 0.2  # [m/s] a vehicle slower than this has stopped


def _full_steer_runs(setup: Setup, cases: Sequence[tuple[int, float]], duration: float):
    """Full left steer, throttle ``f``, held from straight running at ``f`` V_top in
    gear ``g`` for each case ``(g, f)``: the steady circle and the severe turn."""
    b = Batch(setup, len(cases))
    frac = np.array([f for _, f in cases])
    gear, speed, opts = b.straight_starts([g for g, _ in cases], frac)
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
        is_held, spread = held(h, i)
        row = {
            "gear": g,
            "fraction": f,
            "entry_speed_m_s": float(speed[i]),
            "held": is_held,
            "loss": h.loss[i],
            "radius_spread": spread,
        }
        if is_held:
            ts = h["track_speed"][:, i]
            row |= {
                "radius_m": final(h, "speed", i) / abs(final(h, "yaw_rate", i)),
                "lat_accel_g": abs(final(h, "lat_accel", i)) / gravity(),
                "speed_m_s": final(h, "speed", i),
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
    b = Batch(setup, len(gears))
    gear, speed, opts = b.straight_starts(gears, fraction)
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
            "entry_speed_m_s": float(speed[i]),
            "loss": h.loss[i],
            "peak_side_slip_deg": peak_deg(h, "side_slip", i),
            "peak_roll_deg": peak_deg(h, "roll", i),
        }
        if held(h, i)[0]:
            r = h["yaw_rate"][:, i]
            r_ss = final(h, "yaw_rate", i)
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
    n = len(gears)
    b = Batch(setup, n)
    gear, speed, opts = b.straight_starts(gears, fraction)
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
            "entry_speed_m_s": float(speed[i]),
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
                "peak_side_slip_deg": peak_deg(h, "side_slip", i, BRAKE_AT),
                "peak_roll_deg": peak_deg(h, "roll", i, BRAKE_AT),
            }
        out.append(row)
    return out


def pivot(setup: Setup) -> dict:
    """A pivot turn needs a neutral (belts driven in opposite senses at rest): the gear
    controls have none (:mod:`tracked_env.task.actions`)."""
    return {"offered": False, "reason": "not offered by this steering system (no neutral)"}
