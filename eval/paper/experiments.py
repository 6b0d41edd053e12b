"""The runs behind Figs 6-10: steer steps on open ground, measured, and judged for loss
of control by the env's own rule (:func:`tracked_env.task.loss_of_control.loss_of_control`).

Each ``figN`` returns the figure's JSON entry and the time histories its plot needs.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from tracked_env.physics import (
    VehicleParams,
    settled_state,
)
from tracked_env.physics import layout as L
from tracked_env.physics.open_loop import ManoeuvreResult, Mode, SteerStep, linear_modes

from ..gears import gear
from . import analysis as A
from .reference import MU_HIGH, MU_LOW, paper_entry, value
from .runs import STEER_ON, steer_steps

DURATION = 40.0  # [s] every manoeuvre; the least-damped turn kept (8.5 m/s) needs > 20 s
SAMPLE_DT = 0.02  # [s] history sampling (and control interval) for Figs 7-10
FIG6_SAMPLE_DT = 0.05  # [s] Fig 6 only needs the final steady window
#: [m/s] Fig 6 commanded mean speeds; the top two roll over, and are reported as such.
FIG6_SPEEDS = tuple(round(0.5 + 0.25 * k, 2) for k in range(35))
SLOPE_FIT_MAX_G = 0.15  # [g] Fig 6 initial slope fitted over latac below this
SETTLE_WINDOW = 4.0  # [s] a turn is settled if its radius over this final window ...
SETTLE_TOL = 0.01  # [-] ... varies by less than this fraction
EPS_CHECK_DIVISOR = 4.0  # Fig 6 slope re-fitted with friction_eps / this, as a check
FIG6_GEAR, FIG7_9_GEAR, FIG10_GEAR = (value(f"fig{f}_gear") for f in ("6", "7_9", "10"))
FIG10_FRACTIONS = value("fig10_fractions")  # of sixth gear's maximum speed


def mode_dict(mode: Mode) -> dict:
    """A linear mode as JSON."""
    return {
        "label": mode.dominant,
        "frequency_rad_s": mode.frequency,
        "damping_ratio": mode.damping_ratio,
        "shares_bounce_roll_pitch": list(mode.shares),
    }


# ---------------------------------------------------------------- Fig 6


def _slope_eps_check(speeds: Sequence[float], duration: float, params: VehicleParams) -> dict:
    """The initial slope again with the friction regularisation ``eps`` a quarter as
    large: the slow turns of the fit have sliding speeds of only ~0.1 m/s."""
    eps = params.track.friction_eps / EPS_CHECK_DIVISOR
    fine = params._replace(track=params.track._replace(friction_eps=eps))
    cases = [SteerStep(v, gear=FIG6_GEAR, mu=MU_HIGH) for v in speeds]
    res = steer_steps(cases, duration, FIG6_SAMPLE_DT, fine).res
    lat = res.steady("lat_accel") / fine.hull.gravity
    slope, intercept = np.polyfit(lat, res.steady_radius(), 1)
    return {"friction_eps_m_s": eps, "slope_m_per_g": float(slope), "intercept_m": float(intercept)}


def _exclusion(speed: float, loss: dict | None, spread: float, peak_roll_deg: float) -> dict | None:
    """Why a Fig 6 turn is left out (lost control, or not settled), or None to keep it."""
    if loss is not None:
        kind = loss["kind"]
        reason = f"{kind} at t = {loss['t_s']:.2f} s (peak |roll| {peak_roll_deg:.0f} deg)"
    elif not (np.isfinite(spread) and spread < SETTLE_TOL):
        kind = "not_settled"
        reason = f"not settled (radius varies {spread:.1%} over the final {SETTLE_WINDOW:g} s)"
    else:
        return None
    return {"speed_m_s": float(speed), "kind": kind, "reason": reason}


def fig6(
    speeds: Sequence[float] = FIG6_SPEEDS,
    duration: float = DURATION,
    params: VehicleParams = VehicleParams(),
    linearise: bool = True,
) -> tuple[dict, ManoeuvreResult]:
    """Steady third-gear turns over ``speeds`` [m/s]: radius [m] against latac [g]."""
    cases = [SteerStep(float(v), gear=FIG6_GEAR, mu=MU_HIGH) for v in speeds]
    res, loss = steer_steps(cases, duration, FIG6_SAMPLE_DT, params)
    radius = res.steady_radius()
    latac = res.steady("lat_accel") / params.hull.gravity
    window = res.t >= res.t[-1] - SETTLE_WINDOW
    with np.errstate(divide="ignore", invalid="ignore"):
        inst = res.speed[:, window] / np.abs(res.yaw_rate[:, window])
        spread = np.ptp(inst, axis=1) / np.mean(inst, axis=1)
    peak_roll = np.degrees(res.peak_roll.max(axis=1))
    why = [_exclusion(v, loss[i], spread[i], peak_roll[i]) for i, v in enumerate(speeds)]
    keep = np.array([i for i, w in enumerate(why) if w is None], dtype=int)
    excluded = [w for w in why if w is not None]

    lat_k, rad_k = latac[keep], radius[keep]
    fit = lat_k < SLOPE_FIT_MAX_G
    slope = intercept = None
    if fit.sum() >= 2:
        slope, intercept = (float(c) for c in np.polyfit(lat_k[fit], rad_k[fit], 1))
        slope_eps = _slope_eps_check([float(speeds[i]) for i in keep[fit]], duration, params)
    else:
        slope_eps = None
    rolled = [e["speed_m_s"] for e in excluded if e["kind"] == "rollover"]

    modes = []
    for i in keep if linearise else ():
        found = linear_modes(res.final_state[i], res.command[i], params, MU_HIGH)
        worst = min(found, key=lambda m: m.damping_ratio)
        modes.append({"speed_m_s": float(speeds[i]), "latac_g": float(latac[i])})
        modes[-1].update(mode_dict(worst))

    result = {
        "points": [[float(a), float(r)] for a, r in zip(lat_k, rad_k, strict=True)],
        "slope_m_per_g": A.finite_or_none(slope),
        "intercept_m": A.finite_or_none(intercept),
        "slope_fit_max_g": SLOPE_FIT_MAX_G,
        "slope_eps_check": slope_eps,
        "speeds_m_s": [float(speeds[i]) for i in keep],
        "actual_speed_m_s": [float(res.steady("speed")[i]) for i in keep],
        "excluded": excluded,
        "oversteer_onset_g": A.oversteer_onset(lat_k, rad_k),
        "max_latac_g": A.finite_or_none(lat_k.max()) if keep.size else None,
        "radius_at_max_latac_m": A.finite_or_none(rad_k[np.argmax(lat_k)]) if keep.size else None,
        "first_rollover_speed_m_s": min(rolled) if rolled else None,
        "least_damped_mode": modes,
        "gear": FIG6_GEAR,
        "steer_ratio": gear(FIG6_GEAR).steer_ratio,
        "mu": MU_HIGH,
        "paper": paper_entry("6"),
    }
    return result, res


# ---------------------------------------------------------------- Figs 7-9


def fig7_9(
    duration: float = DURATION, params: VehicleParams = VehicleParams()
) -> tuple[dict, ManoeuvreResult]:
    """Third gear at its maximum speed (3.61 m/s) on mu 0.84 and 0.17."""
    speed = gear(FIG7_9_GEAR).max_speed
    mus = (MU_HIGH, MU_LOW)
    cases = [SteerStep(speed, gear=FIG7_9_GEAR, mu=m) for m in mus]
    res, loss = steer_steps(cases, duration, SAMPLE_DT, params)
    radius = res.steady_radius()
    beta = np.degrees(res.steady("side_slip"))
    roll = np.degrees(res.steady("roll"))
    tail = res.t >= res.t[-1] - min(10.0, 0.5 * duration)
    out = {}
    for i, mu in enumerate(mus):
        key = f"{mu:.2f}"
        beta_pk = np.degrees(A.signed_peak(res.side_slip[i], res.peak_side_slip[i]))
        roll_pk = np.degrees(A.signed_peak(res.roll[i], res.peak_roll[i]))
        cx, cy, rc = A.fit_circle(res.x[i, tail], res.y[i, tail])
        out[key] = {
            "radius_m": float(radius[i]),
            "side_slip_deg": float(beta[i]),
            "side_slip_peak_deg": float(beta_pk),
            "roll_deg": float(roll[i]),
            "roll_peak_deg": float(roll_pk),
            "side_slip_overshoot_pct": A.overshoot_pct(beta[i], beta_pk),
            "roll_overshoot_pct": A.overshoot_pct(roll[i], roll_pk),
            "path_circle_m": {"centre_x": cx, "centre_y": cy, "radius": rc},
            "status_ok": bool(np.all(res.status[i] == L.STATUS_OK)),
            "loss_of_control": loss[i],
            "speed_m_s": speed,
            "paper": paper_entry("7 8 9", key),
        }
    return out, res


# ---------------------------------------------------------------- Fig 10


def _pick_pitch(modes: list[Mode]) -> tuple[Mode | None, str]:
    pitch = [m for m in modes if m.dominant == "pitch"]
    if not pitch:
        return None, "no mode labelled pitch"
    if len(pitch) > 1:
        worst = min(pitch, key=lambda m: m.damping_ratio)
        return worst, "several modes labelled pitch: least damped"
    return pitch[0], ""


def _zeta(mode: Mode | None) -> float | None:
    return mode.damping_ratio if mode else None


def fig10(
    duration: float = DURATION, params: VehicleParams = VehicleParams()
) -> tuple[dict, ManoeuvreResult]:
    """Sixth gear at 50% and 60% of its maximum speed, mu 0.84: the pitch mode's damping."""
    top = gear(FIG10_GEAR).max_speed
    cases = [SteerStep(f * top, gear=FIG10_GEAR, mu=MU_HIGH) for f in FIG10_FRACTIONS]
    res, loss = steer_steps(cases, duration, SAMPLE_DT, params)
    start = STEER_ON + 3.0 * params.track.transmission_lag
    # Sensitivity: the steady turn is an equilibrium with or without dampers (no
    # compression rates), so the same state linearised without the end dampers
    # shows how much of the pitch damping they provide.
    no_dampers = params._replace(suspension=params.suspension._replace(damping_end=0.0))
    out = {}
    for i, (frac, case) in enumerate(zip(FIG10_FRACTIONS, cases, strict=True)):
        key = f"{round(100 * frac)}"
        state, command = res.final_state[i], res.command[i]
        modes = linear_modes(state, command, params, case.mu)
        pitch, note = _pick_pitch(modes)
        roll = [m for m in modes if m.dominant == "roll"]
        straight = settled_state(case.speed, params=params), np.full(L.NU, case.speed)
        straight_pitch, _ = _pick_pitch(linear_modes(*straight, params, case.mu))
        pitch_nd, _ = _pick_pitch(linear_modes(state, command, no_dampers, case.mu))
        pitch_deg = np.degrees(res.pitch[i])
        tr = A.log_decrement(res.t, pitch_deg, start)
        if tr["oscillatory"]:
            near = min(modes, key=lambda m: abs(m.frequency - tr["frequency_rad_s"]))
            tr["nearest_linear_mode"] = mode_dict(near)
        out[key] = {
            "damping_ratio": _zeta(pitch),
            "frequency_rad_s": pitch.frequency if pitch else None,
            "mode_note": note,
            "pitch_mode": mode_dict(pitch) if pitch else None,
            "roll_mode_damping_ratio": roll[0].damping_ratio if roll else None,
            "roll_mode_frequency_rad_s": roll[0].frequency if roll else None,
            "straight_pitch_damping_ratio": _zeta(straight_pitch),
            "pitch_damping_without_end_dampers": _zeta(pitch_nd),
            "modes": [mode_dict(m) for m in modes],
            "time_response": tr,
            "loss_of_control": loss[i],
            "speed_m_s": case.speed,
            "steady_pitch_deg": float(np.degrees(res.steady("pitch")[i])),
            "peak_pitch_deg": float(pitch_deg[np.argmax(np.abs(pitch_deg))]),
            "paper": paper_entry("10", key),
        }
    return out, res
