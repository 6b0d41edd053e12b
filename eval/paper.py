"""Reproduce the responses of Purdy's paper, Figs 6-10, from the model.

    python -m eval.paper --out DIR

writes ``fig6.png`` ... ``fig10.png`` and ``paper.json`` into DIR and prints each
figure's key number beside the paper's. Every simulation goes through
:mod:`tracked_env.physics.manoeuvres` (steer steps, steady turns, linear modes); this
module only chooses the cases, measures the histories and draws them.

Sign convention: the model uses ISO 8855 (x forward, y left, z up). In a left turn
(positive yaw rate) the side slip is negative, the roll positive (right side lowered:
the hull rolls out of the turn) and a positive pitch lowers the nose. The paper's
Figs 8 and 9 show negative side slip *and* negative roll: side slip maps one to one,
roll maps to minus ours, so roll is compared by magnitude. Plots show our signed values.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from tqdm import tqdm

from tracked_env.physics import (
    VehicleParams,
    gear_table,
    settled_state,
)
from tracked_env.physics import layout as L
from tracked_env.physics.manoeuvres import (
    ManoeuvreResult,
    Mode,
    SteerStep,
    linear_modes,
    steer_step,
)

# ---------------------------------------------------------------- conditions

MU_HIGH = 0.84  # [-] the paper's validated friction (Sec. 3)
MU_LOW = 0.17  # [-] the paper's low-friction case (Sec. 4.1)
STEER_ON = 1.0  # [s] steer engaged after one second of straight running
DURATION = 40.0  # [s] every manoeuvre; the least-damped turn kept (8.5 m/s) needs > 20 s
SAMPLE_DT = 0.02  # [s] history sampling (and control interval) for Figs 7-10
FIG6_SAMPLE_DT = 0.05  # [s] Fig 6 only needs the final steady window
#: [m/s] Fig 6 commanded mean speeds; the top two roll over, and are reported as such.
FIG6_SPEEDS = tuple(round(0.5 + 0.25 * k, 2) for k in range(35))
SLOPE_FIT_MAX_G = 0.15  # [g] Fig 6 initial slope fitted over latac below this
SETTLE_WINDOW = 4.0  # [s] a turn is settled if its radius over this final window ...
SETTLE_TOL = 0.01  # [-] ... varies by less than this fraction
EPS_CHECK_DIVISOR = 4.0  # Fig 6 slope re-fitted with friction_eps / this, as a check
OVERSTEER_DROP = 0.01  # [-] radius must fall this fraction below its peak to count
ROLLOVER_ROLL_DEG = 30.0  # [deg] |roll| beyond this is a rollover (steady turns reach ~7)
FIG10_FRACTIONS = (0.5, 0.6)  # of sixth gear's maximum speed, [P] Sec. 4.2
DETREND_SIGMA = 0.5  # [s] pitch log-decrement high-pass (passes 90% at 4.3 rad/s)

#: The paper's key numbers, quoted from its text (the figures are not in the reference).
PAPER = {
    "fig6": {
        "slope_m_per_g": 2.4,
        "oversteer_onset_g": 0.5,
        "trial_max_g": 0.34,
        "quote": "initial rate of increase is 2.4 m/g ... going into oversteer just under 0.5g",
    },
    "fig7_9": {
        "0.84": {
            "radius_m": 6.0,
            "side_slip_deg": -4.0,
            "side_slip_peak_deg": -4.0,
            "roll_deg": -2.0,
            "roll_peak_deg": -2.0,
            "quote": "constant radius of about 6.0m ... side slip about -4 deg without "
            "overshoot ... roll almost -2 deg again without overshoot",
        },
        "0.17": {
            "radius_m": 4.0,
            "side_slip_deg": -45.0,
            "side_slip_peak_deg": -70.0,
            "roll_deg": -0.8,
            "roll_peak_deg": -0.8 * 1.4,
            "quote": "radius of almost 4.0m ... side slip peak just over -70 deg, final "
            "value just over -45 deg ... roll about -0.8 deg, overshoots by about 40%",
        },
    },
    "fig10": {
        "50": {
            "damping_ratio": None,
            "quote": "at 50% maximum speed the damping is relatively low",
        },
        "60": {"damping_ratio": 0.0, "quote": "when increased to 60% the damping approaches zero"},
    },
}

SIGN_NOTE = (
    "ISO 8855 axes (x forward, y left, z up). Left turn: side slip negative, roll positive "
    "(hull rolls out of the turn), pitch positive nose down. The paper plots negative side "
    "slip and negative roll: side slip compares one to one, roll by magnitude (paper roll = "
    "-ours)."
)


def _f(x: float | None) -> float | None:
    """A JSON-safe float: None for None, NaN or inf."""
    if x is None:
        return None
    x = float(x)
    return x if math.isfinite(x) else None


def _mode_dict(mode: Mode) -> dict:
    return {
        "label": mode.dominant,
        "frequency_rad_s": mode.frequency,
        "damping_ratio": mode.damping_ratio,
        "shares_bounce_roll_pitch": list(mode.shares),
    }


def _signed_peak(history: np.ndarray, peak_abs: np.ndarray) -> float:
    """Largest |value| over the substeps (``peak_abs``), with the sign of the sampled extreme."""
    k = int(np.argmax(np.abs(history)))
    return float(math.copysign(np.max(peak_abs), history[k]))


def _overshoot_pct(steady: float, peak: float) -> float | None:
    return _f(100.0 * (abs(peak) - abs(steady)) / abs(steady)) if steady else None


def fit_circle(x: np.ndarray, y: np.ndarray) -> tuple[float, float, float]:
    """Least-squares circle through points (Kasa fit): centre x, centre y, radius [m]."""
    a = np.column_stack([x, y, np.ones_like(x)])
    (cx2, cy2, c), *_ = np.linalg.lstsq(a, x * x + y * y, rcond=None)
    cx, cy = 0.5 * cx2, 0.5 * cy2
    return float(cx), float(cy), float(math.sqrt(c + cx * cx + cy * cy))


# ---------------------------------------------------------------- Fig 6


def oversteer_onset(latac: np.ndarray, radius: np.ndarray) -> float | None:
    """Latac [g] where the radius of turn starts to fall (oversteer), or None.

    The onset is the latac of the largest radius, if some higher latac has a radius
    lower by more than :data:`OVERSTEER_DROP`. The dip of a fraction of a percent at
    walking pace is not oversteer: it comes from the friction regularisation ``eps``
    (the sliding speeds there are ~0.1 m/s) and goes with a smaller ``eps``.
    """
    order = np.argsort(latac)
    lat, rad = latac[order], radius[order]
    if rad.size < 2:
        return None
    k = int(np.argmax(rad))
    if k < rad.size - 1 and rad[k + 1 :].min() < (1.0 - OVERSTEER_DROP) * rad[k]:
        return float(lat[k])
    return None


def _slope_eps_check(
    speeds: Sequence[float], duration: float, params: VehicleParams, wanted: bool
) -> dict | None:
    """The initial slope again with the friction regularisation ``eps`` a quarter as
    large: the slow turns of the fit have sliding speeds of only ~0.1 m/s."""
    if not wanted or len(speeds) < 2:
        return None
    eps = params.track.friction_eps / EPS_CHECK_DIVISOR
    fine = params._replace(track=params.track._replace(friction_eps=eps))
    res = steer_step(
        [SteerStep(v, gear=3, mu=MU_HIGH) for v in speeds], STEER_ON, duration, FIG6_SAMPLE_DT, fine
    )
    lat = res.steady("lat_accel") / fine.hull.gravity
    slope, intercept = np.polyfit(lat, res.steady_radius(), 1)
    return {"friction_eps_m_s": eps, "slope_m_per_g": float(slope), "intercept_m": float(intercept)}


def fig6(
    speeds: Sequence[float] = FIG6_SPEEDS,
    duration: float = DURATION,
    params: VehicleParams = VehicleParams(),
    linearise: bool = True,
) -> tuple[dict, ManoeuvreResult]:
    """Steady third-gear turns over ``speeds`` [m/s]: radius [m] against latac [g]."""
    gear = gear_table()[2]
    g = params.hull.gravity
    cases = [SteerStep(float(v), gear=3, mu=MU_HIGH) for v in speeds]
    res = steer_step(cases, STEER_ON, duration, FIG6_SAMPLE_DT, params)
    radius = res.steady_radius()
    latac = res.steady("lat_accel") / g
    actual_speed = res.steady("speed")
    window = res.t >= res.t[-1] - SETTLE_WINDOW
    with np.errstate(divide="ignore", invalid="ignore"):
        inst = res.speed[:, window] / np.abs(res.yaw_rate[:, window])
        spread = np.ptp(inst, axis=1) / np.mean(inst, axis=1)
    status = res.status.max(axis=1).astype(int)
    peak_roll = np.degrees(res.peak_roll.max(axis=1))

    keep, excluded = [], []
    for i, v in enumerate(speeds):
        if status[i] != L.STATUS_OK:
            reason = f"numerical: {L.STATUS_MESSAGES[status[i]]}"
        elif peak_roll[i] > ROLLOVER_ROLL_DEG:
            reason = f"rolled over (peak |roll| {peak_roll[i]:.0f} deg)"
        elif not (np.isfinite(spread[i]) and spread[i] < SETTLE_TOL):
            reason = (
                f"not settled (radius varies {spread[i]:.1%} over the final {SETTLE_WINDOW:g} s)"
            )
        else:
            keep.append(i)
            continue
        excluded.append({"speed_m_s": float(v), "reason": reason})
    keep = np.array(keep, dtype=int)

    lat_k, rad_k = latac[keep], radius[keep]
    fit = lat_k < SLOPE_FIT_MAX_G
    slope = intercept = None
    if fit.sum() >= 2:
        slope, intercept = (float(c) for c in np.polyfit(lat_k[fit], rad_k[fit], 1))
    onset = oversteer_onset(lat_k, rad_k)
    slope_eps = _slope_eps_check(
        [float(speeds[i]) for i in keep[fit]], duration, params, slope is not None
    )
    rolled = [e["speed_m_s"] for e in excluded if e["reason"].startswith("rolled")]

    modes = []
    if linearise and keep.size:
        for i in keep:
            found = linear_modes(res.final_state[i], res.command[i], params, MU_HIGH)
            worst = min(found, key=lambda m: m.damping_ratio)
            modes.append({"speed_m_s": float(speeds[i]), "latac_g": float(latac[i])})
            modes[-1].update(_mode_dict(worst))

    result = {
        "points": [[float(a), float(r)] for a, r in zip(lat_k, rad_k, strict=True)],
        "slope_m_per_g": _f(slope),
        "intercept_m": _f(intercept),
        "slope_fit_max_g": SLOPE_FIT_MAX_G,
        "slope_eps_check": slope_eps,
        "speeds_m_s": [float(speeds[i]) for i in keep],
        "actual_speed_m_s": [float(actual_speed[i]) for i in keep],
        "excluded": excluded,
        "oversteer_onset_g": onset,
        "max_latac_g": _f(lat_k.max()) if keep.size else None,
        "radius_at_max_latac_m": _f(rad_k[np.argmax(lat_k)]) if keep.size else None,
        "first_rollover_speed_m_s": min(rolled) if rolled else None,
        "least_damped_mode": modes,
        "gear": 3,
        "steer_ratio": gear.steer_ratio,
        "mu": MU_HIGH,
        "paper": PAPER["fig6"],
    }
    return result, res


# ---------------------------------------------------------------- Figs 7-9


def fig7_9(
    duration: float = DURATION, params: VehicleParams = VehicleParams()
) -> tuple[dict, ManoeuvreResult]:
    """Third gear at its maximum speed (3.61 m/s) on mu 0.84 and 0.17."""
    speed = gear_table()[2].max_speed
    mus = (MU_HIGH, MU_LOW)
    res = steer_step(
        [SteerStep(speed, gear=3, mu=m) for m in mus], STEER_ON, duration, SAMPLE_DT, params
    )
    radius = res.steady_radius()
    beta = np.degrees(res.steady("side_slip"))
    roll = np.degrees(res.steady("roll"))
    tail = res.t >= res.t[-1] - min(10.0, 0.5 * duration)
    out = {}
    for i, mu in enumerate(mus):
        key = f"{mu:.2f}"
        beta_pk = math.degrees(_signed_peak(res.side_slip[i], res.peak_side_slip[i]))
        roll_pk = math.degrees(_signed_peak(res.roll[i], res.peak_roll[i]))
        cx, cy, rc = fit_circle(res.x[i, tail], res.y[i, tail])
        out[key] = {
            "radius_m": float(radius[i]),
            "side_slip_deg": float(beta[i]),
            "side_slip_peak_deg": beta_pk,
            "roll_deg": float(roll[i]),
            "roll_peak_deg": roll_pk,
            "side_slip_overshoot_pct": _overshoot_pct(beta[i], beta_pk),
            "roll_overshoot_pct": _overshoot_pct(roll[i], roll_pk),
            "path_circle_m": {"centre_x": cx, "centre_y": cy, "radius": rc},
            "status_ok": bool(np.all(res.status[i] == L.STATUS_OK)),
            "speed_m_s": speed,
            "paper": PAPER["fig7_9"][key],
        }
    return out, res


# ---------------------------------------------------------------- Fig 10


def _high_pass(x: np.ndarray, dt: float, sigma: float) -> np.ndarray:
    """``x`` less its Gaussian-smoothed self (std ``sigma`` [s]): removes slow drift."""
    n = int(math.ceil(4.0 * sigma / dt))
    if x.size <= n + 1:
        return x - x.mean()
    kern = np.exp(-0.5 * (np.arange(-n, n + 1) * dt / sigma) ** 2)
    kern /= kern.sum()
    return x - np.convolve(np.pad(x, n, mode="reflect"), kern, mode="valid")


def log_decrement(
    t: np.ndarray,
    x: np.ndarray,
    start: float,
    sigma: float = DETREND_SIGMA,
    min_half_cycles: int = 4,
    max_spread: float = 0.3,
    floor: float = 1e-3,
) -> dict:
    """Damping of the oscillation in ``x`` (any unit) after time ``start`` [s].

    ``x`` is high-passed (:func:`_high_pass`), its successive extrema give half-cycle
    amplitudes; while they stay above ``floor`` times the largest, a straight-line fit
    of log amplitude against time gives the decay rate sigma [1/s] and the mean
    half-period the damped frequency w_d; zeta = sigma / sqrt(sigma^2 + w_d^2). The
    oscillation must last ``min_half_cycles`` and its half-periods vary by less than
    ``max_spread`` (coefficient of variation), else it is reported as not oscillatory.
    """
    not_osc = {"oscillatory": False, "damping_ratio": None, "frequency_rad_s": None}
    dt = float(t[1] - t[0])
    d = _high_pass(np.asarray(x, dtype=np.float64), dt, sigma)
    m = (t >= start) & (t <= t[-1] - 4.0 * sigma)
    tt, dd = t[m], d[m]
    turns = np.flatnonzero(np.diff(np.sign(np.diff(dd))) != 0) + 1
    if turns.size < 2:
        return not_osc | {"reason": "no extrema after the steer-on transient"}
    te, xe = tt[turns], dd[turns]
    amp = 0.5 * np.abs(np.diff(xe))
    scale = np.max(np.abs(x - x[0]))
    if amp.max() < floor * scale:
        return not_osc | {"reason": "oscillation below 0.1% of the response"}
    first = int(np.argmax(amp))
    above = amp[first:] > floor * amp[first]
    n = above.size if above.all() else int(np.argmin(above))
    amp = amp[first : first + n]
    tmid = 0.5 * (te[first + 1 : first + 1 + n] + te[first : first + n])
    half = np.diff(te)[first : first + n]
    if n < min_half_cycles:
        return not_osc | {"reason": f"only {n} half-cycles above the floor"}
    spread = float(half.std() / half.mean())
    if spread > max_spread:
        return not_osc | {"reason": f"extrema irregular (half-period spread {spread:.0%})"}
    slope, log_a0 = (float(c) for c in np.polyfit(tmid, np.log(amp), 1))
    decay = -slope
    wd = math.pi / float(half.mean())
    return {
        "oscillatory": True,
        "damping_ratio": decay / math.hypot(decay, wd),
        "frequency_rad_s": math.hypot(decay, wd),
        "damped_period_s": 2.0 * math.pi / wd,
        "log_decrement_per_cycle": 2.0 * math.pi * decay / wd,
        "half_cycles": int(n),
        "half_period_spread": spread,
        "window_s": [float(tmid[0]), float(tmid[-1])],
        "envelope": {"t_s": tmid.tolist(), "amplitude": amp.tolist()},
        "envelope_fit": {"decay_rate_per_s": decay, "log_amplitude_at_t0": log_a0},
    }


def _pick_pitch(modes: list[Mode]) -> tuple[Mode | None, str]:
    pitch = [m for m in modes if m.dominant == "pitch"]
    if not pitch:
        return None, "no mode labelled pitch"
    if len(pitch) > 1:
        return min(
            pitch, key=lambda m: m.damping_ratio
        ), "several modes labelled pitch: least damped"
    return pitch[0], ""


def fig10(
    duration: float = DURATION, params: VehicleParams = VehicleParams()
) -> tuple[dict, ManoeuvreResult]:
    """Sixth gear at 50% and 60% of its maximum speed, mu 0.84: the pitch mode's damping."""
    g6 = gear_table()[5]
    cases = [SteerStep(f * g6.max_speed, gear=6, mu=MU_HIGH) for f in FIG10_FRACTIONS]
    res = steer_step(cases, STEER_ON, duration, SAMPLE_DT, params)
    start = STEER_ON + 3.0 * params.track.transmission_lag
    out = {}
    for i, (frac, case) in enumerate(zip(FIG10_FRACTIONS, cases, strict=True)):
        key = f"{round(100 * frac)}"
        state, command = res.final_state[i], res.command[i]
        modes = linear_modes(state, command, params, case.mu)
        pitch, note = _pick_pitch(modes)
        roll = [m for m in modes if m.dominant == "roll"]
        straight = linear_modes(
            settled_state(case.speed, params=params), np.full(L.NU, case.speed), params, case.mu
        )
        straight_pitch, _ = _pick_pitch(straight)
        # Sensitivity: the steady turn is an equilibrium with or without dampers (no
        # compression rates), so the same state linearised without the end dampers
        # shows how much of the pitch damping they provide.
        no_dampers = params._replace(suspension=params.suspension._replace(damping_end=0.0))
        pitch_nd, _ = _pick_pitch(linear_modes(state, command, no_dampers, case.mu))
        pitch_deg = np.degrees(res.pitch[i])
        tr = log_decrement(res.t, pitch_deg, start)
        if tr["oscillatory"]:
            near = min(modes, key=lambda m: abs(m.frequency - tr["frequency_rad_s"]))
            tr["nearest_linear_mode"] = _mode_dict(near)
        out[key] = {
            "damping_ratio": pitch.damping_ratio if pitch else None,
            "frequency_rad_s": pitch.frequency if pitch else None,
            "mode_note": note,
            "pitch_mode": _mode_dict(pitch) if pitch else None,
            "roll_mode_damping_ratio": roll[0].damping_ratio if roll else None,
            "roll_mode_frequency_rad_s": roll[0].frequency if roll else None,
            "straight_pitch_damping_ratio": straight_pitch.damping_ratio
            if straight_pitch
            else None,
            "pitch_damping_without_end_dampers": pitch_nd.damping_ratio if pitch_nd else None,
            "modes": [_mode_dict(m) for m in modes],
            "time_response": tr,
            "speed_m_s": case.speed,
            "steady_pitch_deg": float(np.degrees(res.steady("pitch")[i])),
            "peak_pitch_deg": float(pitch_deg[np.argmax(np.abs(pitch_deg))]),
            "paper": PAPER["fig10"][key],
        }
    return out, res


# ---------------------------------------------------------------- plots


def _third_gear() -> str:
    g3 = gear_table()[2]
    return f"third gear (n = {g3.steer_ratio:g}) at {g3.max_speed:g} m/s"


def _save(fig: Figure, path: Path) -> None:
    fig.savefig(path, dpi=120)


def plot_fig6(r6: dict, path: Path) -> None:
    fig = Figure(figsize=(7.5, 7.0), layout="constrained")
    ax, axz = fig.subplots(2, 1, sharex=True, height_ratios=[2.2, 1])
    pts = np.array(r6["points"]).reshape(-1, 2)
    ax.plot(pts[:, 0], pts[:, 1], "o-", ms=4, label="model, steady turns (settled)")
    if r6["slope_m_per_g"] is not None:
        xs = np.array([0.0, SLOPE_FIT_MAX_G])
        ax.plot(
            xs,
            r6["intercept_m"] + r6["slope_m_per_g"] * xs,
            "k-",
            lw=2.5,
            alpha=0.5,
            label=f"model initial slope {r6['slope_m_per_g']:.2f} m/g (fit < {SLOPE_FIT_MAX_G} g)",
        )
        xs = np.array([0.0, 0.5])
        ax.plot(
            xs,
            r6["intercept_m"] + PAPER["fig6"]["slope_m_per_g"] * xs,
            "r--",
            label="paper initial slope 2.4 m/g (drawn from model intercept)",
        )
    ax.axvline(
        PAPER["fig6"]["oversteer_onset_g"],
        color="r",
        ls=":",
        label="paper: oversteer just under 0.5 g",
    )
    ax.axvline(
        PAPER["fig6"]["trial_max_g"], color="grey", ls=":", label="paper: trial data end, 0.34 g"
    )
    if r6["excluded"]:
        txt = "excluded:\n" + "\n".join(
            f"{e['speed_m_s']:.2f} m/s: {e['reason']}" for e in r6["excluded"]
        )
        ax.text(
            0.02,
            0.97,
            txt,
            transform=ax.transAxes,
            va="top",
            fontsize=7,
            bbox={"fc": "white", "alpha": 0.8, "ec": "0.7"},
        )
    ax.set_ylabel("radius of turn [m]")
    ax.set_title(
        "Fig 6 analogue: radius of turn vs lateral acceleration\n"
        f"third gear (n = {r6['steer_ratio']}), mu = {r6['mu']}, steady turns after the steer step"
    )
    ax.legend(loc="center left", fontsize=8)
    ax.grid(alpha=0.3)
    if r6["least_damped_mode"]:
        lm = r6["least_damped_mode"]
        axz.plot(
            [m["latac_g"] for m in lm],
            [m["damping_ratio"] for m in lm],
            "s-",
            ms=3,
            color="C2",
            label="least-damped hull mode (linearised about each steady turn)",
        )
        axz.axhline(0.0, color="k", lw=0.8)
        axz.legend(fontsize=8)
    axz.set_xlabel("lateral acceleration [g]")
    axz.set_ylabel("damping ratio [-]")
    axz.grid(alpha=0.3)
    _save(fig, path)


def plot_fig7(r79: dict, res: ManoeuvreResult, path: Path) -> None:
    fig = Figure(figsize=(7.5, 6.5), layout="constrained")
    ax = fig.subplots()
    theta = np.linspace(0.0, 2.0 * np.pi, 200)
    for i, (key, r) in enumerate(r79.items()):
        ax.plot(
            res.x[i], res.y[i], color=f"C{i}", label=f"model, mu = {key}: R = {r['radius_m']:.2f} m"
        )
        c = r["path_circle_m"]
        rp = r["paper"]["radius_m"]
        ax.plot(
            c["centre_x"] + rp * np.cos(theta),
            c["centre_y"] + rp * np.sin(theta),
            ":",
            color=f"C{i}",
            label=f"paper radius {rp:.1f} m (about the model's turn centre)",
        )
    k_on = int(np.searchsorted(res.t, STEER_ON))
    ax.plot(res.x[0, k_on], res.y[0, k_on], "k^", label=f"steer engaged, t = {STEER_ON:g} s")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (world, initial heading) [m]")
    ax.set_ylabel("y (world, ISO: left) [m]")
    ax.set_title(
        "Fig 7 analogue: paths over the ground\n"
        f"{_third_gear()}, left steer at t = {STEER_ON:g} s, {res.t[-1]:.0f} s"
    )
    ax.legend(fontsize=8, loc="best")
    ax.grid(alpha=0.3)
    _save(fig, path)


def _plot_time(
    r79: dict,
    res: ManoeuvreResult,
    name: str,
    path: Path,
    ylabel: str,
    title: str,
    note: str,
    paper_sign: float,
) -> None:
    fig = Figure(figsize=(8.0, 5.0), layout="constrained")
    ax = fig.subplots()
    hist = getattr(res, name)
    for i, (key, r) in enumerate(r79.items()):
        steady, peak = r[f"{name}_deg"], r[f"{name}_peak_deg"]
        ax.plot(
            res.t,
            np.degrees(hist[i]),
            color=f"C{i}",
            label=f"model, mu = {key}: steady {steady:.2f}, peak {peak:.2f} deg",
        )
        p = r["paper"]
        ax.axhline(
            paper_sign * p[f"{name}_deg"],
            color=f"C{i}",
            ls="--",
            lw=1,
            label=f"paper steady {p[f'{name}_deg']:g} deg (mu = {key})",
        )
        if abs(p[f"{name}_peak_deg"]) > abs(p[f"{name}_deg"]):
            ax.axhline(
                paper_sign * p[f"{name}_peak_deg"],
                color=f"C{i}",
                ls=":",
                lw=1,
                label=f"paper peak {p[f'{name}_peak_deg']:.2g} deg (mu = {key})",
            )
    ax.axvline(STEER_ON, color="k", lw=0.8, ls=":")
    ax.set_xlabel("time [s]")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.plot([], [], " ", label=note)
    ax.legend(fontsize=8, loc="best")
    ax.grid(alpha=0.3)
    _save(fig, path)


def plot_fig10(r10: dict, res: ManoeuvreResult, path: Path) -> None:
    fig = Figure(figsize=(8.0, 7.5), layout="constrained")
    ax, axe = fig.subplots(2, 1)
    t0 = STEER_ON
    g6 = gear_table()[5]
    for i, (key, r) in enumerate(r10.items()):
        z = r["damping_ratio"]
        zs = f"{z:.3f}" if z is not None else "n/a"
        ax.plot(
            res.t,
            np.degrees(res.pitch[i]),
            color=f"C{i}",
            label=f"{key}% ({r['speed_m_s']:.2f} m/s): pitch-mode zeta {zs} (linearised)",
        )
        tr = r["time_response"]
        if not tr["oscillatory"]:
            continue
        env = tr["envelope"]
        tt = np.array(env["t_s"])
        fit = tr["envelope_fit"]
        a_fit = np.exp(fit["log_amplitude_at_t0"] - fit["decay_rate_per_s"] * tt)
        axe.semilogy(tt, env["amplitude"], "o", ms=3, color=f"C{i}")
        axe.semilogy(
            tt,
            a_fit,
            "-",
            color=f"C{i}",
            lw=1.5,
            label=f"{key}%: log decrement fit, zeta {tr['damping_ratio']:.3f} at "
            f"{tr['frequency_rad_s']:.2f} rad/s",
        )
        for mode, ls in ((r["pitch_mode"], "--"), (tr.get("nearest_linear_mode"), "-.")):
            if mode is None or (ls == "-." and mode["label"] == "pitch"):
                continue
            rate = mode["damping_ratio"] * mode["frequency_rad_s"]
            axe.semilogy(
                tt,
                a_fit[0] * np.exp(-rate * (tt - tt[0])),
                ls,
                color=f"C{i}",
                lw=1,
                alpha=0.7,
                label=f"{key}%: linear {mode['label']} mode, zeta {mode['damping_ratio']:.3f}",
            )
        if key == "60":
            axe.axhline(
                a_fit[0],
                color="r",
                ls=":",
                lw=1,
                label="paper at 60%: damping approaches zero (no decay)",
            )
    ax.axvline(t0, color="k", lw=0.8, ls=":")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("pitch angle [deg] (ISO: + nose down)")
    ax.set_title(
        f"Fig 10 analogue: pitch in a corner, sixth gear (n = {g6.steer_ratio:g}), mu = {MU_HIGH}\n"
        f"at 50% and 60% of {g6.max_speed:g} m/s, steer engaged at t = {t0:g} s"
    )
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    axe.set_xlabel("time [s]")
    axe.set_ylabel("detrended pitch half-cycle amplitude [deg]")
    axe.set_title("oscillation decay after the steer-on transient", fontsize=10)
    if axe.get_legend_handles_labels()[0]:
        axe.legend(fontsize=7)
    else:
        axe.text(0.5, 0.5, "not measurably oscillatory", transform=axe.transAxes, ha="center")
    axe.grid(alpha=0.3, which="both")
    _save(fig, path)


# ---------------------------------------------------------------- report


def _fmt(x: float | None, spec: str = ".2f") -> str:
    return "n/a" if x is None else format(x, spec)


def explain(result: dict) -> list[str]:
    """Plain-text notes on where and why the model differs from the paper."""
    r6, r10 = result["fig6"], result["fig10"]
    notes = [f"Sign convention: {SIGN_NOTE}"]
    lm = r6["least_damped_mode"]
    if r6["oversteer_onset_g"] is None and r6["points"]:
        top = max(range(len(r6["speeds_m_s"])), key=lambda k: r6["points"][k][0])
        low = min(range(len(r6["points"])), key=lambda k: r6["points"][k][1])
        s = (
            f"Fig 6: the radius rises with latac (understeer) from its minimum "
            f"{r6['points'][low][1]:.2f} m at {r6['points'][low][0]:.2f} g to "
            f"{r6['radius_at_max_latac_m']:.1f} m at {r6['max_latac_g']:.2f} g "
            f"({r6['speeds_m_s'][top]:.2f} m/s commanded mean speed); it never falls by more "
            f"than {OVERSTEER_DROP:.0%}, so the model does not go into oversteer."
        )
        if r6["first_rollover_speed_m_s"] is not None:
            s += f" From {r6['first_rollover_speed_m_s']:.2f} m/s the vehicle rolls over instead."
        if lm:
            ref = PAPER["fig6"]["oversteer_onset_g"]
            mid = min(lm, key=lambda m: abs(m["latac_g"] - ref))
            hi = max(lm, key=lambda m: m["latac_g"])
            s += (
                " Why: linearised about each steady turn, the least-damped hull mode loses "
                f"damping as latac rises: zeta {mid['damping_ratio']:.3f} at "
                f"{mid['latac_g']:.2f} g (where the paper puts its oversteer) and "
                f"{hi['damping_ratio']:.3f} at {hi['latac_g']:.2f} g ({hi['frequency_rad_s']:.1f} "
                f"rad/s; linear_modes labels it '{hi['label']}', roll and pitch being coupled in "
                "the turn). Beyond that the turn goes unstable in a growing roll-yaw oscillation "
                "and the vehicle rolls over before the radius ever falls."
            )
        s += (
            " The hull also runs faster than the commanded mean as the inner track unloads and "
            f"skids (actual {r6['actual_speed_m_s'][top]:.1f} m/s at the top point), which "
            "lengthens the radius. With the paper's stated data (CoM at the plan centre, equal "
            f"stations, uniform Coulomb friction, no rolling resistance or drag, n = "
            f"{r6['steer_ratio']:g}) we "
            "find nothing that would make this model oversteer; the paper does not say what "
            "produced its oversteer just under 0.5 g. No parameter was tuned."
        )
        notes.append(s)
    elif r6["oversteer_onset_g"] is not None:
        notes.append(
            f"Fig 6: the radius first falls with latac at {r6['oversteer_onset_g']:.2f} g."
        )
    eps_check = r6.get("slope_eps_check")
    if eps_check and r6["slope_m_per_g"] is not None:
        change = eps_check["slope_m_per_g"] / r6["slope_m_per_g"] - 1.0
        notes.append(
            f"Fig 6 initial slope and friction eps: {r6['slope_m_per_g']:.2f} m/g at the "
            f"default eps, {eps_check['slope_m_per_g']:.2f} m/g at eps = "
            f"{eps_check['friction_eps_m_s']:g} m/s ({change:+.1%}). "
            + (
                "Converged: the regularisation does not shape the slope."
                if abs(change) < 0.005
                else "The slow turns of the fit slide at only a few cm/s near the turning "
                "poles, so the regularisation still shows there."
            )
        )
    if r6["excluded"]:
        notes.append(
            "Fig 6 excluded: "
            + "; ".join(f"{e['speed_m_s']:.2f} m/s {e['reason']}" for e in r6["excluded"])
        )
    a, b = r10.get("50", {}), r10.get("60", {})
    if a and b:
        za, zb = _fmt(a["damping_ratio"], ".3f"), _fmt(b["damping_ratio"], ".3f")
        z_straight = _fmt(b["straight_pitch_damping_ratio"], ".3f")
        z_nodamp = _fmt(b["pitch_damping_without_end_dampers"], ".3f")
        ra, rb = (
            _fmt(a["roll_mode_damping_ratio"], ".3f"),
            _fmt(b["roll_mode_damping_ratio"], ".3f"),
        )
        s = (
            f"Fig 10: the pitch mode's damping ratio (linearised about the steady turn) is {za} "
            f"at 50% and {zb} at 60% ({_fmt(b['frequency_rad_s'])} rad/s; {z_straight} in "
            "straight running): it does not fall with speed. It comes almost all from the "
            f"end-station dampers (without them, {z_nodamp} at 60%), which the turn does not "
            f"change. What falls with speed is the roll mode, zeta {ra} -> {rb}."
        )
        tb = b["time_response"]
        if tb["oscillatory"]:
            near = tb["nearest_linear_mode"]
            s += (
                f" By log decrement the pitch response at 60% rings at "
                f"{tb['frequency_rad_s']:.2f} rad/s with zeta {tb['damping_ratio']:.3f}, nearest "
                f"the linear {near['label']} mode ({near['frequency_rad_s']:.2f} rad/s)"
            )
            if near["label"] != "pitch":
                s += (
                    ": the roll mode shows through in pitch, so the pitch trace does look less "
                    "damped at 60%"
                )
            s += "."
        else:
            s += f" The 60% pitch response is not measurably oscillatory ({tb['reason']})."
        s += (
            " The paper's 'damping approaches zero' at 60% is not reproduced with the stated "
            "parameters (none was tuned)."
        )
        notes.append(s)
    return notes


def render_table(result: dict) -> str:
    """The key numbers beside the paper's, as a plain-text table, then the notes."""
    r6, r79, r10 = result["fig6"], result["fig7_9"], result["fig10"]
    eps_check = r6.get("slope_eps_check")
    rows = [
        ("6", "initial slope dR/d(latac), < 0.15 g", f"{_fmt(r6['slope_m_per_g'])} m/g", "2.4 m/g"),
        (
            "6",
            "  same, friction eps / 4 (convergence)",
            f"{_fmt(eps_check['slope_m_per_g'])} m/g" if eps_check else "n/a",
            "",
        ),
        (
            "6",
            "oversteer onset",
            f"{_fmt(r6['oversteer_onset_g'])} g"
            if r6["oversteer_onset_g"] is not None
            else f"none up to {_fmt(r6['max_latac_g'])} g",
            "just under 0.5 g",
        ),
        (
            "6",
            "first rollover (commanded speed)",
            f"{_fmt(r6['first_rollover_speed_m_s'])} m/s",
            "not reported",
        ),
    ]
    paper_words = {
        "0.84": ("about 6.0 m", "about -4 / -4 deg (none)", "almost 2 / 2 deg (none)"),
        "0.17": ("almost 4.0 m", "just over -45 / -70 deg", "about 0.8 / 1.1 deg (~40%)"),
    }
    for key, r in r79.items():
        pw = paper_words.get(key, ("", "", ""))
        rows += [
            ("7", f"steady radius, mu {key}", f"{r['radius_m']:.2f} m", pw[0]),
            (
                "8",
                f"side slip steady / peak, mu {key}",
                f"{r['side_slip_deg']:.1f} / {r['side_slip_peak_deg']:.1f} deg "
                f"({_fmt(r['side_slip_overshoot_pct'], '.0f')}%)",
                pw[1],
            ),
            (
                "9",
                f"|roll| steady / peak, mu {key}",
                f"{abs(r['roll_deg']):.2f} / {abs(r['roll_peak_deg']):.2f} deg "
                f"({_fmt(r['roll_overshoot_pct'], '.0f')}%)",
                pw[2],
            ),
        ]
    for key, r in r10.items():
        tr = r["time_response"]
        rows += [
            (
                "10",
                f"pitch-mode damping, {key}% (linearised)",
                f"{_fmt(r['damping_ratio'], '.3f')} at {_fmt(r['frequency_rad_s'])} rad/s",
                "relatively low" if key == "50" else "approaches zero",
            ),
            (
                "10",
                f"pitch log decrement, {key}% (time resp.)",
                f"{tr['damping_ratio']:.3f} at {tr['frequency_rad_s']:.2f} rad/s"
                if tr["oscillatory"]
                else "not measurably oscillatory",
                "",
            ),
            (
                "10",
                f"roll-mode damping, {key}% (linearised)",
                _fmt(r["roll_mode_damping_ratio"], ".3f"),
                "",
            ),
        ]
    head = ("Fig", "Quantity", "Model", "Paper")
    widths = [max(len(str(row[c])) for row in rows + [head]) for c in range(4)]
    line = "  ".join("-" * w for w in widths)
    out = ["  ".join(h.ljust(w) for h, w in zip(head, widths, strict=True)), line]
    out += ["  ".join(str(v).ljust(w) for v, w in zip(row, widths, strict=True)) for row in rows]
    out.append("")
    out += [f"- {n}" for n in explain(result)]
    return "\n".join(out)


# ---------------------------------------------------------------- entry points


def reproduce(
    out_dir: str | Path,
    duration: float = DURATION,
    fig6_speeds: Sequence[float] = FIG6_SPEEDS,
    params: VehicleParams = VehicleParams(),
    progress: bool = True,
) -> dict:
    """Run Figs 6-10, write ``fig6.png`` ... ``fig10.png`` and ``paper.json`` into
    ``out_dir``, and return the JSON content. ``duration`` [s] applies to every
    manoeuvre (shorter ones only for quick tests: the turns do not all settle)."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    stages = ["Fig 6 sweep", "Figs 7-9", "Fig 10"]
    bar = tqdm(
        total=len(stages), desc="simulating", unit="fig", disable=not progress, file=sys.stderr
    )
    bar.set_postfix_str(f"{stages[0]} ({len(fig6_speeds)} turns)")
    r6, res6 = fig6(fig6_speeds, duration, params)
    bar.update()
    bar.set_postfix_str(stages[1])
    r79, res79 = fig7_9(duration, params)
    bar.update()
    bar.set_postfix_str(stages[2])
    r10, res10 = fig10(duration, params)
    bar.update()
    bar.close()

    plot_fig6(r6, out / "fig6.png")
    plot_fig7(r79, res79, out / "fig7.png")
    _plot_time(
        r79,
        res79,
        "side_slip",
        out / "fig8.png",
        "side slip angle [deg]",
        f"Fig 8 analogue: side slip, {_third_gear()}, mu {MU_HIGH} and {MU_LOW}",
        "ISO 8855: left turn gives negative side slip, as in the paper's figure",
        1.0,
    )
    _plot_time(
        r79,
        res79,
        "roll",
        out / "fig9.png",
        "roll angle [deg] (ISO: + right side down)",
        f"Fig 9 analogue: roll, {_third_gear()}, mu {MU_HIGH} and {MU_LOW}",
        "ISO 8855: left turn gives positive roll (outward); the paper plots it negative,\n"
        "so its values are drawn here with the sign flipped (compare magnitudes)",
        -1.0,
    )
    plot_fig10(r10, res10, out / "fig10.png")

    result = {
        "fig6": r6,
        "fig7_9": r79,
        "fig10": r10,
        "sign_convention": SIGN_NOTE,
        "conditions": {
            "duration_s": duration,
            "steer_on_s": STEER_ON,
            "substep_s": params.solver.substep,
            "third_gear_steer_ratio": gear_table()[2].steer_ratio,
        },
    }
    result["notes"] = explain(result)
    with open(out / "paper.json", "w") as fh:
        json.dump(result, fh, indent=2)
    return result


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m eval.paper",
        description="Reproduce Purdy's Figs 6-10 (PNG files) and their key numbers (paper.json).",
    )
    parser.add_argument("--out", required=True, type=Path, help="output directory")
    parser.add_argument(
        "--duration",
        type=float,
        default=DURATION,
        help=f"manoeuvre length [s] (default {DURATION:g})",
    )
    parser.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    args = parser.parse_args(argv)
    result = reproduce(args.out, duration=args.duration, progress=not args.no_progress)
    print(render_table(result))
    print(f"\nwrote {args.out / 'paper.json'} and fig6.png ... fig10.png")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
