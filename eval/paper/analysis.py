"""The measurements of :mod:`eval.paper`, pure NumPy on arrays: circle fit, oversteer
onset, high-pass, log decrement, peaks and overshoot. No simulation here; each is
tested on synthetic signals with known answers (tests/eval/test_paper_analysis.py)."""

from __future__ import annotations

import math

import numpy as np

OVERSTEER_DROP = 0.01  # [-] radius must fall this fraction below its peak to count
DETREND_SIGMA = 0.5  # [s] pitch log-decrement high-pass (passes 90% at 4.3 rad/s)


def finite_or_none(x: float | None) -> float | None:
    """A JSON-safe float: None for None, NaN or inf."""
    if x is None:
        return None
    x = float(x)
    return x if math.isfinite(x) else None


def signed_peak(history: np.ndarray, peak_abs: np.ndarray) -> float:
    """Largest |value| over the substeps (``peak_abs``), with the sign of the sampled extreme."""
    k = int(np.argmax(np.abs(history)))
    return float(math.copysign(np.max(peak_abs), history[k]))


def overshoot_pct(steady: float, peak: float) -> float | None:
    """How far |peak| exceeds |steady| [%]; None for a zero steady value."""
    return finite_or_none(100.0 * (abs(peak) - abs(steady)) / abs(steady)) if steady else None


def fit_circle(x: np.ndarray, y: np.ndarray) -> tuple[float, float, float]:
    """Least-squares circle through points (Kasa fit): centre x, centre y, radius [m]."""
    a = np.column_stack([x, y, np.ones_like(x)])
    (cx2, cy2, c), *_ = np.linalg.lstsq(a, x * x + y * y, rcond=None)
    cx, cy = 0.5 * cx2, 0.5 * cy2
    return float(cx), float(cy), float(math.sqrt(c + cx * cx + cy * cy))


def oversteer_onset(
    latac: np.ndarray, radius: np.ndarray, drop: float = OVERSTEER_DROP
) -> float | None:
    """Latac [g] where the radius of turn starts to fall (oversteer), or None.

    The onset is the latac of the largest radius, if some higher latac has a radius
    lower by more than ``drop`` (a fraction). The dip of a fraction of a percent at
    walking pace is not oversteer: it comes from the friction regularisation ``eps``
    (the sliding speeds there are ~0.1 m/s) and goes with a smaller ``eps``.
    """
    order = np.argsort(latac)
    lat, rad = latac[order], radius[order]
    if rad.size < 2:
        return None
    k = int(np.argmax(rad))
    if k < rad.size - 1 and rad[k + 1 :].min() < (1.0 - drop) * rad[k]:
        return float(lat[k])
    return None


def high_pass(x: np.ndarray, dt: float, sigma: float) -> np.ndarray:
    """``x`` less its Gaussian-smoothed self (std ``sigma`` [s]): removes slow drift.

    ``dt`` [s] is the sampling interval. An offset goes entirely; a ramp goes farther
    than ``4 sigma`` from the ends (a Gaussian smooths a straight line to itself; the
    reflected ends bend it there, which :func:`log_decrement` leaves out).
    """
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

    ``x`` is high-passed (:func:`high_pass`), its successive extrema give half-cycle
    amplitudes; while they stay above ``floor`` times the largest, a straight-line fit
    of log amplitude against time gives the decay rate sigma [1/s] and the mean
    half-period the damped frequency w_d; zeta = sigma / sqrt(sigma^2 + w_d^2). The
    oscillation must last ``min_half_cycles`` and its half-periods vary by less than
    ``max_spread`` (coefficient of variation), else it is reported as not oscillatory.
    """
    not_osc = {"oscillatory": False, "damping_ratio": None, "frequency_rad_s": None}
    dt = float(t[1] - t[0])
    d = high_pass(np.asarray(x, dtype=np.float64), dt, sigma)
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
